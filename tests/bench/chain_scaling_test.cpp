// The host-chain scaling tool (issue 9): several blades' acquisition and estimation on one thread, fed by real
// ptys. Correctness of its report only (loss, VALID count, CPU per blade); the speed figures are bench/run's.
#include <gtest/gtest.h>

#include <regex>
#include <string>

#include "tests/support/requirement_tag.hpp"
#include "tests/support/subprocess.hpp"

TEST(ChainScaling, ThreeBladesAreEachAcquiredAndEstimatedWithNoLossAndTheirCostReported) {
  RSMS_VERIFIES("LLR-BENCH-003");
  const auto r =
      rsms::test::run_process(RSMS_THROUGHPUT_PATH, {"--estimate", "--blades", "3", "--rate", "70", "--duration", "1"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("3 blade(s)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("MISSING 0"), std::string::npos) << r.output;
  // Every sample of the window, of every blade, estimated VALID on the acquisition's thread.
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.output, m, std::regex(R"((\d+) of (\d+) samples VALID)"))) << r.output;
  EXPECT_EQ(m[1], m[2]);
  EXPECT_GE(std::stoi(m[2]), 3 * 60) << "about 70 per blade in 1 s";
  EXPECT_TRUE(std::regex_search(r.output, std::regex(R"(per blade: [0-9.]+ % of one core)"))) << r.output;
  EXPECT_NE(r.output.find("PASSED: 70 stereo frames/s per blade, loss 0"), std::string::npos) << r.output;
}

TEST(ChainScaling, ABadOptionIsAUsageError) {
  RSMS_VERIFIES_INTERFACE_ONLY("LLR-BENCH-003");
  const auto r = rsms::test::run_process(RSMS_THROUGHPUT_PATH, {"--blades", "0"});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("usage: rsms_acquisition_throughput"), std::string::npos) << r.output;
}
