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

}  // namespace rsms::test
