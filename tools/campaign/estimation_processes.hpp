#pragma once
// EstimationProcesses: the estimation of a fault campaign in processes of its own (`rsms estimation --role
// primary` and `--role backup`, children of the campaign), so that the campaign can SIGKILL them as the
// "estimation killed" faults say and start them again afterwards. Each child's output goes to a log file in the
// campaign's folder. Ground side; POSIX fork/exec of this same executable.
#include <sys/types.h>

#include <string>
#include <vector>

namespace rsms::campaign {

class EstimationProcesses {
 public:
  // `program`: the rsms executable; `bus_args`: the DDS options every child gets (--domain, --partition);
  // `log_dir`: where the children's output goes (created if missing); `launcher`: when not empty, the command
  // that runs the child (its first word the program, the rsms command line appended: `ip netns exec NS env ...`
  // puts the estimation on another computer of the lab).
  EstimationProcesses(std::string program, std::vector<std::string> bus_args, std::string log_dir,
                      std::vector<std::string> launcher = {});
  ~EstimationProcesses();  // SIGKILLs and reaps whatever still runs
  EstimationProcesses(const EstimationProcesses&) = delete;
  EstimationProcesses& operator=(const EstimationProcesses&) = delete;

  // Starts the role ("primary" or "backup") unless it runs; throws std::runtime_error naming the program.
  void start(const std::string& role);
  // SIGKILL to every role named (at once: they die together), then reaps them; nothing for a role not running.
  void kill(const std::vector<std::string>& roles);
  bool running(const std::string& role) const;
  // SIGTERM to every child (a clean DDS shutdown), then waits up to `timeout_s` each before SIGKILL.
  void stop_all(double timeout_s = 5.0);

  std::uint64_t starts() const { return starts_; }
  std::uint64_t kills() const { return kills_; }
  std::string log_dir() const { return log_dir_; }

 private:
  struct Child {
    std::string role;
    pid_t pid = -1;
  };
  Child* find(const std::string& role);
  const Child* find(const std::string& role) const;

  std::string program_;
  std::vector<std::string> bus_args_;
  std::string log_dir_;
  std::vector<std::string> launcher_;
  std::vector<Child> children_;
  std::uint64_t starts_ = 0, kills_ = 0;
};

}  // namespace rsms::campaign
