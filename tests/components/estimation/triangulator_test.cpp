// Triangulation: exact for exact pixels, agrees with OpenCV, its Jacobian is right, refinement helps, and
// impossible pairs are flagged.
#include "components/estimation/triangulator.hpp"

#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include <cmath>
#include <random>

#include "components/estimation/lens_model.hpp"
#include "tests/components/estimation/stereo_test_rig.hpp"
#include "tests/support/requirement_tag.hpp"

namespace rsms::estimation {
namespace {

using testing::make_test_rig;

std::vector<Eigen::Vector3d> sample_points() {
  std::vector<Eigen::Vector3d> p;
  for (int i = 0; i < 40; ++i) {
    p.push_back(testing::kTargetCentreHub +
                Eigen::Vector3d(4.0 * (i % 10) - 18.0, 5.0 * (i / 10) - 7.0, -2.5 * (i % 7)));
  }
  return p;
}

TEST(Triangulator, ExactPixelsGiveTheHubPoint) {
  RSMS_VERIFIES("LLR-EST-007");
  const StereoModel m = make_test_rig();
  const auto p_hub = sample_points();
  const auto px = testing::project_stereo(m, p_hub);
  for (const auto method : {TriangulationMethod::kLinear, TriangulationMethod::kRefined}) {
    for (std::size_t i = 0; i < p_hub.size(); ++i) {
      const TriangulatedPoint t = triangulate_point(m, px.left[i], px.right[i], method);
      ASSERT_TRUE(t.valid);
      EXPECT_LT((t.p_hub - p_hub[i]).norm(), 1e-9) << i;
    }
  }
}

TEST(Triangulator, BatchEqualsSinglePointsAndChecksLengths) {
  RSMS_VERIFIES("LLR-EST-007");
  const StereoModel m = make_test_rig();
  const auto p_hub = sample_points();
  const auto px = testing::project_stereo(m, p_hub);
  std::vector<TriangulatedPoint> out(p_hub.size());
  triangulate_hub(m, px.left, px.right, out);
  for (std::size_t i = 0; i < p_hub.size(); ++i) {
    EXPECT_EQ(out[i].p_hub, triangulate_hub(m, px.left[i], px.right[i]));
  }
  std::vector<TriangulatedPoint> short_out(3);
  EXPECT_THROW(triangulate_hub(m, px.left, px.right, short_out), std::invalid_argument);
}

TEST(Triangulator, AgreesWithOpenCvTriangulatePointsOnNoisyPixels) {
  RSMS_VERIFIES("LLR-EST-007");
  const StereoModel m = make_test_rig();
  const auto p_hub = sample_points();
  auto px = testing::project_stereo(m, p_hub);
  std::mt19937_64 rng(3);
  testing::add_pixel_noise(px, 0.2, rng);
  // OpenCV's route: undistortPoints to normalised coordinates, then the homogeneous DLT with [I|0], [R|t].
  std::vector<cv::Point2d> l, r, nl, nr;
  for (std::size_t i = 0; i < px.left.size(); ++i) {
    l.emplace_back(px.left[i].x(), px.left[i].y());
    r.emplace_back(px.right[i].x(), px.right[i].y());
  }
  cv::Mat K, D;
  const cv::TermCriteria converge(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 1000, 1e-14);
  cv::eigen2cv(m.left.K, K);
  cv::eigen2cv(m.left.D, D);
  cv::undistortPoints(l, nl, K, D, cv::noArray(), cv::noArray(), converge);
  cv::eigen2cv(m.right.K, K);
  cv::eigen2cv(m.right.D, D);
  cv::undistortPoints(r, nr, K, D, cv::noArray(), cv::noArray(), converge);
  const Eigen::Isometry3d right_T_left = m.left_T_right.inverse();
  Eigen::Matrix<double, 3, 4> P2 = right_T_left.matrix().topRows<3>();
  cv::Mat P1_cv = cv::Mat::eye(3, 4, CV_64F), P2_cv, X;
  cv::eigen2cv(P2, P2_cv);
  cv::triangulatePoints(P1_cv, P2_cv, nl, nr, X);
  double worst = 0.0, ours_sq = 0.0, cv_sq = 0.0;
  for (std::size_t i = 0; i < p_hub.size(); ++i) {
    const int c = static_cast<int>(i);
    const Eigen::Vector3d cv_left(X.at<double>(0, c), X.at<double>(1, c), X.at<double>(2, c));
    const Eigen::Vector3d cv_hub = m.hub_T_left * Eigen::Vector3d(cv_left / X.at<double>(3, c));
    const Eigen::Vector3d ours = triangulate_hub(m, px.left[i], px.right[i]);
    worst = std::max(worst, (ours - cv_hub).norm());
    ours_sq += (ours - p_hub[i]).squaredNorm();
    cv_sq += (cv_hub - p_hub[i]).squaredNorm();
  }
  const double ours_rms = std::sqrt(ours_sq / p_hub.size()), cv_rms = std::sqrt(cv_sq / p_hub.size());
  // Both are linear least squares on the same four rows; they differ only in the constraint (w = 1 here,
  // |X| = 1 for OpenCV's SVD), which reweights the rows slightly: a small fraction of the noise-induced error.
  std::printf("0.2 px noise: RMS error vs truth: ours %.4f mm, cv::triangulatePoints %.4f mm; max difference %.4f mm\n",
              ours_rms, cv_rms, worst);
  EXPECT_LT(worst, 0.1 * ours_rms);
  EXPECT_LT(ours_rms, 1.05 * cv_rms);
  EXPECT_GT(ours_rms, 0.0);
}

TEST(Triangulator, JacobianMatchesFiniteDifferences) {
  RSMS_VERIFIES("LLR-EST-015");
  const StereoModel m = make_test_rig();
  const Eigen::Vector3d p = testing::kTargetCentreHub + Eigen::Vector3d(20.0, -10.0, -30.0);
  const auto px = testing::project_stereo(m, std::vector<Eigen::Vector3d>{p});
  for (const auto method : {TriangulationMethod::kLinear, TriangulationMethod::kRefined}) {
    const TriangulatedPoint t = triangulate_point(m, px.left[0], px.right[0], method);
    constexpr double h = 1e-4;
    for (int k = 0; k < 4; ++k) {
      Eigen::Vector4d d = Eigen::Vector4d::Zero();
      d(k) = h;
      const Eigen::Vector3d plus = triangulate_hub(m, px.left[0] + d.head<2>(), px.right[0] + d.tail<2>(), method);
      const Eigen::Vector3d minus = triangulate_hub(m, px.left[0] - d.head<2>(), px.right[0] - d.tail<2>(), method);
      const Eigen::Vector3d numeric = (plus - minus) / (2 * h);
      EXPECT_LT((numeric - t.d_p_hub_d_uv.col(k)).norm(), 1e-6 * t.d_p_hub_d_uv.norm()) << "column " << k;
    }
  }
}

TEST(Triangulator, RefinementLowersTheReprojectionError) {
  RSMS_VERIFIES("LLR-EST-008");
  const StereoModel m = make_test_rig();
  const auto p_hub = sample_points();
  auto px = testing::project_stereo(m, p_hub);
  std::mt19937_64 rng(11);
  testing::add_pixel_noise(px, 0.5, rng);
  const Eigen::Isometry3d left_T_hub = m.hub_T_left.inverse();
  const Eigen::Isometry3d right_T_hub = m.left_T_right.inverse() * left_T_hub;
  auto reprojection = [&](const Eigen::Vector3d& p, std::size_t i) {
    return (project_to_pixel(m.left, left_T_hub * p).uv - px.left[i]).squaredNorm() +
           (project_to_pixel(m.right, right_T_hub * p).uv - px.right[i]).squaredNorm();
  };
  double linear_sum = 0.0, refined_sum = 0.0;
  for (std::size_t i = 0; i < p_hub.size(); ++i) {
    const double linear = reprojection(triangulate_hub(m, px.left[i], px.right[i]), i);
    const double refined = reprojection(triangulate_hub(m, px.left[i], px.right[i], TriangulationMethod::kRefined), i);
    EXPECT_LE(refined, linear * (1.0 + 1e-9)) << i;
    linear_sum += linear;
    refined_sum += refined;
  }
  std::printf("sum of squared reprojection errors: linear %.6g px^2, refined %.6g px^2\n", linear_sum, refined_sum);
  EXPECT_LT(refined_sum, linear_sum);
}

TEST(Triangulator, FlagsPointsBehindTheCamerasAndUndistortablePixels) {
  RSMS_VERIFIES("LLR-EST-012");
  const StereoModel m = make_test_rig();
  // A point behind both cameras projects, through the pinhole, to pixels whose rays meet behind them.
  const Eigen::Vector3d behind = m.hub_T_left * Eigen::Vector3d(5.0, 3.0, -200.0);
  const Eigen::Isometry3d right_T_hub = m.left_T_right.inverse() * m.hub_T_left.inverse();
  const Eigen::Vector3d in_left = m.hub_T_left.inverse() * behind, in_right = right_T_hub * behind;
  const Eigen::Vector2d uv_l = project_to_pixel(m.left, in_left).uv;
  const Eigen::Vector2d uv_r = project_to_pixel(m.right, in_right).uv;
  const TriangulatedPoint t = triangulate_point(m, uv_l, uv_r);
  EXPECT_FALSE(t.valid);
  EXPECT_TRUE(t.p_hub.array().isNaN().all());
  StereoModel folding = m;
  folding.left.D << -0.9, 0.0, 0.0, 0.0, 0.0;
  EXPECT_FALSE(triangulate_point(folding, Eigen::Vector2d(639.0, 0.0), uv_r).valid);
}

// MC/DC (certification/docs/README.md): each condition of a linear point's validity acting alone, through the
// undistorted entry point (whose converged flags the caller gives), and the refined method on an invalid linear
// point (it stays invalid, unrefined); the batch call's length check with only the right image's span short.
TEST(Triangulator, EachValidityConditionAloneMakesThePointInvalid) {
  RSMS_VERIFIES("LLR-EST-012");
  const StereoModel m = make_test_rig();
  const Eigen::Isometry3d right_T_left = m.left_T_right.inverse();
  auto normalized = [](const Eigen::Vector3d& p_cam) {
    NormalizedPoint n;
    n.xy = p_cam.head<2>() / p_cam.z();
    n.d_xy_d_uv = Eigen::Matrix2d::Identity();
    n.converged = true;
    return n;
  };
  const Eigen::Vector3d in_front = m.hub_T_left.inverse() * testing::kTargetCentreHub;
  const Eigen::Vector2d uv(320.0, 240.0);  // not read by the linear method
  const NormalizedPoint nl = normalized(in_front), nr = normalized(right_T_left * in_front);
  for (const auto method : {TriangulationMethod::kLinear, TriangulationMethod::kRefined}) {
    EXPECT_TRUE(triangulate_undistorted(m, uv, nl, uv, nr, TriangulationMethod::kLinear).valid);
    NormalizedPoint not_converged = nl;
    not_converged.converged = false;
    EXPECT_FALSE(triangulate_undistorted(m, uv, not_converged, uv, nr, method).valid);
    not_converged = nr;
    not_converged.converged = false;
    EXPECT_FALSE(triangulate_undistorted(m, uv, nl, uv, not_converged, method).valid);
  }
  // In front of the left camera, behind the right one: the two lines meet there, the depth in the right is < 0.
  // Right camera centre and axis in left coordinates; w: across the right axis, towards the left camera's depth.
  const Eigen::Vector3d c_right = m.left_T_right.translation(), axis_right = m.left_T_right.linear().col(2);
  const Eigen::Vector3d w = Eigen::Vector3d::UnitZ() - axis_right.z() * axis_right;
  ASSERT_GT(w.z(), 1e-6) << "parallel cameras: no point is in front of one and behind the other";
  const Eigen::Vector3d between = c_right - 10.0 * axis_right + (std::abs(c_right.z()) + 20.0) / w.z() * w;
  ASSERT_GT(between.z(), 0.0);
  ASSERT_LT((right_T_left * between).z(), 0.0);
  const TriangulatedPoint t = triangulate_undistorted(m, uv, normalized(between), uv,
                                                      normalized(right_T_left * between), TriangulationMethod::kLinear);
  EXPECT_FALSE(t.valid);
  std::vector<Eigen::Vector2d> left(3, uv), right(2, uv);
  std::vector<TriangulatedPoint> out(3);
  EXPECT_THROW(triangulate_hub(m, left, right, out), std::invalid_argument);
}

}  // namespace
}  // namespace rsms::estimation
