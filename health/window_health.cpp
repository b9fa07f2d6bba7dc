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
  return {a.level, a.reason + "; " + b.reason};
}

Assessment assess_window(const WindowCounts& w, const WindowThresholds& t) {
  if (t.degraded_loss_fraction > t.failed_loss_fraction) {
    throw std::invalid_argument("health thresholds: degraded fraction above the failed fraction");
  }
  if (w.triggers < t.min_triggers) {
    return {HealthLevel::kStale, "no records in the window (" + std::to_string(w.triggers) + ")"};
  }
  const double lost = static_cast<double>(w.missing + w.invalid) / static_cast<double>(w.triggers);
  char reason[160];
  std::snprintf(reason, sizeof reason, "%.1f %% of %llu samples lost (%llu missing, %llu invalid)", 100.0 * lost,
                static_cast<unsigned long long>(w.triggers), static_cast<unsigned long long>(w.missing),
                static_cast<unsigned long long>(w.invalid));
  if (lost > t.failed_loss_fraction) return {HealthLevel::kFailed, reason};
  if (lost > t.degraded_loss_fraction) return {HealthLevel::kDegraded, reason};
  return {HealthLevel::kOk, ""};
}

}  // namespace rsms::health
