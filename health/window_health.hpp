#pragma once
// An interim health assessment over a time window, from counter deltas: the first slice of the health
// monitoring of issue 7 (which adds per-component pings, frame-rate monitors with hysteresis and bus events).
// Pure: counters in, a state and a reason out.
#include <cstdint>
#include <string>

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
  double degraded_loss_fraction = 0.01;  // MISSING + INVALID above this fraction of the window: DEGRADED
  double failed_loss_fraction = 0.5;     // above this: FAILED
  std::uint64_t min_triggers = 1;        // fewer records than this in the window: STALE (nothing to judge)
};

struct Assessment {
  HealthLevel level = HealthLevel::kStale;
  std::string reason;  // empty when OK
};

// The more serious of two assessments (FAILED > STALE > DEGRADED > OK); on a tie both reasons, joined.
Assessment worse_of(const Assessment& a, const Assessment& b);

// Judges one window. Throws std::invalid_argument when degraded > failed fraction.
Assessment assess_window(const WindowCounts& window, const WindowThresholds& thresholds = {});

}  // namespace rsms::health
