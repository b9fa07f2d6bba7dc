#include "health/health_config.hpp"

#include <array>
#include <cmath>

#include "platform/config/config_error.hpp"
#include "platform/config/yaml_file.hpp"

namespace rsms::health {

namespace {

using config::ConfigError;
using config::format_number;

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
    // Watchdogs (the watchdog loop, every watchdog_tick_s).
    HealthParameter{"watchdog_tick_s", "s", 0.005, 0.001, 0.1,
                    "period of the watchdog loop: pings, frame and trigger watchdogs, external watchdog, publication "
                    "on change"},
    HealthParameter{"ping_period_s", "s", 0.01, 0.001, 1.0,
                    "a keyed ping is posted to each watched strand at most this often (one outstanding at a time)"},
    HealthParameter{"ping_acquisition_warn_s", "s", 0.02, 0.001, 10.0,
                    "acquisition strand: a ping answered later than this is DEGRADED"},
    HealthParameter{"ping_acquisition_fatal_s", "s", 0.1, 0.001, 10.0,
                    "acquisition strand: a ping unanswered or answered later than this is FAILED; not below the warn"},
    HealthParameter{"ping_estimation_warn_s", "s", 0.05, 0.001, 10.0,
                    "estimation strand: a ping answered later than this is DEGRADED"},
    HealthParameter{"ping_estimation_fatal_s", "s", 0.2, 0.001, 10.0,
                    "estimation strand: a ping unanswered or answered later than this is FAILED; not below the warn"},
    HealthParameter{"ping_health_warn_s", "s", 0.02, 0.001, 10.0,
                    "the health loop's own strand: a ping answered later than this is DEGRADED"},
    HealthParameter{"ping_health_fatal_s", "s", 0.1, 0.001, 10.0,
                    "the health loop's own strand: later than this is FAILED; not below the warn"},
    HealthParameter{"frame_timeout_s", "s", 0.043, 0.005, 10.0,
                    "a camera with no frame for this long after a trigger it had to answer is FAILED (1.5 trigger "
                    "periods at 35 Hz)"},
    HealthParameter{"trigger_timeout_s", "s", 0.1, 0.005, 10.0, "no trigger for this long: the trigger unit is STALE"},
    HealthParameter{"external_watchdog_period_s", "s", 0.1, 0.01, 10.0,
                    "the external watchdog is stroked this often while every ping is answered within its fatal "
                    "threshold"},
    // Monitors over the sliding window (window_s), with hysteresis_fraction.
    HealthParameter{"frame_rate_min_hz", "Hz", 10.0, 0.0, 1000.0,
                    "a camera's frame rate below this over a full window is DEGRADED"},
    HealthParameter{"frame_rate_max_hz", "Hz", 60.0, 0.0, 1000.0,
                    "a camera's frame rate above this over a full window is DEGRADED; not below frame_rate_min_hz"},
    HealthParameter{"frame_rate_tolerance_fraction", "fraction", 0.05, 0.0, 1.0,
                    "a camera's frame rate further than this from the trigger rate (relative) is DEGRADED"},
    HealthParameter{"missing_frame_degraded_fraction", "fraction", 0.01, 0.0, 1.0,
                    "share of a window's triggers without a camera's frame above which that camera is DEGRADED"},
    HealthParameter{"missing_frame_failed_fraction", "fraction", 0.5, 0.0, 1.0,
                    "share above which the camera is FAILED; not below missing_frame_degraded_fraction"},
    HealthParameter{"crc_reject_degraded_fraction", "fraction", 0.01, 0.0, 1.0,
                    "share of a camera's frames rejected by CRC above which it is DEGRADED (in the acquisition's "
                    "process)"},
    HealthParameter{"crc_reject_failed_fraction", "fraction", 0.2, 0.0, 1.0,
                    "share above which the camera is FAILED; not below crc_reject_degraded_fraction"},
    HealthParameter{"recovered_degraded_fraction", "fraction", 0.2, 0.0, 1.0,
                    "share of a window's BladeState RECOVERED (7 of 8 disks) above which estimation is DEGRADED"},
    HealthParameter{"recovered_failed_fraction", "fraction", 0.9, 0.0, 1.0,
                    "share above which estimation is FAILED; not below recovered_degraded_fraction"},
    HealthParameter{"latency_degraded_ms", "ms", 20.0, 0.01, 10000.0,
                    "worst BladeState host latency in a window above which estimation is DEGRADED"},
    HealthParameter{"latency_failed_ms", "ms", 100.0, 0.01, 10000.0,
                    "worst host latency above which estimation is FAILED; not below latency_degraded_ms"},
};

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

std::span<const HealthParameter> health_parameters() { return kParameters; }

HealthConfig::HealthConfig() : values_(kParameters, config::ParameterWording{"is not a health parameter"}) {}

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
