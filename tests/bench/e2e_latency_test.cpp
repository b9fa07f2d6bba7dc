// rsms_e2e_latency on a real bus (loopback UDP, a domain and partitions of its own), ~300 samples per path
// in each mode: the report must hold both paths with every sample received and ordered, positive
// percentiles. Not a timing check (the targets are measured by bench/run, on a quiet machine).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include "tests/support/requirement_tag.hpp"
#include "tests/support/subprocess.hpp"

namespace {

std::string read_file(const std::filesystem::path& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// The object of path `name` ({"description": ..., "p50_ns": ...}), or "" if absent.
std::string path_object(const std::string& json, const std::string& name) {
  const std::regex pattern("\"" + name + "\": (\\{[^}]*\\})");
  std::smatch m;
  return std::regex_search(json, m, pattern) ? m[1].str() : std::string();
}

long long field(const std::string& object, const std::string& key) {
  const std::regex pattern("\"" + key + "\": (-?[0-9]+)");
  std::smatch m;
  return std::regex_search(object, m, pattern) ? std::stoll(m[1].str()) : -1;
}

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
  const std::string json = read_file(json_path);
  std::filesystem::remove(json_path);
  EXPECT_NE(json.find("\"mode\": \"" + mode + "\""), std::string::npos) << json;
  for (const char* name : {"rsms", "fastdds_bare", "rsms_blade_state", "fastdds_bare_blade_state"}) {
    SCOPED_TRACE(name);
    const std::string p = path_object(json, name);
    ASSERT_FALSE(p.empty()) << json;
    EXPECT_EQ(field(p, "measured"), 300) << p;
    EXPECT_EQ(field(p, "received"), 300) << p;
    EXPECT_EQ(field(p, "lost"), 0) << p;
    const long long min = field(p, "min_ns"), p50 = field(p, "p50_ns"), p90 = field(p, "p90_ns"),
                    p99 = field(p, "p99_ns"), max = field(p, "max_ns");
    EXPECT_GT(min, 0) << p;
    EXPECT_LE(min, p50) << p;
    EXPECT_LE(p50, p90) << p;
    EXPECT_LE(p90, p99) << p;
    EXPECT_LE(p99, max) << p;
  }
  EXPECT_NE(json.find("\"ratio_p99\": "), std::string::npos) << json;
  EXPECT_NE(result.output.find("ratio RSMS / bare"), std::string::npos) << result.output;
  // The estimation path: every BladeState of the virtual rig VALID or MISSING, split at the link (bytes read ->
  // reader).
  const std::string blade = path_object(json, "rsms_blade_state");
  // MISSING only when a frame came too late (a loaded host: late frames are flagged, never estimated); the
  // chain itself makes every other estimate VALID.
  EXPECT_EQ(field(blade, "valid") + field(blade, "missing"), 300) << blade;
  EXPECT_GE(field(blade, "valid"), 150) << blade;
  EXPECT_GT(field(blade, "read_to_reader_p50_ns"), 0) << blade;
  EXPECT_LE(field(blade, "read_to_reader_p50_ns"), field(blade, "read_to_reader_p99_ns")) << blade;
  EXPECT_LE(field(blade, "read_to_reader_p99_ns"), field(blade, "max_ns")) << blade;
  EXPECT_EQ(field(path_object(json, "rsms"), "valid"), -1) << "StereoCentroids has no status";
  // Issue 6's metric: bytes read -> BladeState, beside the bare BladeState p99 of the same run.
  const std::string issue = path_object(json, "issue6");
  ASSERT_FALSE(issue.empty()) << json;
  EXPECT_EQ(field(issue, "p99_ns"), field(blade, "read_to_reader_p99_ns")) << issue;
  EXPECT_EQ(field(issue, "bare_p99_ns"), field(path_object(json, "fastdds_bare_blade_state"), "p99_ns")) << issue;
  EXPECT_NE(issue.find("\"ratio_p99\": "), std::string::npos) << issue;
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
