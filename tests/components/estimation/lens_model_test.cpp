// The distortion model both ways, against OpenCV (cv::projectPoints, cv::undistortPoints) over the image.
#include "components/estimation/lens_model.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include "tests/components/estimation/stereo_test_rig.hpp"
#include "tests/support/requirement_tag.hpp"

namespace rsms::estimation {
namespace {

std::vector<Eigen::Vector2d> image_grid(const StereoModel& m, double step) {
  std::vector<Eigen::Vector2d> uv;
  for (double v = 0.0; v <= m.image_height - 1.0; v += step) {
    for (double u = 0.0; u <= m.image_width - 1.0; u += step) uv.emplace_back(u, v);
  }
  uv.emplace_back(m.image_width - 1.0, m.image_height - 1.0);
  return uv;
}

TEST(LensModel, UndistortionMatchesOpenCvOverTheWholeImage) {
  RSMS_VERIFIES("LLR-EST-006");
  const StereoModel m = testing::make_test_rig();
  for (const CameraIntrinsics* cam : {&m.left, &m.right}) {
    const std::vector<Eigen::Vector2d> uv = image_grid(m, 8.0);
    std::vector<cv::Point2d> src, dst;
    for (const auto& p : uv) src.emplace_back(p.x(), p.y());
    cv::Mat K, D;
    cv::eigen2cv(cam->K, K);
    cv::eigen2cv(cam->D, D);
    // OpenCV's default is 5 fixed-point iterations, not converged at the corners; ask it to converge.
    cv::undistortPoints(src, dst, K, D, cv::noArray(), cv::noArray(),
                        cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 1000, 1e-14));
    double worst_px = 0.0;
    for (std::size_t i = 0; i < uv.size(); ++i) {
      const NormalizedPoint n = undistort_pixel(*cam, uv[i]);
      ASSERT_TRUE(n.converged) << uv[i].transpose();
      // px-equivalent: the normalised difference times the focal length.
      const double diff = std::hypot((n.xy.x() - dst[i].x) * cam->K(0, 0), (n.xy.y() - dst[i].y) * cam->K(1, 1));
      worst_px = std::max(worst_px, diff);
    }
    std::printf("undistortion vs cv::undistortPoints: max %.3g px-equivalent over %zu pixels\n", worst_px, uv.size());
    EXPECT_LT(worst_px, 1e-6);
  }
}

TEST(LensModel, UndistortThenDistortReturnsThePixel) {
  RSMS_VERIFIES("LLR-EST-006");
  const StereoModel m = testing::make_test_rig();
  double worst = 0.0;
  for (const auto& uv : image_grid(m, 4.0)) {
    const NormalizedPoint n = undistort_pixel(m.left, uv);
    const ProjectedPoint back = project_to_pixel(m.left, Eigen::Vector3d(n.xy.x(), n.xy.y(), 1.0));
    worst = std::max(worst, (back.uv - uv).norm());
  }
  EXPECT_LT(worst, 1e-9);
}

TEST(LensModel, ProjectionMatchesCvProjectPoints) {
  RSMS_VERIFIES("LLR-EST-006");
  const StereoModel m = testing::make_test_rig();
  std::vector<Eigen::Vector3d> p_hub;
  for (int i = 0; i < 50; ++i) {
    p_hub.push_back(testing::kTargetCentreHub + Eigen::Vector3d(3.0 * i - 75.0, 2.0 * i - 50.0, -0.5 * i));
  }
  const auto uv_cv = testing::project_opencv(m.left, m.hub_T_left, p_hub);
  for (std::size_t i = 0; i < p_hub.size(); ++i) {
    const ProjectedPoint pp = project_to_pixel(m.left, m.hub_T_left.inverse() * p_hub[i]);
    EXPECT_LT((pp.uv - uv_cv[i]).norm(), 1e-9);
  }
}

TEST(LensModel, JacobiansMatchFiniteDifferences) {
  RSMS_VERIFIES("LLR-EST-006", "LLR-EST-015");
  const StereoModel m = testing::make_test_rig();
  const Eigen::Vector3d p(40.0, -30.0, 300.0);
  const ProjectedPoint pp = project_to_pixel(m.right, p);
  for (int k = 0; k < 3; ++k) {
    Eigen::Vector3d h = Eigen::Vector3d::Zero();
    h(k) = 1e-5;
    const Eigen::Vector2d numeric = (project_to_pixel(m.right, p + h).uv - project_to_pixel(m.right, p - h).uv) / 2e-5;
    EXPECT_LT((numeric - pp.d_uv_d_p.col(k)).norm(), 1e-6);
  }
  const Eigen::Vector2d uv(600.0, 30.0);  // near a corner, where distortion is strongest
  const NormalizedPoint n = undistort_pixel(m.right, uv);
  for (int k = 0; k < 2; ++k) {
    Eigen::Vector2d h = Eigen::Vector2d::Zero();
    h(k) = 1e-4;
    const Eigen::Vector2d numeric = (undistort_pixel(m.right, uv + h).xy - undistort_pixel(m.right, uv - h).xy) / 2e-4;
    EXPECT_LT((numeric - n.d_xy_d_uv.col(k)).norm(), 1e-9);
  }
}

TEST(LensModel, ReportsNonConvergenceWhereTheModelFolds) {
  RSMS_VERIFIES("LLR-EST-006", "LLR-EST-012");
  CameraIntrinsics cam;
  cam.K << 600.0, 0.0, 320.0, 0.0, 600.0, 240.0, 0.0, 0.0, 1.0;
  cam.D << -0.9, 0.0, 0.0, 0.0, 0.0;  // r_d = r (1 - 0.9 r^2) peaks at r_d = 0.38
  EXPECT_TRUE(undistort_pixel(cam, Eigen::Vector2d(400.0, 240.0)).converged);
  EXPECT_FALSE(undistort_pixel(cam, Eigen::Vector2d(320.0 + 0.5 * 600.0, 240.0)).converged);
}

// Each way Newton's method can fail, on purpose (issue 22: the coverage of this decision depended on what the
// integration tests happened to feed it): the residual stays finite but above the bound (the model folds over),
// or it is not a number at all (a pixel that is NaN or infinite, as a corrupted centroid would give).
TEST(LensModel, NonConvergenceIsReportedForAFiniteAndForANonFiniteResidual) {
  RSMS_VERIFIES("LLR-EST-006", "LLR-EST-012");
  CameraIntrinsics cam;
  cam.K << 600.0, 0.0, 320.0, 0.0, 600.0, 240.0, 0.0, 0.0, 1.0;
  cam.D << -0.9, 0.0, 0.0, 0.0, 0.0;
  const NormalizedPoint folded = undistort_pixel(cam, Eigen::Vector2d(320.0 + 0.5 * 600.0, 240.0));
  EXPECT_TRUE(folded.xy.allFinite()) << "the fold must leave a finite residual for this case to mean anything";
  EXPECT_FALSE(folded.converged);
  for (const double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    EXPECT_FALSE(undistort_pixel(cam, Eigen::Vector2d(bad, 240.0)).converged) << bad;
    std::vector<NormalizedPoint> two(2);
    const std::vector<Eigen::Vector2d> uv = {Eigen::Vector2d(400.0, 240.0), Eigen::Vector2d(400.0, bad)};
    undistort_pixels(cam, uv, two);
    EXPECT_TRUE(two[0].converged);
    EXPECT_FALSE(two[1].converged) << bad;
  }
}

// undistort_pixels advances two pixels at a time for speed: each must still come out bit for bit as
// undistort_pixel gives it, whatever its partner (an odd count, a pixel that does not converge, one that
// converges at once).
TEST(LensModel, UndistortingPixelsTogetherIsUndistortingEachBitForBit) {
  RSMS_VERIFIES("LLR-EST-006", "LLR-EST-012");
  const StereoModel m = testing::make_test_rig();
  CameraIntrinsics folding;
  folding.K << 600.0, 0.0, 320.0, 0.0, 600.0, 240.0, 0.0, 0.0, 1.0;
  folding.D << -0.9, 0.0, 0.0, 0.0, 0.0;
  for (const CameraIntrinsics* cam : {&m.left, &m.right, static_cast<const CameraIntrinsics*>(&folding)}) {
    std::vector<Eigen::Vector2d> uv = image_grid(m, 16.0);
    uv.emplace_back(cam->K(0, 2), cam->K(1, 2));   // the centre: no iteration at all
    uv.emplace_back(cam->K(0, 2) + 300.0, 240.0);  // where `folding` folds over (no convergence)
    for (std::size_t count : {std::size_t{1}, std::size_t{2}, std::size_t{7}, uv.size()}) {
      std::vector<NormalizedPoint> together(count);
      undistort_pixels(*cam, std::span(uv.data() + uv.size() - count, count), together);
      for (std::size_t i = 0; i < count; ++i) {
        const NormalizedPoint alone = undistort_pixel(*cam, uv[uv.size() - count + i]);
        ASSERT_EQ(together[i].converged, alone.converged);
        ASSERT_TRUE(together[i].xy == alone.xy) << uv[uv.size() - count + i].transpose();
        ASSERT_TRUE(together[i].d_xy_d_uv == alone.d_xy_d_uv);
      }
    }
  }
}

}  // namespace
}  // namespace rsms::estimation
