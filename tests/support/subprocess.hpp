#pragma once
// Runs a real program for integration tests and captures what it printed.
#include <string>
#include <vector>

namespace rsms::test {

struct ProcessResult {
  int exit_code = -1;  // the program's exit status, or 128 + signal when it was killed
  std::string output;  // standard output and standard error, interleaved
};

// Runs `program` with `args` (no shell: arguments are passed as they are) and waits for it.
// `extra_env` entries ("NAME=value") are added to this process's environment for the child.
ProcessResult run_process(const std::string& program, const std::vector<std::string>& args,
                          const std::vector<std::string>& extra_env = {});

// A program running in the background (for tests that kill or signal it). Its output goes to a temporary
// file, read by wait(). The destructor kills it (SIGKILL) if it is still running.
class ChildProcess {
 public:
  ChildProcess(const std::string& program, const std::vector<std::string>& args);
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  int pid() const { return pid_; }
  void signal(int signal_number) const;
  // Waits for the program to end (at most `timeout_s`, then SIGKILL) and returns its exit code and output.
  ProcessResult wait(double timeout_s = 30.0);
  // What it printed so far.
  std::string output_so_far() const;
  // Waits (bounded, polling every 50 ms) until it has printed `text`; false when `timeout_s` passed first.
  bool wait_for_output(const std::string& text, double timeout_s) const;

 private:
  int pid_ = -1;
  std::string output_path_;
  bool finished_ = false;
};

}  // namespace rsms::test
