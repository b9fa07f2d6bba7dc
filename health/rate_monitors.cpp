#include "health/rate_monitors.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace rsms::health {

namespace {

void require_ordered(double low, double high, const char* low_name, const char* high_name) {
  if (low > high) {
    char text[200];
    std::snprintf(text, sizeof text, "health thresholds: %s = %g is above %s = %g", low_name, low, high_name, high);
    throw std::invalid_argument(text);
  }
}

double share(std::uint64_t part, std::uint64_t whole) {
  return whole == 0 ? 0.0 : static_cast<double>(part) / static_cast<double>(whole);
}

// One monitor: its level through the hysteresis rule, and its reason when not OK.
Assessment monitor(double value, double degraded, double failed, double hysteresis, HealthLevel& previous,
                   const std::string& reason, ReasonCode code) {
  previous = level_with_hysteresis(value, degraded, failed, hysteresis, previous);
  if (previous == HealthLevel::kOk) return {HealthLevel::kOk, ""};
  return {previous, reason, code};
}

std::string format(const char* pattern, double a, double b) {
  char text[160];
  std::snprintf(text, sizeof text, pattern, a, b);
  return text;
}

}  // namespace

void validate(const CameraThresholds& t) {
  require_ordered(t.frame_rate_min_hz, t.frame_rate_max_hz, "frame_rate_min_hz", "frame_rate_max_hz");
  require_ordered(t.missing_degraded, t.missing_failed, "missing_frame_degraded_fraction",
                  "missing_frame_failed_fraction");
  require_ordered(t.crc_degraded, t.crc_failed, "crc_reject_degraded_fraction", "crc_reject_failed_fraction");
}

void validate(const EstimationThresholds& t) {
  require_ordered(t.recovered_degraded, t.recovered_failed, "recovered_degraded_fraction", "recovered_failed_fraction");
  require_ordered(t.latency_degraded_ms, t.latency_failed_ms, "latency_degraded_ms", "latency_failed_ms");
}

Assessment assess_camera(const CameraWindow& w, const CameraThresholds& t, double hysteresis,
                         std::uint64_t min_triggers, CameraLevels& levels) {
  if (w.triggers < min_triggers || w.seconds <= 0.0) return {HealthLevel::kOk, ""};
  Assessment out{HealthLevel::kOk, ""};
  // Frame rate: against the trigger rate (a tolerance), and within [min, max] once the window is full.
  const double frame_rate = static_cast<double>(w.frames) / w.seconds;
  const double trigger_rate = static_cast<double>(w.triggers) / w.seconds;
  const double deviation = std::abs(frame_rate - trigger_rate) / trigger_rate;
  Assessment rate = monitor(deviation, t.frame_rate_tolerance, 1.0e300, hysteresis, levels.rate,
                            format("frame rate %.1f Hz, triggers %.1f Hz", frame_rate, trigger_rate),
                            ReasonCode::kFrameRateDeviation);
  if (w.full && (frame_rate < t.frame_rate_min_hz || frame_rate > t.frame_rate_max_hz)) {
    rate = worse_of(rate, {HealthLevel::kDegraded,
                           format("frame rate %.1f Hz outside [%g", frame_rate, t.frame_rate_min_hz) +
                               format(", %g] Hz", t.frame_rate_max_hz, 0.0),
                           ReasonCode::kFrameRateRange});
  }
  out = worse_of(out, rate);
  const double missing = share(w.missing, w.triggers);
  out = worse_of(out, monitor(missing, t.missing_degraded, t.missing_failed, hysteresis, levels.missing,
                              format("%.1f %% of %.0f triggers without its frame", 100.0 * missing,
                                     static_cast<double>(w.triggers)),
                              ReasonCode::kMissingFrames));
  const double crc = share(w.crc_rejects, w.frames + w.crc_rejects);
  out = worse_of(out, monitor(crc, t.crc_degraded, t.crc_failed, hysteresis, levels.crc,
                              format("%.1f %% of %.0f frames rejected by CRC", 100.0 * crc,
                                     static_cast<double>(w.frames + w.crc_rejects)),
                              ReasonCode::kCrcRejects));
  return out;
}

Assessment assess_estimation(const EstimationWindow& w, const EstimationThresholds& t, double hysteresis,
                             std::uint64_t min_samples, EstimationLevels& levels) {
  if (w.samples < min_samples) return {HealthLevel::kOk, ""};
  const double recovered = share(w.recovered, w.samples);
  Assessment out = monitor(
      recovered, t.recovered_degraded, t.recovered_failed, hysteresis, levels.recovered,
      format("%.1f %% of %.0f samples RECOVERED (7 of 8 disks)", 100.0 * recovered, static_cast<double>(w.samples)),
      ReasonCode::kRecoveredShare);
  return worse_of(
      out, monitor(w.worst_latency_ms, t.latency_degraded_ms, t.latency_failed_ms, hysteresis, levels.latency,
                   format("host latency up to %.1f ms (threshold %.0f ms)", w.worst_latency_ms,
                          w.worst_latency_ms > t.latency_failed_ms ? t.latency_failed_ms : t.latency_degraded_ms),
                   ReasonCode::kHostLatency));
}

}  // namespace rsms::health
