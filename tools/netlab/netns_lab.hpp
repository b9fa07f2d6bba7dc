#pragma once
// A small flight-test network on one machine: one network namespace per computer, each with its own `lo` and
// one Ethernet-like interface (eth0, a veth) plugged into a bridge that lives in a namespace of its own (the
// switch). Processes run on a "computer" with `ip netns exec`, or this process moves onto one (enter()). Used by
// the multi-host tests and by `rsms campaign` for its network partition (a computer's switch port taken down,
// then up). Needs root (CI is); everything is removed again by the destructor. Ground side only.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace rsms::netlab {

class NetnsLab {
 public:
  struct Host {
    std::string name;     // "estimation", "pai", ...
    std::string address;  // its IPv4 address on the lab's /24
  };

  // Empty when this machine can run the lab (root, `ip`, `nft`, namespaces allowed); else why not, for
  // GTEST_SKIP or the campaign's "not injected" line.
  static std::string unavailable_reason();

  // `tag` makes the namespace names unique (the caller's pid). Throws std::runtime_error naming the command
  // that failed.
  NetnsLab(const std::string& tag, const std::vector<Host>& hosts);
  ~NetnsLab();
  NetnsLab(const NetnsLab&) = delete;
  NetnsLab& operator=(const NetnsLab&) = delete;

  // The command line that runs `program args...` on `host` with the deployment profile on its eth0 address,
  // plus `extra_env` ("NAME=value"): arguments of exec_program().
  std::vector<std::string> exec_args(const std::string& host, const std::string& program,
                                     const std::vector<std::string>& args,
                                     const std::vector<std::string>& extra_env = {}) const;
  static const char* exec_program() { return "/usr/sbin/ip"; }
  // The same as a prefix: exec_program() and the arguments before the program (`ip netns exec NS env ...`).
  std::vector<std::string> launcher(const std::string& host, const std::vector<std::string>& extra_env = {}) const;

  // Moves this process onto `host`: every socket opened afterwards is on that computer's network. Only while
  // the process has a single thread (a thread keeps the namespace it was started in); throws otherwise.
  void enter(const std::string& host) const;

  // The cable of `host` at the switch: down (a network partition between it and every other computer) or up.
  void set_link(const std::string& host, bool up) const;

  // No multicast leaves any host (an nft rule drops IPv4 224.0.0.0/4 on output), as on a network that does not
  // carry it; multicast_dropped() counts what the rule dropped on `host`.
  void block_multicast();
  std::uint64_t multicast_dropped(const std::string& host) const;

  // Bytes that went through the switch port of `host` (both directions): proof that traffic crossed the lab.
  std::uint64_t switch_port_bytes(const std::string& host) const;

  const std::string& address(const std::string& host) const { return find(host).address; }

 private:
  struct Computer {
    std::string address;
    std::string ns;
    std::string port;  // the veth end in the switch namespace
  };
  const Computer& find(const std::string& host) const;

  std::string switch_ns_;
  std::map<std::string, Computer> computers_;
  std::vector<std::string> created_;  // namespaces to delete
};

}  // namespace rsms::netlab
