#include "health/health_config.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "components/estimation/config_error.hpp"
#include "components/estimation/file_storage_reader.hpp"

namespace rsms::health {

namespace {

using estimation::ConfigError;
using estimation::format_number;

constexpr std::array kParameters{
    HealthParameter{"window_s", "s", 1.0, 0.1, 60.0,
                    "assessment window: each component is judged and its HealthStatus published once per window"},
    HealthParameter{"loss_degraded_fraction", "fraction", 0.01, 0.0, 1.0,
                    "MISSING (acquisition) or INVALID (estimation) share of a window's records above which the "
                    "component is DEGRADED"},
    HealthParameter{"loss_failed_fraction", "fraction", 0.5, 0.0, 1.0,
                    "share above which the component is FAILED; not below loss_degraded_fraction"},
    HealthParameter{"hysteresis_fraction", "fraction", 0.5, 0.0, 0.95,
                    "a DEGRADED or FAILED level is left only when the loss falls to its threshold x (1 - this)"},
    HealthParameter{"min_records", "records", 1.0, 1.0, 100000.0,
                    "fewer records than this in a window: STALE (nothing to judge); a whole number", true},
};

const HealthParameter* find(std::string_view key) {
  for (const auto& p : kParameters) {
    if (p.key == key) return &p;
  }
  return nullptr;
}

}  // namespace

std::span<const HealthParameter> health_parameters() { return kParameters; }

HealthConfig::HealthConfig() {
  for (const auto& p : kParameters) values_.emplace(std::string(p.key), p.default_value);
}

double HealthConfig::get(std::string_view key) const {
  const auto found = values_.find(key);
  if (found == values_.end()) throw std::out_of_range("no health parameter '" + std::string(key) + "'");
  return found->second;
}

void HealthConfig::set(std::string_view key, double value, const std::string& source) {
  const HealthParameter* p = find(key);
  if (p == nullptr) throw ConfigError(source, std::string(key), "is not a health parameter", "", "");
  const std::string bound = "[" + format_number(p->min) + ", " + format_number(p->max) + "] " + std::string(p->unit);
  if (!std::isfinite(value) || value < p->min || value > p->max) {
    throw ConfigError(source, std::string(key), "is out of bounds", format_number(value), bound);
  }
  if (p->whole_number && value != std::floor(value)) {
    throw ConfigError(source, std::string(key), "is not a whole number", format_number(value), bound);
  }
  values_[std::string(key)] = value;
}

HealthComponentOptions HealthConfig::component_options() const {
  HealthComponentOptions o;
  o.window = std::chrono::milliseconds(static_cast<std::int64_t>(std::lround(get("window_s") * 1000.0)));
  o.thresholds.degraded_loss_fraction = get("loss_degraded_fraction");
  o.thresholds.failed_loss_fraction = get("loss_failed_fraction");
  o.thresholds.hysteresis_fraction = get("hysteresis_fraction");
  o.thresholds.min_triggers = static_cast<std::uint64_t>(get("min_records"));
  return o;
}

HealthConfig load_health_config(const std::string& path) {
  const estimation::FileStorageReader file(path);
  HealthConfig config;
  for (const std::string& key : file.keys()) {
    if (find(key) == nullptr) {
      std::string known;
      for (const auto& p : kParameters) known += (known.empty() ? "" : ", ") + std::string(p.key);
      throw ConfigError(path, key, "is not a health parameter", "", "one of " + known);
    }
    config.set(key, file.read_finite_double(key), path);
  }
  if (config.get("loss_degraded_fraction") > config.get("loss_failed_fraction")) {
    throw ConfigError(path, "loss_degraded_fraction", "is above loss_failed_fraction",
                      format_number(config.get("loss_degraded_fraction")),
                      "<= " + format_number(config.get("loss_failed_fraction")));
  }
  return config;
}

std::string describe_health_parameters(const HealthConfig& current) {
  std::string out = "key                     unit       value      default    min        max        meaning\n";
  for (const auto& p : kParameters) {
    char line[512];
    std::snprintf(line, sizeof line, "%-23s %-10s %-10s %-10s %-10s %-10s %s\n", std::string(p.key).c_str(),
                  std::string(p.unit).c_str(), format_number(current.get(p.key)).c_str(),
                  format_number(p.default_value).c_str(), format_number(p.min).c_str(), format_number(p.max).c_str(),
                  std::string(p.description).c_str());
    out += line;
  }
  return out;
}

}  // namespace rsms::health
