#include "tools/campaign/estimation_processes.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <stdexcept>
#include <thread>

namespace rsms::campaign {

namespace {

// Waits for `pid` up to `timeout_s`; true when it was reaped.
bool reap_within(pid_t pid, double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  for (;;) {
    int status = 0;
    const pid_t r = waitpid(pid, &status, WNOHANG);
    if (r == pid || r < 0) return true;
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

}  // namespace

EstimationProcesses::EstimationProcesses(std::string program, std::vector<std::string> bus_args, std::string log_dir,
                                         std::vector<std::string> launcher)
    : program_(std::move(program)),
      bus_args_(std::move(bus_args)),
      log_dir_(std::move(log_dir)),
      launcher_(std::move(launcher)) {
  std::filesystem::create_directories(log_dir_);
}

EstimationProcesses::~EstimationProcesses() {
  for (auto& c : children_) {
    if (c.pid > 0) {
      ::kill(c.pid, SIGKILL);
      reap_within(c.pid, 5.0);
    }
  }
}

EstimationProcesses::Child* EstimationProcesses::find(const std::string& role) {
  for (auto& c : children_)
    if (c.role == role) return &c;
  return nullptr;
}

const EstimationProcesses::Child* EstimationProcesses::find(const std::string& role) const {
  for (const auto& c : children_)
    if (c.role == role) return &c;
  return nullptr;
}

bool EstimationProcesses::running(const std::string& role) const {
  const Child* c = find(role);
  return c != nullptr && c->pid > 0;
}

void EstimationProcesses::start(const std::string& role) {
  if (running(role)) return;
  // The launcher execs in place (`ip netns exec`, `env`), so the pid is the estimation's own: SIGKILL reaches it.
  std::vector<std::string> args = launcher_;
  args.insert(args.end(), {program_, "estimation", "--role", role});
  args.insert(args.end(), bus_args_.begin(), bus_args_.end());
  const std::string executable = args.front();
  const std::string log = log_dir_ + "/estimation-" + role + "-" + std::to_string(starts_) + ".log";
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("cannot fork for " + program_ + " estimation --role " + role);
  if (pid == 0) {
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      dup2(fd, STDOUT_FILENO);
      dup2(fd, STDERR_FILENO);
      close(fd);
    }
    execv(executable.c_str(), argv.data());
    _exit(127);
  }
  Child* c = find(role);
  if (c == nullptr) {
    children_.push_back({role, pid});
  } else {
    c->pid = pid;
  }
  ++starts_;
}

void EstimationProcesses::kill(const std::vector<std::string>& roles) {
  std::vector<Child*> killed;
  for (const auto& role : roles) {
    Child* c = find(role);
    if (c == nullptr || c->pid <= 0) continue;
    ::kill(c->pid, SIGKILL);
    killed.push_back(c);
  }
  for (Child* c : killed) {
    reap_within(c->pid, 5.0);
    c->pid = -1;
    ++kills_;
  }
}

void EstimationProcesses::stop_all(double timeout_s) {
  for (auto& c : children_)
    if (c.pid > 0) ::kill(c.pid, SIGTERM);
  for (auto& c : children_) {
    if (c.pid <= 0) continue;
    if (!reap_within(c.pid, timeout_s)) {
      ::kill(c.pid, SIGKILL);
      reap_within(c.pid, 5.0);
    }
    c.pid = -1;
  }
}

}  // namespace rsms::campaign
