#include "health/external_watchdog.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace rsms::health {

DeviceWatchdog::DeviceWatchdog(std::string path) : path_(std::move(path)) {
  fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_NONBLOCK | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    throw std::runtime_error("external watchdog " + path_ + ": cannot open for writing: " + std::strerror(errno));
  }
}

DeviceWatchdog::~DeviceWatchdog() {
  if (fd_ >= 0) ::close(fd_);
}

bool DeviceWatchdog::stroke() {
  const char byte = '.';
  if (::write(fd_, &byte, 1) == 1) return true;
  error_ = path_ + ": " + std::strerror(errno);
  return false;
}

}  // namespace rsms::health
