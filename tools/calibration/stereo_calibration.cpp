#include "tools/calibration/stereo_calibration.hpp"

#include <glob.h>

#include <algorithm>
#include <charconv>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>

namespace rsms::calibration {
namespace {

constexpr int kMinCorners = 2;
constexpr int kMaxCorners = 100;
constexpr double kMaxSquareMm = 1000.0;

cv::Mat to_gray(const cv::Mat& image) {
  if (image.channels() == 1) return image;
  cv::Mat gray;
  cv::cvtColor(image, gray, image.channels() == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY);
  return gray;
}

std::string size_text(const cv::Size& s) { return std::to_string(s.width) + "x" + std::to_string(s.height); }

}  // namespace

BoardSpec parse_board(std::string_view text, double square_mm) {
  const auto x = text.find('x');
  BoardSpec b;
  const auto parse_int = [](std::string_view s, int& v) {
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    return ec == std::errc() && end == s.data() + s.size();
  };
  if (x == std::string_view::npos || !parse_int(text.substr(0, x), b.cols) || !parse_int(text.substr(x + 1), b.rows)) {
    throw std::invalid_argument("--board '" + std::string(text) + "' is not COLSxROWS (inner corners, e.g. 9x6)");
  }
  for (const auto& [name, v] : {std::pair{"COLS", b.cols}, std::pair{"ROWS", b.rows}}) {
    if (v < kMinCorners || v > kMaxCorners) {
      throw std::invalid_argument("--board " + std::string(text) + ": " + name + " = " + std::to_string(v) +
                                  " is outside " + std::to_string(kMinCorners) + ".." + std::to_string(kMaxCorners));
    }
  }
  if (!(square_mm > 0.0 && square_mm <= kMaxSquareMm)) {
    std::ostringstream why;
    why << "--square " << square_mm << " mm is outside (0, " << kMaxSquareMm << "]";
    throw std::invalid_argument(why.str());
  }
  b.square_mm = square_mm;
  return b;
}

std::optional<std::vector<cv::Point2f>> find_board_corners(const cv::Mat& image, const BoardSpec& board) {
  const cv::Mat gray = to_gray(image);
  std::vector<cv::Point2f> corners;
  const int flags = cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE;
  if (!cv::findChessboardCorners(gray, cv::Size(board.cols, board.rows), corners, flags)) return std::nullopt;
  // The sub-pixel window must stay inside one square: half the smallest corner spacing, at most 11x11.
  double spacing = 1e9;
  for (int r = 0; r < board.rows; ++r) {
    for (int c = 0; c + 1 < board.cols; ++c) {
      const int i = r * board.cols + c;
      spacing = std::min(spacing, static_cast<double>(cv::norm(corners[i + 1] - corners[i])));
    }
  }
  const int half = std::clamp(static_cast<int>(spacing / 2.0) - 1, 2, 5);
  cv::cornerSubPix(gray, corners, cv::Size(half, half), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 100, 1e-4));
  return corners;
}

std::vector<cv::Point3f> board_object_points(const BoardSpec& board) {
  std::vector<cv::Point3f> points;
  points.reserve(static_cast<std::size_t>(board.cols * board.rows));
  for (int r = 0; r < board.rows; ++r) {
    for (int c = 0; c < board.cols; ++c) {
      points.emplace_back(static_cast<float>(c * board.square_mm), static_cast<float>(r * board.square_mm), 0.0F);
    }
  }
  return points;
}

