// `rsms accuracy --mode images` as a real process: Table 3 rendered, through the smart cameras, measured with
// the calibration the virtual rig estimated from its own rendered views (issue 4 items 4, 5).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "components/estimation/calibration_file.hpp"
#include "components/estimation/target_file.hpp"
#include "simulation/virtual_installation.hpp"
#include "tests/support/requirement_tag.hpp"
#include "tests/support/subprocess.hpp"

namespace {

using rsms::test::run_process;

std::string temp(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("rsms-acc-img-" + std::to_string(getpid()) + "-" + name)).string();
}

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The value of "key": N (integer or number) after `from`.
double number_after(const std::string& json, const std::string& key, std::size_t from = 0) {
  const auto at = json.find("\"" + key + "\": ", from);
  if (at == std::string::npos) return -1e300;
  return std::stod(json.substr(at + key.size() + 4));
}

// The three angles of "key": {"lag": a, "flap": b, "pitch": c} after `from`.
std::array<double, 3> triple_after(const std::string& json, const std::string& key, std::size_t from = 0) {
  const auto at = json.find("\"" + key + "\": {", from);
  if (at == std::string::npos) return {1e300, 1e300, 1e300};
  return {number_after(json, "lag", at), number_after(json, "flap", at), number_after(json, "pitch", at)};
}

// The numbers: pattern C, default lighting and noise, the calibration estimated by the rig itself
// (stereo RMS < 0.2 px, baseline within 0.5 %): all 40 cases give an output, none wrong, max |error| <= 0.1
// deg per angle. The plot is written.
TEST(AccuracyImages, PatternCWithTheSelfEstimatedCalibrationIsWithinATenthOfADegree) {
  RSMS_VERIFIES("LLR-CLI-015", "LLR-CLI-016", "LLR-CLI-017", "LLR-CAL-005");
  const std::string json = temp("c.json"), plot = temp("c.svg");
  const auto r =
      run_process(RSMS_CLI_PATH, {"accuracy", "--mode", "images", "--pattern", "C", "--json", json, "--plot", plot});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("calibration estimated from 20 rendered chessboard views"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("summary (as the paper's Table 4)"), std::string::npos) << r.output;
  const std::string j = read(json);
  EXPECT_NE(j.find("\"source\": \"estimated\""), std::string::npos) << j.substr(0, 400);
  EXPECT_LT(number_after(j, "rms_stereo_px"), 0.2);
  EXPECT_LT(std::abs(number_after(j, "baseline_error_percent")), 0.5);
  const auto summary = j.find("\"summary\": ");
  ASSERT_NE(summary, std::string::npos);
  EXPECT_EQ(number_after(j, "cases", summary), 40);
  EXPECT_EQ(number_after(j, "invalid", summary), 0);
  EXPECT_EQ(number_after(j, "wrong", summary), 0);
  const auto max = triple_after(j, "max_abs_error_deg", summary);
  for (double m : max) EXPECT_LE(m, 0.1) << j.substr(summary);
  for (const std::string key : {"mean_error_deg", "ideal_max_abs_error_deg", "min_abs_error_deg"}) {
    EXPECT_LT(triple_after(j, key, summary)[0], 1e300) << key;  // the centroid mode's keys and Table 4's
  }
  EXPECT_GE(number_after(j, "raw_blobs_wrong", summary), 0);
  EXPECT_NE(read(plot).find("<svg"), std::string::npos);
  std::filesystem::remove(json);
  std::filesystem::remove(plot);
}

