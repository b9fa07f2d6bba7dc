#pragma once
// A watchdog on something that must keep arriving: a camera's frames, the triggers. Pure: times in, a level
// and a reason out.
//  - A trigger watchdog (expects_demand = false) is silent when nothing arrived for `timeout`: STALE (the
//    source has gone quiet; the rotor may have stopped).
//  - A camera watchdog (expects_demand = true) is silent only when a frame was demanded and none came for
//    `timeout` since the last frame: FAILED. The demand is a trigger issued after the last frame (in-process:
//    the acquisition's trigger counter; across processes: a record that closed without this camera), so that
//    a rotor that stops does not fail the cameras; the trigger watchdog reports that.
// A frame back restores OK at once.
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>

#include "health/window_health.hpp"

namespace rsms::health {

class ArrivalWatchdog {
 public:
  // `what`: "frame" or "trigger", for the reason.
  ArrivalWatchdog(std::string what, std::chrono::nanoseconds timeout, bool expects_demand);

  void arrived(std::chrono::nanoseconds t);   // a frame / trigger seen at t (host steady clock)
  void demanded(std::chrono::nanoseconds t);  // a trigger this unit had to answer, issued at t

  // At `now`: OK, or FAILED (camera) / STALE (trigger) with "no frame for 57 ms (timeout 43 ms)".
  Assessment assess(std::chrono::nanoseconds now) const;
  // How long nothing arrived at `now` (since the first demand when nothing ever arrived); 0 when not silent.
  std::chrono::nanoseconds silent_for(std::chrono::nanoseconds now) const;
  std::chrono::nanoseconds timeout() const { return timeout_; }
  std::uint64_t arrivals() const { return arrivals_; }
  std::optional<std::chrono::nanoseconds> last_arrival() const { return last_arrival_; }

 private:
  std::string what_;
  std::chrono::nanoseconds timeout_;
  bool expects_demand_;
  std::optional<std::chrono::nanoseconds> last_arrival_;
  std::optional<std::chrono::nanoseconds> first_demand_;  // the first demand not answered by an arrival
  std::optional<std::chrono::nanoseconds> started_;       // the first time anything was seen
  std::uint64_t arrivals_ = 0;
};

}  // namespace rsms::health
