// Chessboard views of the virtual rig: the ray map, corners found where the truth projects them, the
// stereo calibration poses.
#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <string>

#include "simulation/centroid_projector.hpp"
#include "simulation/chessboard_renderer.hpp"
#include "simulation/pixel_ray_map.hpp"
#include "simulation/virtual_installation.hpp"
#include "tests/support/requirement_tag.hpp"

using namespace rsms;

namespace {

// Detected corners against the truth, in whichever of the two orders OpenCV reported them (a board seen
// upside down is reported from its other end). Error of each corner, px.
std::vector<double> corner_errors(const std::vector<cv::Point2f>& found, const std::vector<Eigen::Vector2d>& truth) {
  const std::size_t n = truth.size();
  std::vector<double> forward, backward;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d f(found[i].x, found[i].y);
    forward.push_back((f - truth[i]).norm());
    backward.push_back((f - truth[n - 1 - i]).norm());
  }
  return *std::max_element(forward.begin(), forward.end()) < *std::max_element(backward.begin(), backward.end())
             ? forward
             : backward;
}

}  // namespace

TEST(PixelRayMap, InterpolatedRaysReprojectToTheirPixelWithinAThousandthOfAPixel) {
  RSMS_VERIFIES("LLR-IMG-001");
  const auto rig = simulation::default_virtual_installation();
  for (const auto& cam : {rig.stereo.left, rig.stereo.right}) {
    const simulation::PixelRayMap rays(cam, rig.stereo.image_width, rig.stereo.image_height);
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> frac(-0.5, 0.5);
    double worst = 0.0;
    for (int k = 0; k < 4000; ++k) {
      // Corner pixels too: the distortion is strongest there.
      const int pu = k < 4 ? (k % 2) * (rig.stereo.image_width - 1) : static_cast<int>(rng() % 640);
      const int pv = k < 4 ? (k / 2) * (rig.stereo.image_height - 1) : static_cast<int>(rng() % 480);
      const Eigen::Vector2d uv(pu + frac(rng), pv + frac(rng));
      const Eigen::Vector2d xy = rays.ray(pu, pv, uv.x(), uv.y());
      worst = std::max(worst, (simulation::project_distorted(cam, {xy.x(), xy.y(), 1.0}) - uv).norm());
    }
    EXPECT_LT(worst, 1e-3);
  }
}

// The floor here is cv::cornerSubPix's own bias on blurred perspective corners (noise-free images give the
// same 0.10 px worst case, with or without lens distortion, at 256 or 1024 samples per pixel), not the
// renderer: RenderedPixelsMatchTheExactCoverageOfTheProjectedSquares checks the image itself.
TEST(ChessboardRenderer, CornersAreFoundInEveryCalibrationPoseWithinAFewHundredthsOfAPixelRms) {
  RSMS_VERIFIES("LLR-IMG-001", "LLR-IMG-002");
  const auto rig = simulation::default_virtual_installation();
  const simulation::ChessboardSpec spec;  // 9x6 inner corners, 8 mm squares
  const auto poses = simulation::stereo_calibration_board_poses(rig, spec, 16, 7);
  ASSERT_EQ(poses.size(), 16u);
  const simulation::StereoChessboardRenderer renderer(rig);
  const Eigen::Isometry3d right_T_left = rig.stereo.left_T_right.inverse();
  double worst = 0.0, sum_sq = 0.0;
  int count = 0;
  for (std::size_t p = 0; p < poses.size(); ++p) {
    simulation::ChessboardRenderOptions options;
    options.sensor.seed = 100 + p;
    const auto images = renderer.render(poses[p], spec, options);
    for (int side = 0; side < 2; ++side) {
      const cv::Mat& img = images[static_cast<std::size_t>(side)];
      ASSERT_EQ(img.type(), CV_8UC1);
      std::vector<cv::Point2f> corners;
      ASSERT_TRUE(cv::findChessboardCorners(img, cv::Size(spec.cols, spec.rows), corners,
                                            cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE))
          << "pose " << p << (side == 0 ? " left" : " right");
      cv::cornerSubPix(img, corners, cv::Size(4, 4), cv::Size(-1, -1),
                       cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 50, 1e-4));
      const auto truth = side == 0
                             ? simulation::project_chessboard_corners(rig.stereo.left, poses[p], spec)
                             : simulation::project_chessboard_corners(rig.stereo.right, right_T_left * poses[p], spec);
      const auto errors = corner_errors(corners, truth);
      for (const double e : errors) {
        worst = std::max(worst, e);
        sum_sq += e * e;
        ++count;
      }
    }
  }
  const double rms = std::sqrt(sum_sq / count);
  std::printf("chessboard corners: rms %.4f px, worst %.4f px over %d corners\n", rms, worst, count);
  EXPECT_LT(rms, 0.06);
  EXPECT_LT(worst, 0.15);
}

