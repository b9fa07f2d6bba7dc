#pragma once
// A small flight-test network on one machine, for the multi-host tests: one network namespace per computer,
// each with its own `lo` and one Ethernet-like interface (eth0, a veth) plugged into a bridge that lives in a
// namespace of its own (the switch). Processes run on a "computer" with `ip netns exec`. Needs root (CI is);
// everything is removed again by the destructor.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace rsms::test {

class NetnsLab {
 public:
  struct Host {
    std::string name;     // "estimation", "pai", ...
    std::string address;  // its IPv4 address on the lab's /24
  };

  // Empty when this machine can run the lab (root, `ip`, `nft`, namespaces allowed); else why not, for
  // GTEST_SKIP.
  static std::string unavailable_reason();

  // `tag` makes the namespace names unique (the test's pid). Throws std::runtime_error naming the command
  // that failed.
  NetnsLab(const std::string& tag, const std::vector<Host>& hosts);
  ~NetnsLab();
  NetnsLab(const NetnsLab&) = delete;
  NetnsLab& operator=(const NetnsLab&) = delete;

  // The command line that runs `program args...` on `host` with the deployment profile on its eth0 address,
  // plus `extra_env` ("NAME=value"): pass it to ChildProcess("/usr/sbin/ip"... ) via exec_program().
  std::vector<std::string> exec_args(const std::string& host, const std::string& program,
                                     const std::vector<std::string>& args,
                                     const std::vector<std::string>& extra_env = {}) const;
  static const char* exec_program() { return "/usr/sbin/ip"; }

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

}  // namespace rsms::test
