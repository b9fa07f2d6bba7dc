// rsms_e2e_latency on a real bus (loopback UDP, a domain and partitions of its own), ~300 samples per path
// in each mode: the report must hold both paths with every sample received and ordered, positive
// percentiles. Not a timing check (the targets are measured by bench/run, on a quiet machine).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/json_files.hpp"
#include "tests/support/requirement_tag.hpp"
#include "tests/support/subprocess.hpp"

namespace {

void check_report(const std::string& mode) {
  const std::filesystem::path json_path =
      std::filesystem::temp_directory_path() / ("rsms-e2e-" + std::to_string(getpid()) + "-" + mode + ".json");
  const int domain = 60 + static_cast<int>((getpid() + (mode == "two-process" ? 1 : 0)) % 150);
  // 250 Hz: a sample every 4 ms leaves room for the coverage build's -O0 estimation (at 1 kHz it fell behind
  // and a third of the BladeState samples were MISSING there); the report's correctness is what is checked.
  const auto result = rsms::test::run_process(
      RSMS_E2E_LATENCY_PATH, {"--samples", "300", "--warmup", "30", "--rate", "250", "--mode", mode, "--domain",
                              std::to_string(domain), "--json", json_path.string()});
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const nlohmann::json json = rsms::test::read_json_file(json_path.string());
  std::filesystem::remove(json_path);
  EXPECT_EQ(json.at("mode").get<std::string>(), mode) << json;
  const nlohmann::json& paths = json.at("paths");
  for (const char* name : {"rsms", "fastdds_bare", "rsms_blade_state", "fastdds_bare_blade_state"}) {
    SCOPED_TRACE(name);
    const nlohmann::json& p = paths.at(name);
    EXPECT_EQ(p.at("measured").get<long long>(), 300) << p;
    EXPECT_EQ(p.at("received").get<long long>(), 300) << p;
    EXPECT_EQ(p.at("lost").get<long long>(), 0) << p;
    const auto min = p.at("min_ns").get<long long>(), p50 = p.at("p50_ns").get<long long>(),
               p90 = p.at("p90_ns").get<long long>(), p99 = p.at("p99_ns").get<long long>(),
               max = p.at("max_ns").get<long long>();
    EXPECT_GT(min, 0) << p;
    EXPECT_LE(min, p50) << p;
    EXPECT_LE(p50, p90) << p;
    EXPECT_LE(p90, p99) << p;
    EXPECT_LE(p99, max) << p;
  }
  EXPECT_TRUE(json.at("ratio_p99").is_number()) << json;
  EXPECT_NE(result.output.find("ratio RSMS / bare"), std::string::npos) << result.output;
  // The estimation path: every BladeState of the virtual rig VALID or MISSING, split at the link (bytes read ->
  // reader).
  const nlohmann::json& blade = paths.at("rsms_blade_state");
  // MISSING only when a frame came too late (a loaded host: late frames are flagged, never estimated); the
  // chain itself makes every other estimate VALID. "Too late" is shown, not assumed: each camera's frames that
  // missed their sample (every MISSING record has both) must each have come after the deadline; a frame the chain
  // lost (never came) makes a MISSING record that a count of VALID + MISSING alone would accept.
  const long long valid = blade.at("valid").get<long long>(), missing = blade.at("missing").get<long long>();
  EXPECT_EQ(valid + missing, 300) << blade;
  const auto never_arrived = blade.at("frames_never_arrived").get<std::vector<long long>>();
  const auto late = blade.at("frames_late").get<std::vector<long long>>();
  ASSERT_EQ(never_arrived.size(), 2u) << blade;
  ASSERT_EQ(late.size(), 2u) << blade;
  for (std::size_t cam = 0; cam < 2; ++cam) {
    EXPECT_GE(never_arrived[cam], missing) << "camera " << cam << ": " << blade;
    EXPECT_EQ(late[cam], never_arrived[cam]) << "camera " << cam << ": a frame was lost, not late: " << blade;
  }
  EXPECT_GE(valid, 150) << blade;
  EXPECT_GT(blade.at("read_to_reader_p50_ns").get<long long>(), 0) << blade;
  EXPECT_LE(blade.at("read_to_reader_p50_ns").get<long long>(), blade.at("read_to_reader_p99_ns").get<long long>())
      << blade;
  EXPECT_LE(blade.at("read_to_reader_p99_ns").get<long long>(), blade.at("max_ns").get<long long>()) << blade;
  EXPECT_FALSE(paths.at("rsms").contains("valid")) << "StereoCentroids has no status";
  // Issue 6's metric: bytes read -> BladeState, beside the bare BladeState p99 of the same run.
  const nlohmann::json& issue = json.at("issue6");
  EXPECT_EQ(issue.at("p99_ns").get<long long>(), blade.at("read_to_reader_p99_ns").get<long long>()) << issue;
  EXPECT_EQ(issue.at("bare_p99_ns").get<long long>(),
            paths.at("fastdds_bare_blade_state").at("p99_ns").get<long long>())
      << issue;
  EXPECT_TRUE(issue.at("ratio_p99").is_number()) << issue;
  EXPECT_NE(result.output.find("issue 6: frame bytes read -> BladeState"), std::string::npos) << result.output;
}

TEST(E2eLatencyTool, SameProcessReportsBothPathsWithOrderedPercentiles) {
  RSMS_VERIFIES("LLR-BENCH-001");
  check_report("same-process");
}

TEST(E2eLatencyTool, TwoProcessReportsBothPathsWithOrderedPercentiles) {
  RSMS_VERIFIES("LLR-BENCH-001");
  check_report("two-process");
}

TEST(E2eLatencyTool, HelpAndUsageErrors) {
  RSMS_VERIFIES_INTERFACE_ONLY("LLR-BENCH-001");
  const auto help = rsms::test::run_process(RSMS_E2E_LATENCY_PATH, {"--help"});
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.output.find("--mode"), std::string::npos) << help.output;
  const auto bad_mode = rsms::test::run_process(RSMS_E2E_LATENCY_PATH, {"--mode", "three-process"});
  EXPECT_EQ(bad_mode.exit_code, 2);
  EXPECT_NE(bad_mode.output.find("three-process"), std::string::npos) << bad_mode.output;
  const auto unknown = rsms::test::run_process(RSMS_E2E_LATENCY_PATH, {"--bogus", "1"});
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.output.find("--bogus"), std::string::npos) << unknown.output;
}

}  // namespace
