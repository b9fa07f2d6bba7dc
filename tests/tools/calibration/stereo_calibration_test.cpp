#include "tools/calibration/stereo_calibration.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <opencv2/imgproc.hpp>

#include "tests/support/requirement_tag.hpp"

namespace {

using rsms::calibration::BoardSpec;
using rsms::calibration::calibrate_stereo;
using rsms::calibration::load_stereo_views;

const std::string kSamples = RSMS_OPENCV_SAMPLES_DIR;

// OpenCV's stereo sample: 13 real photograph pairs (left01..left14 without 10) of a 9x6-corner chessboard
// taken with a real stereo pair. The square size is not published; 1 unit per square makes the baseline
// read in squares.
TEST(StereoCalibration, CalibratesFromRealPhotographsOfAChessboard) {
  RSMS_VERIFIES("LLR-CAL-001");
  const auto views = load_stereo_views(kSamples + "/left[0-9]*.jpg", kSamples + "/right[0-9]*.jpg");
  ASSERT_EQ(views.size(), 13u);
  const auto r = calibrate_stereo(views, BoardSpec{9, 6, 1.0});
  std::printf(
      "real photographs: %d views used, %zu rejected, rms left %.3f right %.3f stereo %.3f px, baseline %.4f "
      "squares, fx %.1f %.1f\n",
      r.views_used, r.rejected.size(), r.rms_left_px, r.rms_right_px, r.rms_stereo_px, r.baseline_mm(),
      r.model.left.K(0, 0), r.model.right.K(0, 0));
  for (const auto& x : r.rejected) std::printf("  rejected %s: %s\n", x.left_name.c_str(), x.reason.c_str());
  // Measured: 13 views, rms 0.195 / 0.207 / 0.215 px, baseline 3.327 squares (OpenCV's own sample reports
  // a translation of about 3.33 squares for these pairs).
  EXPECT_EQ(r.views_used, 13);
  EXPECT_TRUE(r.rejected.empty());
  EXPECT_LT(r.rms_left_px, 0.3);
  EXPECT_LT(r.rms_right_px, 0.3);
  EXPECT_LT(r.rms_stereo_px, 0.3);
  EXPECT_NEAR(r.baseline_mm(), 3.33, 0.1);
  // The right camera is beside the left one (along its x axis), not above or in front.
  const Eigen::Vector3d t = r.model.left_T_right.translation();
  EXPECT_GT(std::abs(t.x()), 10.0 * std::max(std::abs(t.y()), std::abs(t.z())));
}

// A view whose board is not found in one image is left out and named with the reason; the others are used.
TEST(StereoCalibration, AViewWithoutTheBoardIsRejectedAndNamed) {
  RSMS_VERIFIES("LLR-CAL-002");
  auto views = load_stereo_views(kSamples + "/left0[1-5].jpg", kSamples + "/right0[1-5].jpg");
  ASSERT_EQ(views.size(), 5u);
  views[2].right = cv::Mat(views[2].right.size(), CV_8UC1, cv::Scalar(128));  // the board is gone
  views[3].left = cv::Mat(views[3].left.size(), CV_8UC1, cv::Scalar(128));
  const auto r = calibrate_stereo(views, BoardSpec{9, 6, 25.0});
  EXPECT_EQ(r.views_used, 3);
  ASSERT_EQ(r.rejected.size(), 2u);
  EXPECT_EQ(r.rejected[0].right_name, views[2].right_name);
  EXPECT_EQ(r.rejected[0].reason, "board 9x6 not found in the right image");
  EXPECT_EQ(r.rejected[1].reason, "board 9x6 not found in the left image");
  // A board larger than the real one is found nowhere: too few views, and the message says why for each.
  // (A smaller one, 8x6, is found inside the 9x6 board in some views: a valid sub-board, not an error.)
  try {
    const auto wrong = calibrate_stereo(views, BoardSpec{12, 10, 25.0});
    ADD_FAILURE() << "expected a refusal, got " << wrong.views_used << " views";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("only 0 of 5 views show the board 12x10 in both images; at least 3 are needed"),
              std::string::npos)
        << what;
    EXPECT_NE(what.find("left01.jpg"), std::string::npos) << what;
  }
}

TEST(StereoCalibration, BadInputsAreRefusedNamingTheFileOrValue) {
  RSMS_VERIFIES("LLR-CAL-002");
  auto views = load_stereo_views(kSamples + "/left0[1-4].jpg", kSamples + "/right0[1-4].jpg");
  cv::resize(views[1].right, views[1].right, cv::Size(320, 240));
  try {
    calibrate_stereo(views, BoardSpec{9, 6, 25.0});
    ADD_FAILURE() << "expected a refusal";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("right02.jpg: image is 320x240, the first image is 640x480"),
              std::string::npos)
        << e.what();
  }
  try {
    load_stereo_views(kSamples + "/left0[1-4].jpg", kSamples + "/right0[1-3].jpg");
    ADD_FAILURE() << "expected a refusal";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("matches 4 files but"), std::string::npos) << e.what();
  }
  EXPECT_THROW(load_stereo_views(kSamples + "/nothing*.jpg", kSamples + "/right0[1-3].jpg"), std::runtime_error);
  EXPECT_THROW(rsms::calibration::parse_board("9by6", 25.0), std::invalid_argument);
  EXPECT_THROW(rsms::calibration::parse_board("1x6", 25.0), std::invalid_argument);
  EXPECT_THROW(rsms::calibration::parse_board("9x6", 0.0), std::invalid_argument);
  const BoardSpec b = rsms::calibration::parse_board("9x6", 24.5);
  EXPECT_EQ(b.cols, 9);
  EXPECT_EQ(b.rows, 6);
  EXPECT_EQ(b.square_mm, 24.5);
  try {
    rsms::calibration::parse_board("9x600", 25.0);
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "--board 9x600: ROWS = 600 is outside 2..100");
  }
}

}  // namespace