StereoCalibrationResult calibrate_stereo(const std::vector<StereoView>& views, const BoardSpec& board) {
  StereoCalibrationResult result;
  std::vector<std::vector<cv::Point2f>> left_points, right_points;
  std::optional<cv::Size> size;
  const std::string board_text = std::to_string(board.cols) + "x" + std::to_string(board.rows);
  for (const StereoView& v : views) {
    for (const auto& [image, name] : {std::pair{&v.left, &v.left_name}, std::pair{&v.right, &v.right_name}}) {
      if (!size) size = image->size();
      if (image->size() != *size) {
        throw std::runtime_error(*name + ": image is " + size_text(image->size()) + ", the first image is " +
                                 size_text(*size) + " (all views of a calibration must have one size)");
      }
    }
    const auto left = find_board_corners(v.left, board);
    const auto right = find_board_corners(v.right, board);
    if (!left || !right) {
      const char* where = !left && !right ? "either image" : !left ? "the left image" : "the right image";
      result.rejected.push_back({v.left_name, v.right_name, "board " + board_text + " not found in " + where});
      continue;
    }
    left_points.push_back(*left);
    right_points.push_back(*right);
  }
  result.views_used = static_cast<int>(left_points.size());
  if (result.views_used < kMinCalibrationViews) {
    std::ostringstream why;
    why << "only " << result.views_used << " of " << views.size() << " views show the board " << board_text
        << " in both images; at least " << kMinCalibrationViews << " are needed";
    for (const RejectedView& r : result.rejected)
      why << "\n  " << r.left_name << " + " << r.right_name << ": " << r.reason;
    throw std::runtime_error(why.str());
  }
  const std::vector<std::vector<cv::Point3f>> object(left_points.size(), board_object_points(board));
  cv::Mat K[2], D[2];
  std::vector<cv::Mat> rvecs, tvecs;
  const cv::TermCriteria criteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 200, 1e-12);
  result.rms_left_px = cv::calibrateCamera(object, left_points, *size, K[0], D[0], rvecs, tvecs, 0, criteria);
  result.rms_right_px = cv::calibrateCamera(object, right_points, *size, K[1], D[1], rvecs, tvecs, 0, criteria);
  cv::Mat R, T, E, F;
  result.rms_stereo_px = cv::stereoCalibrate(object, left_points, right_points, K[0], D[0], K[1], D[1], *size, R, T, E,
                                             F, cv::CALIB_USE_INTRINSIC_GUESS, criteria);
  estimation::StereoModel& m = result.model;
  m.image_width = size->width;
  m.image_height = size->height;
  for (int cam = 0; cam < 2; ++cam) {
    estimation::CameraIntrinsics& c = cam == 0 ? m.left : m.right;
    cv::cv2eigen(K[cam], c.K);
    cv::Mat d = D[cam].reshape(1, 1);
    for (int i = 0; i < 5; ++i) c.D(i) = d.at<double>(0, i);
  }
  // OpenCV's R, T map left-camera coordinates into the right camera: right_T_left.
  Eigen::Matrix3d r;
  Eigen::Vector3d t;
  cv::cv2eigen(R, r);
  cv::cv2eigen(T, t);
  Eigen::Isometry3d right_T_left = Eigen::Isometry3d::Identity();
  right_T_left.linear() = r;
  right_T_left.translation() = t;
  m.left_T_right = right_T_left.inverse();
  m.hub_T_left = Eigen::Isometry3d::Identity();
  return result;
}

std::vector<std::string> expand_glob(const std::string& pattern) {
  glob_t g{};
  const int rc = ::glob(pattern.c_str(), 0, nullptr, &g);
  std::vector<std::string> files;
  if (rc == 0) files.assign(g.gl_pathv, g.gl_pathv + g.gl_pathc);
  ::globfree(&g);
  if (files.empty()) throw std::runtime_error("no file matches '" + pattern + "'");
  std::sort(files.begin(), files.end());
  return files;
}

std::vector<StereoView> load_stereo_views(const std::string& left_glob, const std::string& right_glob) {
  const auto left = expand_glob(left_glob);
  const auto right = expand_glob(right_glob);
  if (left.size() != right.size()) {
    throw std::runtime_error("'" + left_glob + "' matches " + std::to_string(left.size()) + " files but '" +
                             right_glob + "' matches " + std::to_string(right.size()) +
                             " (views are paired in name order)");
  }
  std::vector<StereoView> views;
  for (std::size_t i = 0; i < left.size(); ++i) {
    StereoView v{cv::imread(left[i], cv::IMREAD_GRAYSCALE), cv::imread(right[i], cv::IMREAD_GRAYSCALE), left[i],
                 right[i]};
    for (const auto& [image, name] : {std::pair{&v.left, &left[i]}, std::pair{&v.right, &right[i]}}) {
      if (image->empty()) throw std::runtime_error(*name + ": cannot read the image (missing, or not PNG/JPEG/...)");
    }
    views.push_back(std::move(v));
  }
  return views;
}

}  // namespace rsms::calibration
