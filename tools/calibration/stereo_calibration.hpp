#pragma once
// Zhang calibration of each camera and of the pair from chessboard views (paper §3, [33]; issue 4 item 4),
// with OpenCV: corners by cv::findChessboardCorners + cv::cornerSubPix, each camera by cv::calibrateCamera
// (OpenCV 5-term distortion k1 k2 p1 p2 k3), then the pair jointly by cv::stereoCalibrate starting from the
// single-camera results (CALIB_USE_INTRINSIC_GUESS: the stereo geometry refines the intrinsics too).
// Ground tool: the result is the measurement core's calibration file (components/estimation/
// calibration_file.hpp) once hub_T_left is registered (hub_registration.hpp).
#include <opencv2/core.hpp>

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "components/estimation/stereo_model.hpp"

namespace rsms::calibration {

// A chessboard: inner corners per row (cols) and per column (rows), square side in mm.
struct BoardSpec {
  int cols = 0;
  int rows = 0;
  double square_mm = 0.0;
};

// "9x6" and 24.5 -> {9, 6, 24.5}. Throws std::invalid_argument naming the text or value and the bound
// (2..100 corners each way, 0 < square <= 1000 mm).
BoardSpec parse_board(std::string_view cols_x_rows, double square_mm);

// The board's inner corners in an 8-bit gray or colour image, refined to sub-pixel, row by row; nothing
// when the whole board is not found.
std::optional<std::vector<cv::Point2f>> find_board_corners(const cv::Mat& image, const BoardSpec& board);

// The corners of the board in its own plane (z = 0), mm, in find_board_corners' order.
std::vector<cv::Point3f> board_object_points(const BoardSpec& board);

// One stereo view: the two images of the board taken at the same time, and names for messages.
struct StereoView {
  cv::Mat left;
  cv::Mat right;
  std::string left_name;
  std::string right_name;
};

struct RejectedView {
  std::string left_name;
  std::string right_name;
  std::string reason;  // e.g. "board 9x6 not found in the right image"
};

struct StereoCalibrationResult {
  estimation::StereoModel model;  // hub_T_left is the identity: not registered yet
  double rms_left_px = 0.0;       // cv::calibrateCamera RMS reprojection error of each camera alone
  double rms_right_px = 0.0;
  double rms_stereo_px = 0.0;  // cv::stereoCalibrate RMS over both images of every view used
  int views_used = 0;
  std::vector<RejectedView> rejected;
  double baseline_mm() const { return model.left_T_right.translation().norm(); }
};

// Fewer usable views than this are refused: Zhang's method needs several board orientations.
inline constexpr int kMinCalibrationViews = 3;

// Calibrates from the views in which the board is found in both images; every other view is listed in
// `rejected` with its reason. Throws std::runtime_error when the images differ in size (naming the file and
// both sizes) or when fewer than kMinCalibrationViews views remain (listing why each was rejected).
StereoCalibrationResult calibrate_stereo(const std::vector<StereoView>& views, const BoardSpec& board);

// The files matching a shell glob, sorted by name. Throws std::runtime_error naming the pattern when none.
std::vector<std::string> expand_glob(const std::string& pattern);

// Reads the left and right images (8-bit gray) and pairs them in name order. Throws std::runtime_error when
// the counts differ (naming both globs and counts) or an image cannot be read (naming it).
std::vector<StereoView> load_stereo_views(const std::string& left_glob, const std::string& right_glob);

}  // namespace rsms::calibration
