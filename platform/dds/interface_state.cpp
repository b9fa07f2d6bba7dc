#include "platform/dds/interface_state.hpp"

#include <arpa/inet.h>
#include <ifaddrs.h>
#include <net/if.h>
#include <netinet/in.h>

#include <thread>

namespace rsms::dds {

InterfaceState interface_state(const std::string& ipv4_address) {
  in_addr wanted{};
  if (inet_pton(AF_INET, ipv4_address.c_str(), &wanted) != 1) return InterfaceState::kAbsent;
  ifaddrs* list = nullptr;
  if (getifaddrs(&list) != 0) return InterfaceState::kAbsent;
  InterfaceState state = InterfaceState::kAbsent;
  for (const ifaddrs* a = list; a != nullptr; a = a->ifa_next) {
    if (a->ifa_addr == nullptr || a->ifa_addr->sa_family != AF_INET) continue;
    if (reinterpret_cast<const sockaddr_in*>(a->ifa_addr)->sin_addr.s_addr != wanted.s_addr) continue;
    const bool running = (a->ifa_flags & IFF_UP) != 0 && (a->ifa_flags & IFF_RUNNING) != 0;
    state = running ? InterfaceState::kRunning : InterfaceState::kDown;
    break;
  }
  freeifaddrs(list);
  return state;
}

std::vector<std::string> wait_until_running(const std::vector<std::string>& ipv4_addresses,
                                            std::chrono::milliseconds timeout,
                                            const std::function<void(const std::string& down)>& on_wait) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  bool told = false;
  for (;;) {
    std::vector<std::string> absent, down;
    for (const auto& address : ipv4_addresses) {
      const InterfaceState s = interface_state(address);
      if (s == InterfaceState::kAbsent) absent.push_back(address);
      if (s == InterfaceState::kDown) down.push_back(address);
    }
    if (!absent.empty()) return absent;
    if (down.empty() || std::chrono::steady_clock::now() >= deadline) return down;
    if (!told && on_wait) {
      std::string text;
      for (const auto& d : down) text += (text.empty() ? "" : ", ") + d;
      on_wait(text);
      told = true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

}  // namespace rsms::dds
