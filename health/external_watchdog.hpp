#pragma once
// The external watchdog: something outside the process (a hardware watchdog, a supervisor reading a fifo)
// that acts when it is no longer stroked. Only the health loop strokes it, and only while every component
// answers its ping within its fatal threshold: a hung component, or a hung health loop, stops the strokes.
#include <cstdint>
#include <string>

namespace rsms::health {

class ExternalWatchdog {
 public:
  virtual ~ExternalWatchdog() = default;
  // One stroke; false when it could not be delivered (the reason in last_error()).
  virtual bool stroke() = 0;
  virtual const std::string& last_error() const = 0;
};

// A watchdog device or file at a path: each stroke writes one byte ('.') to it. /dev/watchdog-like devices
// take any byte as a keep-alive; a regular file grows by one byte a stroke (a test or a supervisor reads it);
// a fifo needs its reader (opened non-blocking: a stroke with no reader fails, it does not block the loop).
class DeviceWatchdog final : public ExternalWatchdog {
 public:
  // Opens `path` for writing (a regular file is created if missing). Throws std::runtime_error naming the
  // path and the error when it cannot be opened.
  explicit DeviceWatchdog(std::string path);
  ~DeviceWatchdog() override;
  DeviceWatchdog(const DeviceWatchdog&) = delete;
  DeviceWatchdog& operator=(const DeviceWatchdog&) = delete;

  bool stroke() override;
  const std::string& last_error() const override { return error_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int fd_ = -1;
  std::string error_;
};

}  // namespace rsms::health
