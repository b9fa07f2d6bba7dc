#include "tests/support/notify_socket.hpp"

#include <sys/socket.h>
#include <sys/time.h>
#include <sys/un.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>

namespace rsms::test {

NotifySocket::NotifySocket() {
  static std::atomic<int> count{0};
  path_ = (std::filesystem::temp_directory_path() /
           ("rsms-notify-" + std::to_string(getpid()) + "-" + std::to_string(count++) + ".sock"))
              .string();
  ::unlink(path_.c_str());
  fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  path_.copy(addr.sun_path, sizeof(addr.sun_path) - 1);
  if (fd_ < 0 || ::bind(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof(addr)) != 0) {
    if (fd_ >= 0) ::close(fd_);
    throw std::runtime_error("notify socket: cannot bind " + path_);
  }
  ::setenv("NOTIFY_SOCKET", path_.c_str(), 1);
}

NotifySocket::~NotifySocket() {
  ::unsetenv("NOTIFY_SOCKET");
  ::close(fd_);
  ::unlink(path_.c_str());
}

std::vector<NotifySocket::Message> NotifySocket::receive_for(std::chrono::milliseconds within) const {
  using Clock = std::chrono::steady_clock;
  std::vector<Message> out;
  const auto end = Clock::now() + within;
  for (auto now = Clock::now(); now < end; now = Clock::now()) {
    const auto left = std::chrono::duration_cast<std::chrono::microseconds>(end - now);
    timeval tv{static_cast<time_t>(left.count() / 1000000), static_cast<suseconds_t>(left.count() % 1000000)};
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof(tv));
    char buffer[256];
    const ssize_t n = ::recv(fd_, buffer, sizeof(buffer), 0);
    if (n > 0) out.push_back({Clock::now(), std::string(buffer, static_cast<std::size_t>(n))});
  }
  return out;
}

}  // namespace rsms::test
