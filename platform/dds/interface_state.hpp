#pragma once
// The state of the network interfaces a deployment participant is whitelisted to. Why: Fast DDS 2.9 takes its
// interfaces once, when the participant is created, and silently drops a whitelisted interface that is not
// running ("All whitelist interfaces were filtered out"); such a participant stays deaf after the link comes
// back. So a participant is created only once its interfaces are up and have a carrier (the fault campaign
// found it: an estimation process restarted while its link was down never published again).
#include <chrono>
#include <functional>
#include <string>
#include <vector>

namespace rsms::dds {

enum class InterfaceState {
  kRunning,  // an interface with this IPv4 address is up and has a carrier
  kDown,     // the address is on an interface that is down or has no carrier
  kAbsent,   // no interface of this host has the address
};

// The state of the interface that holds `ipv4_address` (getifaddrs).
InterfaceState interface_state(const std::string& ipv4_address);

// Waits until every address is on a running interface, checking every 20 ms, for at most `timeout`. Returns
// the addresses still not running at the end (empty: all running). An absent address is returned at once
// (a configuration error, not a link state); `on_wait` is told once, before the first wait, which ones are
// down.
std::vector<std::string> wait_until_running(const std::vector<std::string>& ipv4_addresses,
                                            std::chrono::milliseconds timeout,
                                            const std::function<void(const std::string& down)>& on_wait = {});

}  // namespace rsms::dds
