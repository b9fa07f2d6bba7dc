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
#include "tests/support/json_files.hpp"
#include "tests/support/requirement_tag.hpp"
#include "tests/support/subprocess.hpp"

namespace {

using rsms::test::run_process;

std::string temp(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("rsms-acc-img-" + std::to_string(getpid()) + "-" + name)).string();
}

// The first line of `output` that is a JSON object, parsed (null, and a test failure, when there is none).
nlohmann::json json_line(const std::string& output) {
  std::istringstream in(output);
  for (std::string line; std::getline(in, line);) {
    if (line.starts_with("{")) return rsms::test::parse_json(line);
  }
  ADD_FAILURE() << "no JSON line in " << output;
  return nullptr;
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
  const nlohmann::json j = rsms::test::read_json_file(json);
  const nlohmann::json& calibration = j.at("calibration");
  EXPECT_EQ(calibration.at("source").get<std::string>(), "estimated") << calibration;
  EXPECT_LT(calibration.at("rms_stereo_px").get<double>(), 0.2);
  EXPECT_LT(std::abs(calibration.at("baseline_error_percent").get<double>()), 0.5);
  const nlohmann::json& summary = j.at("summary");
  EXPECT_EQ(summary.at("cases").get<int>(), 40);
  EXPECT_EQ(summary.at("invalid").get<int>(), 0);
  EXPECT_EQ(summary.at("wrong").get<int>(), 0);
  for (const char* angle : {"lag", "flap", "pitch"}) {
    EXPECT_LE(summary.at("max_abs_error_deg").at(angle).get<double>(), 0.1) << summary;
    for (const char* key : {"mean_error_deg", "ideal_max_abs_error_deg", "min_abs_error_deg"}) {
      EXPECT_TRUE(summary.at(key).at(angle).is_number()) << key;  // the centroid mode's keys and Table 4's
    }
  }
  EXPECT_GE(summary.at("raw_blobs_wrong").get<int>(), 0);
  EXPECT_EQ(j.at("cases").size(), 40u);
  EXPECT_NE(rsms::test::read_text_file(plot).find("<svg"), std::string::npos);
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
  nlohmann::json summary = rsms::test::read_json_file(json).at("summary");
  EXPECT_EQ(summary.at("raw_blobs_wrong").get<int>(), 40);
  EXPECT_EQ(summary.at("wrong_blobs_after_recovery").get<int>(), 0);
  EXPECT_EQ(summary.at("recovered").get<int>(), 40);
  EXPECT_EQ(summary.at("wrong").get<int>(), 0);
  r = run_process(RSMS_CLI_PATH, {"accuracy", "--mode", "images", "--pattern", "C", "--sun", "upper",
                                  "--true-calibration", "--json", json});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  summary = rsms::test::read_json_file(json).at("summary");
  EXPECT_GT(summary.at("invalid").get<int>(), 30);
  EXPECT_EQ(summary.at("wrong").get<int>(), 0);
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
                  {"estimate", "--calib", calib, "--target", target, "--left", left, "--right", right});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json estimate = json_line(r.output);
  EXPECT_EQ(estimate.at("status").get<std::string>(), "VALID") << r.output;
  EXPECT_EQ(estimate.at("blobs"), nlohmann::json::array({8, 8})) << r.output;
  EXPECT_NEAR(estimate.at("lag_deg").get<double>(), 3.0, 0.1) << r.output;
  EXPECT_NEAR(estimate.at("flap_deg").get<double>(), 5.0, 0.1) << r.output;
  EXPECT_NEAR(estimate.at("pitch_deg").get<double>(), -8.0, 0.15) << r.output;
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
