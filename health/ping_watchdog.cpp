#include "health/ping_watchdog.hpp"

#include <cstdio>
#include <stdexcept>

namespace rsms::health {

namespace {
double ms(std::chrono::nanoseconds d) { return std::chrono::duration<double, std::milli>(d).count(); }
std::string seconds(std::chrono::nanoseconds d) {
  char text[32];
  std::snprintf(text, sizeof text, "%g s", std::chrono::duration<double>(d).count());
  return text;
}
}  // namespace

void validate(const PingThresholds& t, const std::string& warn_key, const std::string& fatal_key) {
  if (t.warn.count() <= 0) throw std::invalid_argument(warn_key + " = " + seconds(t.warn) + " must be > 0");
  if (t.fatal.count() <= 0) throw std::invalid_argument(fatal_key + " = " + seconds(t.fatal) + " must be > 0");
  if (t.warn > t.fatal) {
    throw std::invalid_argument(warn_key + " = " + seconds(t.warn) + " is above " + fatal_key + " = " +
                                seconds(t.fatal) + " (warn must be <= fatal)");
  }
}

PingWatchdog::PingWatchdog(std::string component, PingThresholds thresholds)
    : component_(std::move(component)), thresholds_(thresholds) {
  validate(thresholds_, "ping " + component_ + " warn", "ping " + component_ + " fatal");
}

std::optional<std::uint64_t> PingWatchdog::due(std::chrono::nanoseconds now, std::chrono::nanoseconds period) {
  if (outstanding_) return std::nullopt;
  if (last_posted_ && now - *last_posted_ < period) return std::nullopt;
  outstanding_ = next_key_++;
  posted_at_ = now;
  last_posted_ = now;
  return outstanding_;
}

void PingWatchdog::answered(std::uint64_t key, std::chrono::nanoseconds now) {
  if (!outstanding_ || key != *outstanding_) return;
  outstanding_.reset();
  last_delay_ = now - posted_at_;
  if (last_delay_ > worst_) worst_ = last_delay_;
  ++answers_;
  if (last_delay_ > thresholds_.warn) ++late_;
}

std::chrono::nanoseconds PingWatchdog::delay(std::chrono::nanoseconds now) const {
  return outstanding_ ? now - posted_at_ : last_delay_;
}

Assessment PingWatchdog::assess(std::chrono::nanoseconds now) const {
  const std::chrono::nanoseconds d = delay(now);
  const HealthLevel level =
      level_with_hysteresis(ms(d), ms(thresholds_.warn), ms(thresholds_.fatal), 0.0, HealthLevel::kOk);
  if (level == HealthLevel::kOk) return {HealthLevel::kOk, ""};
  char reason[160];
  if (outstanding_) {
    std::snprintf(reason, sizeof reason, "%s strand: ping %llu unanswered for %.0f ms (%s %.0f ms)", component_.c_str(),
                  static_cast<unsigned long long>(*outstanding_), ms(d),
                  level == HealthLevel::kFailed ? "fatal" : "warn",
                  ms(level == HealthLevel::kFailed ? thresholds_.fatal : thresholds_.warn));
  } else {
    std::snprintf(reason, sizeof reason, "%s strand: ping answered after %.0f ms (%s %.0f ms)", component_.c_str(),
                  ms(d), level == HealthLevel::kFailed ? "fatal" : "warn",
                  ms(level == HealthLevel::kFailed ? thresholds_.fatal : thresholds_.warn));
  }
  return {level, reason, outstanding_ ? ReasonCode::kPingUnanswered : ReasonCode::kPingLate};
}

}  // namespace rsms::health
