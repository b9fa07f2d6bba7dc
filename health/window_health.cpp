#include "health/window_health.hpp"

#include <cstdio>
#include <stdexcept>

namespace rsms::health {

const char* to_string(HealthLevel level) {
  switch (level) {
    case HealthLevel::kOk:
      return "OK";
    case HealthLevel::kDegraded:
      return "DEGRADED";
    case HealthLevel::kFailed:
      return "FAILED";
    case HealthLevel::kStale:
      return "STALE";
  }
  return "?";
}

namespace {
int severity(HealthLevel level) {
  switch (level) {
    case HealthLevel::kOk:
      return 0;
    case HealthLevel::kDegraded:
      return 1;
    case HealthLevel::kStale:
      return 2;
    case HealthLevel::kFailed:
      return 3;
  }
  return 3;
}
}  // namespace

Assessment worse_of(const Assessment& a, const Assessment& b) {
  if (severity(a.level) != severity(b.level)) return severity(a.level) > severity(b.level) ? a : b;
  if (a.reason.empty() || b.reason.empty()) return a.reason.empty() ? b : a;
  return {a.level, a.reason + "; " + b.reason, a.codes | b.codes};
}

HealthLevel level_with_hysteresis(double value, double degraded_above, double failed_above, double hysteresis,
                                  HealthLevel previous) {
  const double fall = 1.0 - hysteresis;
  if (value > failed_above || (previous == HealthLevel::kFailed && value > failed_above * fall)) {
    return HealthLevel::kFailed;
  }
  const bool was_bad = previous == HealthLevel::kFailed || previous == HealthLevel::kDegraded;
  if (value > degraded_above || (was_bad && value > degraded_above * fall)) return HealthLevel::kDegraded;
  return HealthLevel::kOk;
}

Assessment assess_window(const WindowCounts& w, const WindowThresholds& t, HealthLevel previous) {
  if (t.degraded_loss_fraction > t.failed_loss_fraction) {
    throw std::invalid_argument("health thresholds: degraded fraction above the failed fraction");
  }
  if (!(t.hysteresis_fraction >= 0.0 && t.hysteresis_fraction < 1.0)) {
    throw std::invalid_argument("health thresholds: hysteresis fraction outside [0, 1)");
  }
  if (w.triggers < t.min_triggers) {
    return {HealthLevel::kStale, "no records in the window (" + std::to_string(w.triggers) + ")",
            ReasonCode::kWindowStale};
  }
  const double lost = static_cast<double>(w.missing + w.invalid) / static_cast<double>(w.triggers);
  char reason[200];
  std::snprintf(reason, sizeof reason, "%.1f %% of %llu samples lost (%llu missing, %llu invalid)", 100.0 * lost,
                static_cast<unsigned long long>(w.triggers), static_cast<unsigned long long>(w.missing),
                static_cast<unsigned long long>(w.invalid));
  const HealthLevel level =
      level_with_hysteresis(lost, t.degraded_loss_fraction, t.failed_loss_fraction, t.hysteresis_fraction, previous);
  if (level == HealthLevel::kOk) return {HealthLevel::kOk, ""};
  const bool held =
      level_with_hysteresis(lost, t.degraded_loss_fraction, t.failed_loss_fraction, 0.0, HealthLevel::kOk) != level;
  if (!held) return {level, reason, ReasonCode::kWindowLoss};
  const double leave_at = (level == HealthLevel::kFailed ? t.failed_loss_fraction : t.degraded_loss_fraction) *
                          (1.0 - t.hysteresis_fraction);
  char hold[80];
  std::snprintf(hold, sizeof hold, "; held %s until %.2f %% or less", to_string(level), 100.0 * leave_at);
  return {level, std::string(reason) + hold, ReasonCode::kWindowLoss};
}

}  // namespace rsms::health
