#include "health/health_config.hpp"

#include <array>
#include <cmath>

#include "platform/config/config_error.hpp"
#include "platform/config/yaml_file.hpp"

namespace rsms::health {

namespace {

using config::ConfigError;
using config::format_number;

// Pairs that must not cross: the first (a warn or lower bound) not above the second.
struct OrderedPair {
  std::string_view low, high;
};
constexpr std::array kOrderedPairs{
    OrderedPair{"loss_degraded_fraction", "loss_failed_fraction"},
    OrderedPair{"ping_acquisition_warn_s", "ping_acquisition_fatal_s"},
    OrderedPair{"ping_estimation_warn_s", "ping_estimation_fatal_s"},
    OrderedPair{"ping_health_warn_s", "ping_health_fatal_s"},
    OrderedPair{"frame_rate_min_hz", "frame_rate_max_hz"},
    OrderedPair{"missing_frame_degraded_fraction", "missing_frame_failed_fraction"},
    OrderedPair{"crc_reject_degraded_fraction", "crc_reject_failed_fraction"},
    OrderedPair{"recovered_degraded_fraction", "recovered_failed_fraction"},
    OrderedPair{"latency_degraded_ms", "latency_failed_ms"},
};

}  // namespace

std::span<const HealthParameter> health_parameters() { return kHealthParameters; }

HealthConfig::HealthConfig() : values_(kHealthParameters, config::ParameterWording{"is not a health parameter"}) {}

HealthComponentOptions HealthConfig::component_options() const {
  HealthComponentOptions o;
  o.window = std::chrono::milliseconds(static_cast<std::int64_t>(std::lround(get("window_s") * 1000.0)));
  o.thresholds.degraded_loss_fraction = get("loss_degraded_fraction");
  o.thresholds.failed_loss_fraction = get("loss_failed_fraction");
  o.thresholds.hysteresis_fraction = get("hysteresis_fraction");
  o.thresholds.min_triggers = static_cast<std::uint64_t>(get("min_records"));
  const auto ms = [this](std::string_view key) {
    return std::chrono::milliseconds(static_cast<std::int64_t>(std::lround(get(key) * 1000.0)));
  };
  const auto ns = [this](std::string_view key) {
    return std::chrono::nanoseconds(static_cast<std::int64_t>(std::llround(get(key) * 1.0e9)));
  };
  WatchdogOptions& w = o.watchdogs;
  w.tick = ms("watchdog_tick_s");
  w.ping_period = ms("ping_period_s");
  w.acquisition_ping = {ns("ping_acquisition_warn_s"), ns("ping_acquisition_fatal_s")};
  w.estimation_ping = {ns("ping_estimation_warn_s"), ns("ping_estimation_fatal_s")};
  w.health_ping = {ns("ping_health_warn_s"), ns("ping_health_fatal_s")};
  w.frame_timeout = ns("frame_timeout_s");
  w.trigger_timeout = ns("trigger_timeout_s");
  w.stroke_period = ms("external_watchdog_period_s");
  o.cameras.frame_rate_min_hz = get("frame_rate_min_hz");
  o.cameras.frame_rate_max_hz = get("frame_rate_max_hz");
  o.cameras.frame_rate_tolerance = get("frame_rate_tolerance_fraction");
  o.cameras.missing_degraded = get("missing_frame_degraded_fraction");
  o.cameras.missing_failed = get("missing_frame_failed_fraction");
  o.cameras.crc_degraded = get("crc_reject_degraded_fraction");
  o.cameras.crc_failed = get("crc_reject_failed_fraction");
  o.estimation.recovered_degraded = get("recovered_degraded_fraction");
  o.estimation.recovered_failed = get("recovered_failed_fraction");
  o.estimation.latency_degraded_ms = get("latency_degraded_ms");
  o.estimation.latency_failed_ms = get("latency_failed_ms");
  return o;
}

void check_ordered(const HealthConfig& config, const std::string& source, const std::string& section) {
  const std::string prefix = section.empty() ? "" : section + ".";
  for (const auto& pair : kOrderedPairs) {
    if (config.get(pair.low) > config.get(pair.high)) {
      throw ConfigError(source, prefix + std::string(pair.low), "is above " + prefix + std::string(pair.high),
                        format_number(config.get(pair.low)), "<= " + format_number(config.get(pair.high)));
    }
  }
}

HealthConfig load_health_config(const std::string& path) {
  const config::YamlFile file(path);
  return load_health_config(file, file.root());
}

HealthConfig load_health_config(const config::YamlFile& file, const config::YamlNode& section) {
  HealthConfig config;
  config.values_.load(file, section);
  check_ordered(config, file.path(), section.name());
  return config;
}

std::string describe_health_parameters(const HealthConfig& current) {
  return config::describe_parameters(current.values());
}

}  // namespace rsms::health
