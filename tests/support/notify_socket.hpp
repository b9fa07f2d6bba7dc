#pragma once
// A NOTIFY_SOCKET of a test's own: the unix datagram socket systemd gives a unit for sd_notify, bound at a fresh
// path; $NOTIFY_SOCKET names it while it lives (for this process and the programs it starts).
#include <chrono>
#include <string>
#include <vector>

namespace rsms::test {

class NotifySocket {
 public:
  NotifySocket();  // throws std::runtime_error naming the path when it cannot bind
  ~NotifySocket();
  NotifySocket(const NotifySocket&) = delete;
  NotifySocket& operator=(const NotifySocket&) = delete;

  const std::string& path() const { return path_; }

  struct Message {
    std::chrono::steady_clock::time_point at;  // when it was received
    std::string text;
  };
  // Every datagram that arrives within `within`.
  std::vector<Message> receive_for(std::chrono::milliseconds within) const;

 private:
  std::string path_;
  int fd_ = -1;
};

}  // namespace rsms::test
