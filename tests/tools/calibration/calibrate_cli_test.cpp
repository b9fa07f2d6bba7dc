// `rsms calibrate` as a real process on OpenCV's real stereo photographs (package opencv-doc).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "components/estimation/calibration_file.hpp"
#include "tests/support/json_files.hpp"
#include "tests/support/requirement_tag.hpp"
#include "tests/support/subprocess.hpp"

namespace {

const std::string kSamples = RSMS_OPENCV_SAMPLES_DIR;

std::string temp(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("rsms-calib-cli-" + std::to_string(getpid()) + "-" + name))
      .string();
}

TEST(CalibrateCommand, WritesACalibrationFileFromRealPhotographsAndReportsRmsAndViews) {
  RSMS_VERIFIES("LLR-CAL-001", "LLR-CAL-004");
  const std::string out = temp("calib.yaml"), json = temp("calib.json");
  std::filesystem::remove(out);
  const auto r = rsms::test::run_process(
      RSMS_CLI_PATH, {"calibrate", "--left", kSamples + "/left[0-9]*.jpg", "--right", kSamples + "/right[0-9]*.jpg",
                      "--board", "9x6", "--square", "25", "--out", out, "--unregistered", "--json", json});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("stereo calibration: 13 view(s) used, 0 rejected"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("RMS reprojection error: left 0.19"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("hub_T_left NOT registered"), std::string::npos) << r.output;
  const auto model = rsms::estimation::load_calibration(out);  // the measurement core reads it
  EXPECT_NEAR(model.left_T_right.translation().norm(), 3.33 * 25.0, 2.5);
  EXPECT_NEAR(model.left.K(0, 0), 533.4, 5.0);
  const nlohmann::json summary = rsms::test::read_json_file(json);
  EXPECT_EQ(summary.at("views_used").get<int>(), 13) << summary;
  EXPECT_TRUE(summary.at("hub_registration").is_null()) << summary;
  // An existing file is kept unless --force.
  const auto again = rsms::test::run_process(
      RSMS_CLI_PATH, {"calibrate", "--left", kSamples + "/left0*.jpg", "--right", kSamples + "/right0*.jpg", "--board",
                      "9x6", "--square", "25", "--out", out, "--unregistered"});
  EXPECT_EQ(again.exit_code, 2);
  EXPECT_NE(again.output.find("exists (use --force to overwrite)"), std::string::npos) << again.output;
  std::filesystem::remove(out);
  std::filesystem::remove(json);
}

TEST(CalibrateCommand, RefusesBadArgumentsNamingThem) {
  RSMS_VERIFIES("LLR-CAL-002", "LLR-CAL-004");
  const std::string out = temp("bad.yaml");
  const std::vector<std::string> base = {
      "calibrate", "--left", kSamples + "/left0*.jpg", "--right", kSamples + "/right0*.jpg", "--out", out};
  auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> a = base;
    a.insert(a.end(), extra.begin(), extra.end());
    return rsms::test::run_process(RSMS_CLI_PATH, a);
  };
  auto r = with({"--board", "9x6", "--square", "25"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("hub_T_left needs --fixture FILE"), std::string::npos) << r.output;
  r = with({"--board", "9-6", "--square", "25", "--unregistered"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--board '9-6' is not COLSxROWS"), std::string::npos) << r.output;
  r = with({"--board", "9x6", "--square", "-1", "--unregistered"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--square -1 mm is outside (0, 1000]"), std::string::npos) << r.output;
  r = with({"--board", "12x10", "--square", "25", "--unregistered"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("only 0 of 9 views show the board 12x10"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(out));  // nothing written on failure
  r = with({"--board", "9x6", "--square", "25", "--fixture", temp("no-such-fixture.yaml")});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("no-such-fixture.yaml"), std::string::npos) << r.output;
}

// render -> calibrate -> measure with files only: `rsms calibrate --virtual --save-images DIR` writes the
// rendered chessboard and fixture views with fixture.yaml and target.yaml; `rsms calibrate` from those files
// gives the same calibration; `rsms accuracy --mode images --calib FILE` measures Table 3 with it.
TEST(CalibrateCommand, TheVirtualRigsRenderedViewsCalibrateFromFilesAndMeasure) {
  RSMS_VERIFIES("LLR-CAL-005", "LLR-CAL-004", "LLR-CLI-015");
  const std::string dir = temp("views"), first = temp("virtual.yaml"), again = temp("from-files.yaml");
  std::filesystem::remove_all(dir);
  auto r = rsms::test::run_process(RSMS_CLI_PATH,
                                   {"calibrate", "--virtual", "--out", first, "--save-images", dir, "--force"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("stereo calibration: 20 view(s) used"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("hub registration: 27 fixture view(s) used"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("against the rig's truth: baseline"), std::string::npos) << r.output;
  r = rsms::test::run_process(RSMS_CLI_PATH, {"calibrate", "--left", dir + "/board-*-left.png", "--right",
                                              dir + "/board-*-right.png", "--board", "9x6", "--square", "8",
                                              "--fixture", dir + "/fixture.yaml", "--out", again, "--force"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto a = rsms::estimation::load_calibration(first);
  const auto b = rsms::estimation::load_calibration(again);
  EXPECT_LT((a.hub_T_left.matrix() - b.hub_T_left.matrix()).cwiseAbs().maxCoeff(), 1e-9);  // PNG is lossless
  EXPECT_LT((a.left.K - b.left.K).cwiseAbs().maxCoeff(), 1e-9);
  r = rsms::test::run_process(RSMS_CLI_PATH, {"accuracy", "--mode", "images", "--pattern", "C", "--calib", again});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("calibration file " + again), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("pattern C: 0.5 deg mandatory met, 0.1 deg desired met; 0 INVALID, 0 wrong"),
            std::string::npos)
      << r.output;
  r = rsms::test::run_process(RSMS_CLI_PATH, {"calibrate", "--virtual", "--out", again, "--board", "9x6"});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--board does not go with --virtual"), std::string::npos) << r.output;
  std::filesystem::remove_all(dir);
  for (const auto& f : {first, again}) std::filesystem::remove(f);
}

}  // namespace
