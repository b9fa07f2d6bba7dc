// --realtime PRIO: every thread of an airborne process (its own, the runtime's, Fast DDS's) runs at SCHED_FIFO;
// a priority out of range is a usage error.
#include <dirent.h>
#include <gtest/gtest.h>
#include <sched.h>
#include <unistd.h>

#include <csignal>
#include <string>
#include <vector>

#include "tests/support/requirement_tag.hpp"
#include "tests/support/subprocess.hpp"

namespace {

std::vector<int> threads_of(int pid) {
  std::vector<int> tids;
  if (DIR* d = opendir(("/proc/" + std::to_string(pid) + "/task").c_str())) {
    while (const dirent* e = readdir(d)) {
      if (e->d_name[0] != '.') tids.push_back(std::stoi(e->d_name));
    }
    closedir(d);
  }
  return tids;
}

}  // namespace

TEST(Realtime, EveryThreadOfTheProcessRunsAtTheRequestedFifoPriority) {
  RSMS_VERIFIES("LLR-PRC-005");
  if (geteuid() != 0) GTEST_SKIP() << "SCHED_FIFO needs root (CI is)";
  const std::string domain = std::to_string(60 + (getpid() + 131) % 150);
  rsms::test::ChildProcess estimation(
      RSMS_CLI_PATH, {"estimation", "--role", "primary", "--realtime", "7", "--domain", domain, "--partition",
                      "rsms-rt-" + std::to_string(getpid()), "--duration", "20"});
  ASSERT_TRUE(estimation.wait_for_output("rsms estimation: primary on DDS domain", 10)) << estimation.output_so_far();
  const auto tids = threads_of(estimation.pid());
  ASSERT_GE(tids.size(), 3u) << "the process, its runtime and Fast DDS's threads";
  for (const int tid : tids) {
    sched_param param{};
    EXPECT_EQ(sched_getscheduler(tid), SCHED_FIFO) << "thread " << tid;
    ASSERT_EQ(sched_getparam(tid, &param), 0);
    EXPECT_EQ(param.sched_priority, 7) << "thread " << tid;
  }
  estimation.signal(SIGTERM);
  EXPECT_EQ(estimation.wait(10).exit_code, 0);
}

TEST(Realtime, APriorityOutOfRangeIsAUsageError) {
  RSMS_VERIFIES_INTERFACE_ONLY("LLR-PRC-005");
  for (const std::vector<std::string>& command :
       {std::vector<std::string>{"run"}, {"acquisition", "--simulate"}, {"estimation"}, {"health"}}) {
    auto args = command;
    args.insert(args.end(), {"--realtime", "100"});
    const auto r = rsms::test::run_process(RSMS_CLI_PATH, args);
    EXPECT_EQ(r.exit_code, 2) << command[0] << ": " << r.output;
    EXPECT_NE(r.output.find("--realtime must be 0..99 (got 100)"), std::string::npos) << command[0] << ": " << r.output;
  }
}
