#include "tests/integration/multihost/netns_lab.hpp"

#include <unistd.h>

#include <regex>
#include <stdexcept>

#include "tests/support/subprocess.hpp"

namespace rsms::test {

namespace {

// Runs `ip args...` (or another tool) and throws with its output when it fails.
std::string must(const std::string& program, const std::vector<std::string>& args) {
  const auto r = run_process(program, args);
  if (r.exit_code != 0) {
    std::string line = program;
    for (const auto& a : args) line += " " + a;
    throw std::runtime_error("netns lab: '" + line + "' failed (" + std::to_string(r.exit_code) + "): " + r.output);
  }
  return r.output;
}

std::string ip(const std::vector<std::string>& args) { return must(NetnsLab::exec_program(), args); }

}  // namespace

std::string NetnsLab::unavailable_reason() {
  if (geteuid() != 0) return "the multi-host lab needs root (network namespaces)";
  if (access(exec_program(), X_OK) != 0) return std::string(exec_program()) + " is missing (iproute2)";
  if (access("/usr/sbin/nft", X_OK) != 0) return "/usr/sbin/nft is missing (nftables)";
  const std::string probe = "rsms-probe-" + std::to_string(getpid());
  if (run_process(exec_program(), {"netns", "add", probe}).exit_code != 0) return "cannot create a network namespace";
  run_process(exec_program(), {"netns", "del", probe});
  return {};
}

NetnsLab::NetnsLab(const std::string& tag, const std::vector<Host>& hosts) {
  try {
    switch_ns_ = "rsms-" + tag + "-switch";
    ip({"netns", "add", switch_ns_});
    created_.push_back(switch_ns_);
    // Multicast snooping off: the bridge floods multicast like a plain switch without an IGMP querier would
    // not reliably do.
    ip({"-n", switch_ns_, "link", "add", "br0", "type", "bridge", "mcast_snooping", "0"});
    ip({"-n", switch_ns_, "link", "set", "br0", "up"});
    int index = 0;
    for (const auto& host : hosts) {
      Computer c;
      c.address = host.address;
      c.ns = "rsms-" + tag + "-" + host.name;
      c.port = "port" + std::to_string(index++);
      ip({"netns", "add", c.ns});
      created_.push_back(c.ns);
      ip({"-n", switch_ns_, "link", "add", c.port, "type", "veth", "peer", "name", "eth0", "netns", c.ns});
      ip({"-n", switch_ns_, "link", "set", c.port, "master", "br0", "up"});
      ip({"-n", c.ns, "addr", "add", c.address + "/24", "dev", "eth0"});
      ip({"-n", c.ns, "link", "set", "eth0", "up"});
      ip({"-n", c.ns, "link", "set", "lo", "up"});
      computers_.emplace(host.name, c);
    }
  } catch (...) {
    for (auto it = created_.rbegin(); it != created_.rend(); ++it) run_process(exec_program(), {"netns", "del", *it});
    throw;
  }
}

NetnsLab::~NetnsLab() {
  // Deleting a namespace deletes its veth end, and with it the peer in the switch.
  for (auto it = created_.rbegin(); it != created_.rend(); ++it) run_process(exec_program(), {"netns", "del", *it});
}

const NetnsLab::Computer& NetnsLab::find(const std::string& host) const {
  const auto found = computers_.find(host);
  if (found == computers_.end()) throw std::runtime_error("netns lab: no host '" + host + "'");
  return found->second;
}

std::vector<std::string> NetnsLab::exec_args(const std::string& host, const std::string& program,
                                             const std::vector<std::string>& args,
                                             const std::vector<std::string>& extra_env) const {
  const Computer& c = find(host);
  std::vector<std::string> out{
      "netns", "exec", c.ns, "env", "RSMS_DDS_PROFILE=deployment", "RSMS_DDS_INTERFACES=" + c.address};
  out.insert(out.end(), extra_env.begin(), extra_env.end());
  out.push_back(program);
  out.insert(out.end(), args.begin(), args.end());
  return out;
}

void NetnsLab::block_multicast() {
  for (const auto& [name, c] : computers_) {
    ip({"netns", "exec", c.ns, "nft", "add", "table", "ip", "rsms_lab"});
    ip({"netns", "exec", c.ns, "nft", "add", "chain", "ip", "rsms_lab", "out",
        "{ type filter hook output priority 0 ; }"});
    ip({"netns", "exec", c.ns, "nft", "add", "rule", "ip", "rsms_lab", "out", "ip", "daddr", "224.0.0.0/4", "counter",
        "drop"});
  }
}

std::uint64_t NetnsLab::multicast_dropped(const std::string& host) const {
  const std::string listing = ip({"netns", "exec", find(host).ns, "nft", "list", "chain", "ip", "rsms_lab", "out"});
  std::smatch m;
  static const std::regex kPackets("counter packets ([0-9]+)");
  return std::regex_search(listing, m, kPackets) ? std::stoull(m[1]) : 0;
}

std::uint64_t NetnsLab::switch_port_bytes(const std::string& host) const {
  const std::string json = ip({"-j", "-s", "-n", switch_ns_, "link", "show", "dev", find(host).port});
  static const std::regex kBytes("\"bytes\":([0-9]+)");
  std::uint64_t total = 0;
  for (auto it = std::sregex_iterator(json.begin(), json.end(), kBytes); it != std::sregex_iterator(); ++it) {
    total += std::stoull((*it)[1]);
  }
  return total;
}

}  // namespace rsms::test