// Without lens distortion a projected square is an exact quadrilateral, so each pixel's true coverage is the
// area of its intersection with the projected black squares: the rendered image (no PSF, no noise) must
// match it up to the 8-bit rounding and the sampling of the edge pixels.
TEST(ChessboardRenderer, RenderedPixelsMatchTheExactCoverageOfTheProjectedSquares) {
  RSMS_VERIFIES("LLR-IMG-001");
  auto rig = simulation::default_virtual_installation();
  rig.stereo.left.D.setZero();
  const simulation::ChessboardSpec spec;
  const auto pose = simulation::stereo_calibration_board_poses(rig, spec, 3, 5)[2];
  simulation::ChessboardRenderOptions o;
  o.sensor.read_noise_dn = o.sensor.dn_per_electron = o.sensor.psf_sigma_px = 0.0;
  const cv::Mat img = simulation::render_chessboard(rig.stereo.left, 640, 480, pose, spec, o);
  cv::Mat coverage(480, 640, CV_64F, cv::Scalar(0.0));
  for (int j = -1; j < spec.rows; ++j) {
    for (int i = -1; i < spec.cols; ++i) {
      if ((i + j + 2) % 2 != 0) continue;  // white square
      std::vector<cv::Point2f> quad;
      for (const auto& [a, b] : {std::pair{0, 0}, {1, 0}, {1, 1}, {0, 1}}) {
        const Eigen::Vector3d p_board((i + a) * spec.square_mm, (j + b) * spec.square_mm, 0.0);
        const auto uv = simulation::project_distorted(rig.stereo.left, pose * p_board);
        quad.emplace_back(static_cast<float>(uv.x()), static_cast<float>(uv.y()));
      }
      const cv::Rect box = cv::boundingRect(quad);
      for (int v = box.y - 1; v <= box.y + box.height; ++v) {
        for (int u = box.x - 1; u <= box.x + box.width; ++u) {
          const std::vector<cv::Point2f> pixel{
              {u - 0.5F, v - 0.5F}, {u + 0.5F, v - 0.5F}, {u + 0.5F, v + 0.5F}, {u - 0.5F, v + 0.5F}};
          std::vector<cv::Point2f> overlap;
          coverage.at<double>(v, u) += cv::intersectConvexConvex(pixel, quad, overlap, true);
        }
      }
    }
  }
  double worst = 0.0, sum = 0.0;
  int edge_pixels = 0;
  for (int v = 0; v < 480; ++v) {
    for (int u = 0; u < 640; ++u) {
      const double c = coverage.at<double>(v, u);
      if (c < 1e-6 || c > 1.0 - 1e-6) continue;  // only pixels an edge crosses
      const double expected_dn = (0.85 - 0.8 * c) * 220.0 / 0.85;
      const double e = img.at<unsigned char>(v, u) - expected_dn;
      worst = std::max(worst, std::abs(e));
      sum += e;
      ++edge_pixels;
    }
  }
  std::printf("edge pixels %d: worst |error| %.2f DN, mean %.3f DN (full contrast 207 DN)\n", edge_pixels, worst,
              sum / edge_pixels);
  EXPECT_GT(edge_pixels, 1000);
  EXPECT_LT(worst, 8.0);                        // 4 % of the contrast: the coverage is sampled by 256 points
  EXPECT_LT(std::abs(sum / edge_pixels), 0.1);  // no bias
}

TEST(ChessboardRenderer, CalibrationPosesAreSpreadDeterministicAndTooLargeABoardIsRefused) {
  RSMS_VERIFIES("LLR-IMG-002");
  const auto rig = simulation::default_virtual_installation();
  const simulation::ChessboardSpec spec;
  const auto a = simulation::stereo_calibration_board_poses(rig, spec, 20, 11);
  const auto b = simulation::stereo_calibration_board_poses(rig, spec, 20, 11);
  ASSERT_EQ(a.size(), 20u);
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_TRUE(a[i].isApprox(b[i], 0.0)) << i;

  // Tilt of each board from facing the left camera, and the spread of distances.
  double max_tilt = 0.0, min_dist = 1e9, max_dist = 0.0;
  for (const auto& p : a) {
    const Eigen::Vector3d n = p.linear().col(2);
    const Eigen::Vector3d c = p * Eigen::Vector3d(4.0 * spec.square_mm, 2.5 * spec.square_mm, 0.0);
    max_tilt = std::max(max_tilt, std::acos(std::clamp(n.dot(c.normalized()), -1.0, 1.0)) * 180.0 / std::numbers::pi);
    min_dist = std::min(min_dist, c.norm());
    max_dist = std::max(max_dist, c.norm());
  }
  EXPECT_GT(max_tilt, 30.0);
  EXPECT_GT(max_dist - min_dist, 40.0);

  simulation::ChessboardSpec huge = spec;
  huge.square_mm = 40.0;  // a 400 x 280 mm board cannot be inside both images of this close-up rig
  EXPECT_THROW(simulation::stereo_calibration_board_poses(rig, huge, 5, 1), std::runtime_error);
  simulation::ChessboardSpec bad = spec;
  bad.margin_squares = 0.5;
  try {
    simulation::check_chessboard_spec(bad);
    FAIL() << "margin 0.5 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("margin_squares = 0.5"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("[1, 10]"), std::string::npos) << e.what();
  }
}
