#pragma once
// The health monitoring's parameter table (key, unit, default, bounds, meaning): the one declaration of every
// health key. HealthConfig loads files against it, `rsms health --print-config` prints it, health/docs/README.md
// shows it (tested equal), and the health structs' initialisers take their defaults from it (health_default), so
// that a default-constructed WindowThresholds, WatchdogOptions or CameraThresholds holds the table's values: the
// defaults were once written twice and drifted (hysteresis_fraction 0.0 in the struct, 0.5 in the table).
// Header-only and constexpr: the pure health library reads the defaults without linking the YAML loader.
#include <array>
#include <chrono>
#include <cstdint>
#include <string_view>

#include "platform/config/parameter_table.hpp"

namespace rsms::health {

inline constexpr std::array kHealthParameters{
    config::Parameter{"window_s", "s", 1.0, 0.1, 60.0,
                      "assessment window: each component is judged and its HealthStatus published once per window"},
    config::Parameter{"loss_degraded_fraction", "fraction", 0.01, 0.0, 1.0,
                      "MISSING (acquisition) or INVALID (estimation) share of a window's records above which the "
                      "component is DEGRADED"},
    config::Parameter{"loss_failed_fraction", "fraction", 0.5, 0.0, 1.0,
                      "share above which the component is FAILED; not below loss_degraded_fraction"},
    config::Parameter{"hysteresis_fraction", "fraction", 0.5, 0.0, 0.95,
                      "a DEGRADED or FAILED level is left only when the loss falls to its threshold x (1 - this)"},
    config::Parameter{"min_records", "records", 1.0, 1.0, 100000.0,
                      "fewer records than this in a window: STALE (nothing to judge); a whole number", true},
    // Watchdogs (the watchdog loop, every watchdog_tick_s).
    config::Parameter{"watchdog_tick_s", "s", 0.005, 0.001, 0.1,
                      "period of the watchdog loop: pings, frame and trigger watchdogs, external watchdog, publication "
                      "on change"},
    config::Parameter{"ping_period_s", "s", 0.01, 0.001, 1.0,
                      "a keyed ping is posted to each watched strand at most this often (one outstanding at a time)"},
    config::Parameter{"ping_acquisition_warn_s", "s", 0.02, 0.001, 10.0,
                      "acquisition strand: a ping answered later than this is DEGRADED"},
    config::Parameter{
        "ping_acquisition_fatal_s", "s", 0.1, 0.001, 10.0,
        "acquisition strand: a ping unanswered or answered later than this is FAILED; not below the warn"},
    config::Parameter{"ping_estimation_warn_s", "s", 0.05, 0.001, 10.0,
                      "estimation strand: a ping answered later than this is DEGRADED"},
    config::Parameter{"ping_estimation_fatal_s", "s", 0.2, 0.001, 10.0,
                      "estimation strand: a ping unanswered or answered later than this is FAILED; not below the warn"},
    config::Parameter{"ping_health_warn_s", "s", 0.02, 0.001, 10.0,
                      "the health loop's own strand: a ping answered later than this is DEGRADED"},
    config::Parameter{"ping_health_fatal_s", "s", 0.1, 0.001, 10.0,
                      "the health loop's own strand: later than this is FAILED; not below the warn"},
    config::Parameter{"frame_timeout_s", "s", 0.043, 0.005, 10.0,
                      "a camera with no frame for this long after a trigger it had to answer is FAILED (1.5 trigger "
                      "periods at 35 Hz)"},
    config::Parameter{"trigger_timeout_s", "s", 0.1, 0.005, 10.0,
                      "no trigger for this long: the trigger unit is STALE"},
    config::Parameter{"external_watchdog_period_s", "s", 0.1, 0.01, 10.0,
                      "the external watchdog is stroked this often while every ping is answered within its fatal "
                      "threshold"},
    // Monitors over the sliding window (window_s), with hysteresis_fraction.
    config::Parameter{"frame_rate_min_hz", "Hz", 10.0, 0.0, 1000.0,
                      "a camera's frame rate below this over a full window is DEGRADED"},
    config::Parameter{"frame_rate_max_hz", "Hz", 60.0, 0.0, 1000.0,
                      "a camera's frame rate above this over a full window is DEGRADED; not below frame_rate_min_hz"},
    config::Parameter{"frame_rate_tolerance_fraction", "fraction", 0.05, 0.0, 1.0,
                      "a camera's frame rate further than this from the trigger rate (relative) is DEGRADED"},
    config::Parameter{"missing_frame_degraded_fraction", "fraction", 0.01, 0.0, 1.0,
                      "share of a window's triggers without a camera's frame above which that camera is DEGRADED"},
    config::Parameter{"missing_frame_failed_fraction", "fraction", 0.5, 0.0, 1.0,
                      "share above which the camera is FAILED; not below missing_frame_degraded_fraction"},
    config::Parameter{"crc_reject_degraded_fraction", "fraction", 0.01, 0.0, 1.0,
                      "share of a camera's frames rejected by CRC above which it is DEGRADED (in the acquisition's "
                      "process)"},
    config::Parameter{"crc_reject_failed_fraction", "fraction", 0.2, 0.0, 1.0,
                      "share above which the camera is FAILED; not below crc_reject_degraded_fraction"},
    config::Parameter{"recovered_degraded_fraction", "fraction", 0.2, 0.0, 1.0,
                      "share of a window's BladeState RECOVERED (7 of 8 disks) above which estimation is DEGRADED"},
    config::Parameter{"recovered_failed_fraction", "fraction", 0.9, 0.0, 1.0,
                      "share above which estimation is FAILED; not below recovered_degraded_fraction"},
    config::Parameter{"latency_degraded_ms", "ms", 20.0, 0.01, 10000.0,
                      "worst BladeState host latency in a window above which estimation is DEGRADED"},
    config::Parameter{"latency_failed_ms", "ms", 100.0, 0.01, 10000.0,
                      "worst host latency above which estimation is FAILED; not below latency_degraded_ms"},
};

// The table's default of `key`, at compile time: a key not in the table does not compile (the throw is not a
// constant expression).
consteval double health_default(std::string_view key) {
  for (const config::Parameter& p : kHealthParameters) {
    if (p.key == key) return p.default_value;
  }
  throw "not a key of kHealthParameters";
}
// A seconds key's default as a duration, rounded to the nearest unit as HealthConfig::component_options() rounds.
consteval std::chrono::milliseconds health_default_ms(std::string_view seconds_key) {
  return std::chrono::milliseconds(static_cast<std::int64_t>(health_default(seconds_key) * 1.0e3 + 0.5));
}
consteval std::chrono::nanoseconds health_default_ns(std::string_view seconds_key) {
  return std::chrono::nanoseconds(static_cast<std::int64_t>(health_default(seconds_key) * 1.0e9 + 0.5));
}

}  // namespace rsms::health
