#pragma once
// An interim health assessment over a time window, from counter deltas: the first slice of the health
// monitoring of issue 7 (which adds per-component pings, frame-rate monitors with hysteresis and bus events).
// Pure: counters in, a state and a reason out.
#include <cstdint>
#include <string>

#include "health/health_parameters.hpp"
#include "health/reason_code.hpp"

namespace rsms::health {

enum class HealthLevel { kOk, kDegraded, kFailed, kStale };
const char* to_string(HealthLevel level);

struct WindowCounts {
  std::uint64_t triggers = 0;  // records closed in the window
  std::uint64_t usable = 0;    // VALID + RECOVERED + DEGRADED
  std::uint64_t missing = 0;
  std::uint64_t invalid = 0;
};

struct WindowThresholds {
  // Defaults: the health table (health_parameters.hpp), the one declaration of each value.
  double degraded_loss_fraction = health_default("loss_degraded_fraction");  // MISSING + INVALID above: DEGRADED
  double failed_loss_fraction = health_default("loss_failed_fraction");      // above this: FAILED
  // Fewer records than this in the window: STALE (nothing to judge).
  std::uint64_t min_triggers = static_cast<std::uint64_t>(health_default("min_records"));
  // A level, once entered, is left only when the loss falls to its threshold x (1 - hysteresis_fraction) or
  // below, so that a loss hovering at a threshold does not make the state flap window after window.
  double hysteresis_fraction = health_default("hysteresis_fraction");
};

// The level of `value` against two rising thresholds with hysteresis, given the level it had (OK, DEGRADED or
// FAILED; STALE counts as OK): a level is entered above its threshold and kept down to threshold x (1 -
// hysteresis). Pure; shared by every threshold monitor.
HealthLevel level_with_hysteresis(double value, double degraded_above, double failed_above, double hysteresis,
                                  HealthLevel previous);

struct Assessment {
  HealthLevel level = HealthLevel::kStale;
  std::string reason;   // empty when OK
  ReasonCodes codes{};  // of the reason (reason_code.hpp); empty when OK, and for a report heard from another process
};

// The more serious of two assessments (FAILED > STALE > DEGRADED > OK); on a tie both reasons and their codes,
// joined.
Assessment worse_of(const Assessment& a, const Assessment& b);

// Judges one window, `previous` being the level the last window gave (for the hysteresis). Throws
// std::invalid_argument when degraded > failed fraction or the hysteresis is outside [0, 1).
Assessment assess_window(const WindowCounts& window, const WindowThresholds& thresholds = {},
                         HealthLevel previous = HealthLevel::kOk);

}  // namespace rsms::health
