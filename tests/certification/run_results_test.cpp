// The test command's results file (scripts/run_results.py): the figures of a run come from the run's own outputs
// (CTest's summary, fuzz/run's table) with the commit it ran at, and an output that is missing or unreadable
// leaves its figures out instead of making them up. A skipped test is counted as not run, never as passed.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "tests/support/json_files.hpp"
#include "tests/support/requirement_tag.hpp"
#include "tests/support/subprocess.hpp"
#include "tests/support/text_files.hpp"

namespace fs = std::filesystem;

namespace {

using rsms::test::write_text_file;

class RunResults : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = rsms::test::fresh_temp_dir("rsms-run-results-"); }
  void TearDown() override { fs::remove_all(dir_); }

  rsms::test::ProcessResult write(std::vector<std::string> args) {
    std::vector<std::string> all{RSMS_RUN_RESULTS_PATH, "--root", RSMS_SOURCE_ROOT, "--out",
                                 (dir_ / "results.json").string()};
    all.insert(all.end(), args.begin(), args.end());
    return rsms::test::run_process(RSMS_PYTHON, all);
  }
  nlohmann::json figures() const { return rsms::test::read_json_file(dir_ / "results.json").at("figures"); }

  fs::path dir_;
};

constexpr const char* kCtestOutput =
    "439/443 Test #12: Something ... Passed 1.00 sec\n"
    "99% tests passed, 2 tests failed out of 443\n\n"
    "Total Test time (real) = 566.01 sec\n\n"
    "The following tests did not run:\n"
    "\t 61 - CampaignProcess.ANetworkPartitionIsDetected (Skipped)\n\n"
    "The following tests FAILED:\n"
    "\t 62 - CampaignProcess.Other (Failed)\n";

constexpr const char* kFuzzOutput =
    "target                       runs    runs/s     cov   edges   cov %  corpus result\n"
    "frame_decoder             1288249     21118     159     386    41.2     256 ok\n"
    "calibration_loader         366439      6007    1141    3092    36.9     430 FINDING\n";

TEST_F(RunResults, CountsComeFromTheRunsOwnOutputsAndASkipIsNotAPass) {
  RSMS_VERIFIES("LLR-CERT-021");
  write_text_file(dir_ / "ctest.txt", kCtestOutput);
  write_text_file(dir_ / "fuzz.txt", kFuzzOutput);
  const auto r = write({"--phase", "sanitize", "FAILED", "1169", "--ctest", "sanitize", (dir_ / "ctest.txt").string(),
                        "--phase", "fuzz", "passed", "195", "--fuzz", (dir_ / "fuzz.txt").string(), "--total", "1400"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json f = figures();
  EXPECT_EQ(f.at("sanitize.tests").get<int>(), 443) << f;
  EXPECT_EQ(f.at("sanitize.tests_failed").get<int>(), 2) << f;
  EXPECT_EQ(f.at("sanitize.not_run").get<int>(), 1) << f;
  EXPECT_EQ(f.at("sanitize.tests_passed").get<int>(), 440) << "443 less 2 failed less 1 skipped: " << f;
  EXPECT_EQ(f.at("sanitize.passed").get<int>(), 0) << f;
  EXPECT_EQ(f.at("sanitize.seconds").at("value").get<int>(), 1169) << f;
  EXPECT_EQ(f.at("sanitize.seconds").at("unit").get<std::string>(), "s") << f;
  EXPECT_EQ(f.at("fuzz.passed").get<int>(), 1) << f;
  EXPECT_EQ(f.at("fuzz.frame_decoder.runs").get<long long>(), 1288249) << f;
  EXPECT_DOUBLE_EQ(f.at("fuzz.frame_decoder.cov_percent").get<double>(), 41.2) << f;
  EXPECT_EQ(f.at("fuzz.calibration_loader.finding").get<int>(), 1) << f;
  EXPECT_EQ(f.at("fuzz.targets").get<int>(), 2) << f;
  EXPECT_EQ(f.at("fuzz.findings").get<int>(), 1) << f;
  EXPECT_EQ(f.at("total.seconds").at("value").get<int>(), 1400) << f;
  // The run: this tree's commit, so that check_figures.py can resolve it in the history.
  const nlohmann::json run = rsms::test::read_json_file(dir_ / "results.json").at("run");
  const auto head = rsms::test::run_process(RSMS_GIT, {"-C", RSMS_SOURCE_ROOT, "rev-parse", "HEAD"});
  ASSERT_EQ(head.exit_code, 0) << head.output;
  EXPECT_EQ(run.at("commit").get<std::string>(), head.output.substr(0, 40)) << run;
  EXPECT_EQ(run.at("id").get<std::string>().rfind("run-tests-", 0), 0U) << run;
}

TEST_F(RunResults, AnOutputThatIsMissingOrHasNoSummaryLeavesItsFiguresOut) {
  RSMS_VERIFIES("LLR-CERT-021");
  // A suite whose build failed never printed its summary; a fuzz phase that stopped before its table.
  write_text_file(dir_ / "ctest.txt", "FAILED: tools/rsms/CMakeFiles/rsms.dir/cmd_run.cpp.o\n");
  write_text_file(dir_ / "fuzz.txt", "fuzz: frame_decoder for 60 s\n");
  const auto r = write({"--phase", "suite", "FAILED", "12", "--ctest", "suite", (dir_ / "ctest.txt").string(),
                        "--ctest", "sanitize", (dir_ / "absent.txt").string(), "--fuzz", (dir_ / "fuzz.txt").string()});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json f = figures();
  EXPECT_EQ(f.at("suite.passed").get<int>(), 0) << f;
  for (const char* key : {"suite.tests", "suite.tests_passed", "sanitize.tests", "sanitize.tests_passed",
                          "fuzz.targets", "fuzz.findings"})
    EXPECT_FALSE(f.contains(key)) << key << " made up: " << f;
  EXPECT_NE(r.output.find("no CTest summary line"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("absent.txt"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("no fuzz/run table"), std::string::npos) << r.output;
}

}  // namespace
