#pragma once
// The keyed health ping of one component: the health loop posts a ping (its key a sequence number) to the
// component's strand and the component answers it there; the delay of the answer is the strand's queueing
// delay, and a ping not answered at all is a hung strand. One ping is outstanding at a time: the age of an
// unanswered ping measures the hang, and a hung strand does not pile pings up. Pure: times in, a level out.
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>

#include "health/window_health.hpp"

namespace rsms::health {

struct PingThresholds {
  std::chrono::nanoseconds warn{std::chrono::milliseconds(20)};    // an answer later than this: DEGRADED
  std::chrono::nanoseconds fatal{std::chrono::milliseconds(100)};  // later than this, or none yet: FAILED
};

// Throws std::invalid_argument when warn > fatal or either is <= 0, naming both keys and their values in ms
// (e.g. "ping_acquisition_warn_s = 0.2 s is above ping_acquisition_fatal_s = 0.1 s").
void validate(const PingThresholds& thresholds, const std::string& warn_key, const std::string& fatal_key);

class PingWatchdog {
 public:
  PingWatchdog(std::string component, PingThresholds thresholds);

  // The key of the next ping to post at `now` when none is outstanding and `period` has passed since the last
  // one was posted; nothing otherwise. The ping counts as posted.
  std::optional<std::uint64_t> due(std::chrono::nanoseconds now, std::chrono::nanoseconds period);
  // The component answered ping `key` at `now`. An answer to an older key (none can be outstanding) is ignored.
  void answered(std::uint64_t key, std::chrono::nanoseconds now);

  // The delay that counts at `now`: the age of the outstanding ping, else the delay of the last answer.
  std::chrono::nanoseconds delay(std::chrono::nanoseconds now) const;
  // OK, DEGRADED past warn, FAILED past fatal; the reason names the component and the delay.
  Assessment assess(std::chrono::nanoseconds now) const;
  // Every ping answered within the fatal threshold so far as `now` shows (the external watchdog's condition).
  bool within_fatal(std::chrono::nanoseconds now) const { return delay(now) <= thresholds_.fatal; }

  const std::string& component() const { return component_; }
  const PingThresholds& thresholds() const { return thresholds_; }
  std::uint64_t sent() const { return next_key_; }
  std::uint64_t answers() const { return answers_; }
  std::uint64_t late_answers() const { return late_; }  // answered after warn
  std::chrono::nanoseconds worst_delay() const { return worst_; }

 private:
  std::string component_;
  PingThresholds thresholds_;
  std::uint64_t next_key_ = 0;
  std::optional<std::uint64_t> outstanding_;
  std::chrono::nanoseconds posted_at_{0};
  std::optional<std::chrono::nanoseconds> last_posted_;
  std::chrono::nanoseconds last_delay_{0};
  std::chrono::nanoseconds worst_{0};
  std::uint64_t answers_ = 0;
  std::uint64_t late_ = 0;
};

}  // namespace rsms::health
