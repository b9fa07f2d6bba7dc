#include "health/systemd_watchdog.hpp"

#include <systemd/sd-daemon.h>

#include <cstdint>
#include <cstring>
#include <sstream>
#include <stdexcept>

namespace rsms::health {

std::string check_stroke_period(std::chrono::milliseconds stroke_period, std::chrono::microseconds interval) {
  if (2 * std::chrono::duration_cast<std::chrono::microseconds>(stroke_period) <= interval) return {};
  const auto ms = [](auto d) {
    std::ostringstream out;
    out << std::chrono::duration<double, std::milli>(d).count() << " ms";
    return out.str();
  };
  return "external_watchdog_period_s is " + ms(stroke_period) + ", more than half the systemd watchdog interval " +
         "(WatchdogSec= " + ms(interval) + ", bound " + ms(interval / 2) + ")";
}

bool SystemdWatchdog::stroke() {
  // unset_environment 0: a process this one starts is not supervised by it.
  const int r = sd_notify(0, "WATCHDOG=1");
  if (r > 0) return true;
  error_ =
      r == 0 ? "systemd watchdog: NOTIFY_SOCKET is not set" : std::string("systemd watchdog: ") + std::strerror(-r);
  return false;
}

std::unique_ptr<ExternalWatchdog> systemd_watchdog_if_supervised(std::chrono::milliseconds stroke_period) {
  std::uint64_t usec = 0;
  if (sd_watchdog_enabled(0, &usec) <= 0) return nullptr;  // < 0: a malformed variable, not a unit's watchdog
  const std::string error = check_stroke_period(stroke_period, std::chrono::microseconds(usec));
  if (!error.empty()) throw std::invalid_argument(error);
  return std::make_unique<SystemdWatchdog>();
}

}  // namespace rsms::health
