#include "tools/netlab/netns_lab.hpp"

#include <fcntl.h>
#include <sched.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <regex>
#include <stdexcept>

namespace rsms::netlab {

namespace {

struct CommandResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr
};

// Runs `program args...` and collects its output (fork and exec: no shell, no quoting).
CommandResult run_command(const std::string& program, const std::vector<std::string>& args) {
  int fds[2];
  if (pipe(fds) != 0) throw std::runtime_error("netns lab: pipe failed");
  std::vector<std::string> argv_text{program};
  argv_text.insert(argv_text.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_text) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("netns lab: cannot fork for " + program);
  if (pid == 0) {
    dup2(fds[1], STDOUT_FILENO);
    dup2(fds[1], STDERR_FILENO);
    close(fds[0]);
    close(fds[1]);
    execv(program.c_str(), argv.data());
    _exit(127);
  }
  close(fds[1]);
  CommandResult r;
  char buffer[4096];
  for (ssize_t n; (n = read(fds[0], buffer, sizeof buffer)) != 0;) {
    if (n < 0) {
      if (errno == EINTR) continue;
      break;
    }
    r.output.append(buffer, static_cast<std::size_t>(n));
  }
  close(fds[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return r;
}

// Runs `ip args...` (or another tool) and throws with its output when it fails.
std::string must(const std::string& program, const std::vector<std::string>& args) {
  const auto r = run_command(program, args);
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
  if (run_command(exec_program(), {"netns", "add", probe}).exit_code != 0) return "cannot create a network namespace";
  run_command(exec_program(), {"netns", "del", probe});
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
    for (auto it = created_.rbegin(); it != created_.rend(); ++it) run_command(exec_program(), {"netns", "del", *it});
    throw;
  }
}

NetnsLab::~NetnsLab() {
  // Deleting a namespace deletes its veth end, and with it the peer in the switch.
  for (auto it = created_.rbegin(); it != created_.rend(); ++it) run_command(exec_program(), {"netns", "del", *it});
}

const NetnsLab::Computer& NetnsLab::find(const std::string& host) const {
  const auto found = computers_.find(host);
  if (found == computers_.end()) throw std::runtime_error("netns lab: no host '" + host + "'");
  return found->second;
}

std::vector<std::string> NetnsLab::launcher(const std::string& host, const std::vector<std::string>& extra_env) const {
  const Computer& c = find(host);
  std::vector<std::string> out{exec_program(), "netns", "exec", c.ns, "env", "RSMS_DDS_PROFILE=deployment"};
  out.push_back("RSMS_DDS_INTERFACES=" + c.address);
  out.insert(out.end(), extra_env.begin(), extra_env.end());
  return out;
}

std::vector<std::string> NetnsLab::exec_args(const std::string& host, const std::string& program,
                                             const std::vector<std::string>& args,
                                             const std::vector<std::string>& extra_env) const {
  std::vector<std::string> out = launcher(host, extra_env);
  out.erase(out.begin());  // exec_program() itself
  out.push_back(program);
  out.insert(out.end(), args.begin(), args.end());
  return out;
}

void NetnsLab::enter(const std::string& host) const {
  const std::string ns = find(host).ns;
  const auto threads =
      std::distance(std::filesystem::directory_iterator("/proc/self/task"), std::filesystem::directory_iterator());
  if (threads != 1)
    throw std::runtime_error("netns lab: cannot move onto " + host + " with " + std::to_string(threads) +
                             " threads running (only a single-threaded process moves as a whole)");
  const std::string path = "/var/run/netns/" + ns;
  const int fd = open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw std::runtime_error("netns lab: cannot open " + path);
  const int r = setns(fd, CLONE_NEWNET);
  close(fd);
  if (r != 0) throw std::runtime_error("netns lab: setns onto " + path + " failed");
}

void NetnsLab::set_link(const std::string& host, bool up) const {
  ip({"-n", switch_ns_, "link", "set", find(host).port, up ? "up" : "down"});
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

}  // namespace rsms::netlab
