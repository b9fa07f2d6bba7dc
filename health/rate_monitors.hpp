#pragma once
// The threshold monitors of one camera and of the estimation over a sliding window (sliding_window.hpp): each
// a value against its DEGRADED and FAILED thresholds through level_with_hysteresis (the one rule), combined
// by worse_of. Pure: window counts and the previous levels in, an assessment out.
#include <cstdint>
#include <string>

#include "health/health_parameters.hpp"
#include "health/window_health.hpp"

namespace rsms::health {

// Defaults: the health table (health_parameters.hpp), the one declaration of each value.
struct CameraThresholds {
  // A frame rate outside [min, max] over a full window: DEGRADED.
  double frame_rate_min_hz = health_default("frame_rate_min_hz");
  double frame_rate_max_hz = health_default("frame_rate_max_hz");
  // |frame rate - trigger rate| / trigger rate above this: DEGRADED.
  double frame_rate_tolerance = health_default("frame_rate_tolerance_fraction");
  // Share of the window's triggers without this camera's frame.
  double missing_degraded = health_default("missing_frame_degraded_fraction");
  double missing_failed = health_default("missing_frame_failed_fraction");
  // Share of the camera's frames rejected by CRC.
  double crc_degraded = health_default("crc_reject_degraded_fraction");
  double crc_failed = health_default("crc_reject_failed_fraction");
};

struct EstimationThresholds {
  // Share of the window's samples RECOVERED (7-of-8).
  double recovered_degraded = health_default("recovered_degraded_fraction");
  double recovered_failed = health_default("recovered_failed_fraction");
  // Worst BladeState host latency in the window.
  double latency_degraded_ms = health_default("latency_degraded_ms");
  double latency_failed_ms = health_default("latency_failed_ms");
};

// One camera over the window.
struct CameraWindow {
  double seconds = 0.0;        // the window's span
  std::uint64_t triggers = 0;  // triggers (records) in the window
  std::uint64_t frames = 0;    // frames received from this camera
  std::uint64_t missing = 0;   // triggers closed without this camera's frame
  std::uint64_t crc_rejects = 0;
  bool full = false;  // the window spans its whole length (rates are meaningful)
};

struct EstimationWindow {
  std::uint64_t samples = 0;
  std::uint64_t recovered = 0;
  double worst_latency_ms = 0.0;
};

// The previous level of each monitor, for the hysteresis; updated by the assessment.
struct CameraLevels {
  HealthLevel rate = HealthLevel::kOk, missing = HealthLevel::kOk, crc = HealthLevel::kOk;
};
struct EstimationLevels {
  HealthLevel recovered = HealthLevel::kOk, latency = HealthLevel::kOk;
};

// Throws std::invalid_argument naming the pair when a DEGRADED threshold is above its FAILED one or min > max.
void validate(const CameraThresholds& t);
void validate(const EstimationThresholds& t);

// Fewer than `min_triggers` triggers in the window: OK (nothing to judge; the watchdogs report silence).
Assessment assess_camera(const CameraWindow& w, const CameraThresholds& t, double hysteresis,
                         std::uint64_t min_triggers, CameraLevels& levels);
Assessment assess_estimation(const EstimationWindow& w, const EstimationThresholds& t, double hysteresis,
                             std::uint64_t min_samples, EstimationLevels& levels);

}  // namespace rsms::health