// Patterns A, B and C side by side (Table 4), and sunlight: the lower sun adds a blob to both images of every
// case and recovery rejects it (listed per case, recovered, never wrong); the upper sun hides three disks,
// which no recovery may paper over: INVALID, never wrong.
TEST(AccuracyImages, PatternsCompareAndSunlitBlobSetsAreListedRecoveredOrRefused) {
  RSMS_VERIFIES("LLR-CLI-015", "LLR-CLI-016", "LLR-EST-073");
  const std::string plot = temp("abc.png");
  auto r = run_process(RSMS_CLI_PATH,
                       {"accuracy", "--mode", "images", "--pattern", "A,B,C", "--true-calibration", "--plot", plot});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const std::string p : {"A", "B", "C"}) {
    EXPECT_TRUE(std::regex_search(r.output, std::regex("\n" + p + " +\\| +0\\.0"))) << p << "\n" << r.output;
    const std::string file = temp("abc." + p + ".png");
    EXPECT_TRUE(std::filesystem::exists(file)) << file;
    std::filesystem::remove(file);
  }
  const std::string json = temp("sun.json");
  r = run_process(RSMS_CLI_PATH, {"accuracy", "--mode", "images", "--pattern", "C", "--sun", "lower",
                                  "--true-calibration", "--json", json});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("1 blob(s) that are no disk"), std::string::npos) << r.output;
  std::string j = read(json);
  auto summary = j.find("\"summary\": ");
  EXPECT_EQ(number_after(j, "raw_blobs_wrong", summary), 40);
  EXPECT_EQ(number_after(j, "wrong_blobs_after_recovery", summary), 0);
  EXPECT_EQ(number_after(j, "recovered", summary), 40);
  EXPECT_EQ(number_after(j, "wrong", summary), 0);
  r = run_process(RSMS_CLI_PATH, {"accuracy", "--mode", "images", "--pattern", "C", "--sun", "upper",
                                  "--true-calibration", "--json", json});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  j = read(json);
  summary = j.find("\"summary\": ");
  EXPECT_GT(number_after(j, "invalid", summary), 30);
  EXPECT_EQ(number_after(j, "wrong", summary), 0);
  std::filesystem::remove(json);
  r = run_process(RSMS_CLI_PATH, {"accuracy", "--mode", "images", "--true-calibration", "--plot", temp("x.gif")});
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("x.gif: the file must end in .svg or .png"), std::string::npos) << r.output;
}

// `rsms estimate --left IMG --right IMG`: a rendered pair (rsms render) through the smart-camera model gives
// the pose it was rendered at; a missing image and a lone --left are refused naming them.
TEST(EstimateImages, ARenderedPairGivesItsPose) {
  RSMS_VERIFIES("LLR-CLI-018");
  const auto rig = rsms::simulation::default_virtual_installation();
  const std::string calib = temp("calib.yaml"), target = temp("target.yaml"), left = temp("l.png"),
                    right = temp("r.png");
  rsms::estimation::save_calibration(calib, rig.stereo);
  rsms::estimation::save_target(target, rsms::simulation::target_for(rig, rsms::estimation::Pattern::C));
  auto r = run_process(RSMS_CLI_PATH,
                       {"render", "--pose", "3,5,-8", "--out-left", left, "--out-right", right, "--pattern", "C"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = run_process(RSMS_CLI_PATH,
                  {"estimate", "--calib", calib, "--target", target, "--left", left, "--right", right, "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("\"status\": \"VALID\""), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("\"blobs\": [8, 8]"), std::string::npos) << r.output;
  EXPECT_NEAR(number_after(r.output, "lag_deg"), 3.0, 0.1) << r.output;
  EXPECT_NEAR(number_after(r.output, "flap_deg"), 5.0, 0.1) << r.output;
  EXPECT_NEAR(number_after(r.output, "pitch_deg"), -8.0, 0.15) << r.output;
  r = run_process(RSMS_CLI_PATH, {"estimate", "--calib", calib, "--target", target, "--left", left});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--left and --right go together"), std::string::npos) << r.output;
  r = run_process(RSMS_CLI_PATH,
                  {"estimate", "--calib", calib, "--target", target, "--left", left, "--right", temp("none.png")});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("none.png"), std::string::npos) << r.output;
  for (const auto& f : {calib, target, left, right}) std::filesystem::remove(f);
}

}  // namespace
