#include "flight/device_access.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

namespace rsms::deployment {

std::string serial_device_problem(const std::string& path) {
  // O_NONBLOCK: a tty with modem control would otherwise wait for carrier; O_NOCTTY: a tty opened by a daemon
  // must not become its controlling terminal (a hang-up on it would then signal the process).
  const int fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return std::strerror(errno);
  const bool terminal = ::isatty(fd) == 1;
  ::close(fd);
  return terminal ? "" : "is not a terminal";
}

std::string readable_file_problem(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) return "is a directory";
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return std::strerror(errno);
  ::close(fd);
  return "";
}

}  // namespace rsms::deployment
