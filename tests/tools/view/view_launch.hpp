#pragma once
// Starts `rsms view` (and `rsms run`) as real processes for the live view's tests, each test on its own DDS
// domain and partition (loopback: the default participant profile), and reads back the port it serves.
#include <gtest/gtest.h>
#include <unistd.h>

#include <csignal>

#include <memory>
#include <regex>
#include <string>
#include <vector>

#include "tests/support/subprocess.hpp"

namespace rsms::test {

// This test process's own DDS domain and partition (gtest_discover_tests runs every TEST in its own process).
inline std::string view_test_domain() { return std::to_string(20 + getpid() % 200); }
inline std::string view_test_partition() { return "rsms-view-test-" + std::to_string(getpid()); }

// A running `rsms view`, stopped cleanly (SIGINT, then its exit awaited) when it goes out of scope, so that its
// participant leaves the bus as in use (a SIGKILL would leave its shared-memory files behind).
struct RunningView {
  std::unique_ptr<ChildProcess> process;
  std::uint16_t port = 0;  // 0: it did not start (the test has failed already)

  RunningView() = default;
  RunningView(RunningView&&) = default;
  RunningView& operator=(RunningView&&) = default;
  ~RunningView() { stop(); }
  // SIGINT and its exit (15 s at most); nothing when it has ended already.
  ProcessResult stop() {
    if (!process) return {};
    process->signal(SIGINT);
    return process->wait(15);
  }
};

// `rsms view --port 0 --domain D --partition P extra...`; waits (10 s at most) for the URL it prints.
inline RunningView start_view(const std::vector<std::string>& extra) {
  std::vector<std::string> args{
      "view", "--port", "0", "--domain", view_test_domain(), "--partition", view_test_partition()};
  args.insert(args.end(), extra.begin(), extra.end());
  RunningView view;
  view.process = std::make_unique<ChildProcess>(RSMS_CLI_PATH, args);
  if (!view.process->wait_for_output("/ (DDS domain", 10)) {
    ADD_FAILURE() << "rsms view printed no URL: " << view.process->output_so_far();
    return view;
  }
  std::smatch m;
  const std::string out = view.process->output_so_far();
  if (std::regex_search(out, m, std::regex("serving http://127\\.0\\.0\\.1:([0-9]+)/"))) {
    view.port = static_cast<std::uint16_t>(std::stoi(m[1]));
  } else {
    ADD_FAILURE() << "rsms view does not serve on loopback: " << out;
  }
  return view;
}

// `rsms run --domain D --partition P --quiet extra...` in the background.
inline std::unique_ptr<ChildProcess> start_run(const std::vector<std::string>& extra) {
  std::vector<std::string> args{"run", "--domain", view_test_domain(), "--partition", view_test_partition(), "--quiet"};
  args.insert(args.end(), extra.begin(), extra.end());
  return std::make_unique<ChildProcess>(RSMS_CLI_PATH, args);
}

}  // namespace rsms::test
