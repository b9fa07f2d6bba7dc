#pragma once
// systemd's service watchdog (a unit's WatchdogSec=) as the health loop's external watchdog: each stroke is
// sd_notify("WATCHDOG=1"), and systemd restarts the service when the strokes stop. Whether to stroke stays the
// assessor's decision (HealthAssessor::stroke_due: its period passed and every ping answered within its fatal
// threshold), so a hung component or a hung health loop stops the strokes and the service is restarted; this file
// is the thin delivery and the check that the stroke period fits the unit's interval.
#include <chrono>
#include <memory>
#include <string>

#include "health/external_watchdog.hpp"

namespace rsms::health {

// Empty when a stroke every `stroke_period` keeps a watchdog of `interval` alive, else the error naming the key,
// the value and the bound. The bound is half the interval: systemd's advice (sd_watchdog_enabled(3)), so that
// one late tick of the health loop does not restart a healthy service.
std::string check_stroke_period(std::chrono::milliseconds stroke_period, std::chrono::microseconds interval);

class SystemdWatchdog final : public ExternalWatchdog {
 public:
  // One "WATCHDOG=1" datagram to $NOTIFY_SOCKET; false when $NOTIFY_SOCKET is unset or the send fails.
  bool stroke() override;
  const std::string& last_error() const override { return error_; }

 private:
  std::string error_;
};

// The systemd watchdog when this process runs under a unit with WatchdogSec= (sd_watchdog_enabled(3):
// $WATCHDOG_USEC set and $WATCHDOG_PID, if set, this process), else nullptr. Throws std::invalid_argument with
// check_stroke_period's message when `stroke_period` does not fit the unit's interval, so the service refuses
// to start rather than be killed by its own watchdog.
std::unique_ptr<ExternalWatchdog> systemd_watchdog_if_supervised(std::chrono::milliseconds stroke_period);

}  // namespace rsms::health
