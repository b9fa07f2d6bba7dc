#pragma once
// A real program started in the background, for tests that must signal it while it runs (SIGTERM, SIGKILL):
// tests/support/subprocess.hpp only runs a program to completion. Output goes to a file the test can read.
#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace rsms::test {

class BackgroundProcess {
 public:
  // Starts `program` with `args` (no shell); stdout and stderr go to `output_file`.
  BackgroundProcess(const std::string& program, const std::vector<std::string>& args, const std::string& output_file);
  ~BackgroundProcess();  // SIGKILL and reap if still running
  BackgroundProcess(const BackgroundProcess&) = delete;
  BackgroundProcess& operator=(const BackgroundProcess&) = delete;

  void signal(int sig) const;
  // The exit status (128 + signal when killed), or nothing if it is still running after `bound`.
  std::optional<int> wait(std::chrono::milliseconds bound);
  // What the program printed so far.
  std::string output() const;
  pid_t pid() const { return pid_; }

 private:
  pid_t pid_ = -1;
  std::string output_file_;
  std::optional<int> status_;
};

}  // namespace rsms::test
