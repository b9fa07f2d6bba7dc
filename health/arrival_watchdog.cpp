#include "health/arrival_watchdog.hpp"

#include <cstdio>
#include <stdexcept>

namespace rsms::health {

ArrivalWatchdog::ArrivalWatchdog(std::string what, std::chrono::nanoseconds timeout, bool expects_demand)
    : what_(std::move(what)), timeout_(timeout), expects_demand_(expects_demand) {
  if (timeout_.count() <= 0) throw std::invalid_argument(what_ + " timeout must be > 0");
}

void ArrivalWatchdog::arrived(std::chrono::nanoseconds t) {
  ++arrivals_;
  if (!last_arrival_ || t > *last_arrival_) last_arrival_ = t;
  if (first_demand_ && *first_demand_ <= t) first_demand_.reset();
  if (!started_) started_ = t;
}

void ArrivalWatchdog::demanded(std::chrono::nanoseconds t) {
  if (!started_) started_ = t;
  if (last_arrival_ && t <= *last_arrival_) return;  // answered already
  if (!first_demand_) first_demand_ = t;
}

std::chrono::nanoseconds ArrivalWatchdog::silent_for(std::chrono::nanoseconds now) const {
  if (expects_demand_) {
    if (!first_demand_) return std::chrono::nanoseconds{0};
    const std::chrono::nanoseconds since = last_arrival_ ? *last_arrival_ : *first_demand_;
    return now > since ? now - since : std::chrono::nanoseconds{0};
  }
  if (!started_) return std::chrono::nanoseconds{0};
  const std::chrono::nanoseconds since = last_arrival_ ? *last_arrival_ : *started_;
  return now > since ? now - since : std::chrono::nanoseconds{0};
}

Assessment ArrivalWatchdog::assess(std::chrono::nanoseconds now) const {
  const std::chrono::nanoseconds silent = silent_for(now);
  if (silent <= timeout_) return {HealthLevel::kOk, ""};
  char reason[120];
  std::snprintf(reason, sizeof reason, "no %s for %.0f ms (timeout %.0f ms)%s", what_.c_str(),
                std::chrono::duration<double, std::milli>(silent).count(),
                std::chrono::duration<double, std::milli>(timeout_).count(), last_arrival_ ? "" : ", none since start");
  if (expects_demand_) return {HealthLevel::kFailed, reason, ReasonCode::kFrameTimeout};
  return {HealthLevel::kStale, reason, ReasonCode::kTriggerTimeout};
}

}  // namespace rsms::health
