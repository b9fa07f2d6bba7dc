// planar_pose: recovery's monocular pose without OpenCV must be cv::solvePnP's IPPE pose (recovery's gates and
// predictions read it), on the images recovery meets: noisy, mislabelled, with a displaced blob.
#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>

#include <array>
#include <cmath>
#include <cstdio>
#include <random>

#include "components/estimation/planar_pose.hpp"
#include "simulation/accuracy_campaign.hpp"
#include "tests/support/requirement_tag.hpp"

using namespace rsms;

namespace {

cv::Matx33d camera_matrix(const estimation::CameraIntrinsics& cam) {
  cv::Matx33d K;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) K(r, c) = cam.K(r, c);
  return K;
}

cv::Matx<double, 1, 5> distortion(const estimation::CameraIntrinsics& cam) {
  cv::Matx<double, 1, 5> D;
  for (int i = 0; i < 5; ++i) D(0, i) = cam.D(i);
  return D;
}

}  // namespace

TEST(PlanarPose, UndistortionIsCvUndistortPointsBitForBit) {
  RSMS_VERIFIES("LLR-EST-070", "LLR-EST-073");
  const auto rig = simulation::default_virtual_installation();
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-50.0, 690.0), v(-50.0, 530.0);  // beyond the image too
  int differing = 0;
  for (const auto* cam : {&rig.stereo.left, &rig.stereo.right}) {
    ASSERT_TRUE(estimation::opencv_undistortion_applies(*cam));
    for (int k = 0; k < 20000; ++k) {
      const std::array<cv::Point2d, 1> pixel{cv::Point2d(u(rng), v(rng))};
      std::array<cv::Point2d, 1> expected;
      cv::undistortPoints(pixel, expected, camera_matrix(*cam), distortion(*cam));
      const Eigen::Vector2d got = estimation::undistort_like_opencv(*cam, {pixel[0].x, pixel[0].y});
      differing += got.x() != expected[0].x || got.y() != expected[0].y ? 1 : 0;
    }
  }
  EXPECT_EQ(differing, 0);
}

TEST(PlanarPose, IsCvSolvePnPIppeOnNoisyMislabelledAndDisplacedImages) {
  RSMS_VERIFIES("LLR-EST-070", "LLR-EST-073");
  const auto rig = simulation::default_virtual_installation();
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> angle(-25.0, 25.0);
  std::normal_distribution<double> noise(0.0, 1.0);
  int compared = 0, declined = 0, opencv_failed = 0;
  double worst_R = 0.0, worst_t_mm = 0.0;
  for (auto pattern : {estimation::Pattern::A, estimation::Pattern::B, estimation::Pattern::C}) {
    const auto target = simulation::target_for(rig, pattern);
    const simulation::CentroidProjector projector(rig.stereo, target);
    std::array<cv::Point3d, estimation::kDiskCount> object;
    for (std::size_t i = 0; i < object.size(); ++i) {
      object[i] = {target.p_f0_hub[i].x(), target.p_f0_hub[i].y(), target.p_f0_hub[i].z()};
    }
    for (int k = 0; k < 600; ++k) {
      const auto uv = projector.project_centres(simulation::blade_rotation(angle(rng), 0.6 * angle(rng), angle(rng)),
                                                Eigen::Vector3d::Zero());
      for (int c = 0; c < 2; ++c) {
        const auto& cam = c == 0 ? rig.stereo.left : rig.stereo.right;
        const double sigma_px = (k % 4) * 1.0;  // 0, 1, 2, 3 px
        std::array<cv::Point2d, estimation::kDiskCount> image;
        for (std::size_t i = 0; i < image.size(); ++i) {
          const auto& p = uv[static_cast<std::size_t>(c)][i];
          image[i] = {p.x() + sigma_px * noise(rng), p.y() + sigma_px * noise(rng)};
        }
        if (k % 7 == 0) std::swap(image[k % 8], image[(k + 3) % 8]);         // two disks mislabelled
        if (k % 11 == 0) image[k % 8] = {k % 2 == 0 ? 40.0 : 600.0, 400.0};  // a displaced blob
        cv::Vec3d rvec, tvec;
        if (!cv::solvePnP(object, image, camera_matrix(cam), distortion(cam), rvec, tvec, false, cv::SOLVEPNP_IPPE)) {
          ++opencv_failed;
          continue;
        }
        estimation::PlanarImage pixels;
        for (std::size_t i = 0; i < image.size(); ++i) pixels[i] = {image[i].x, image[i].y};
        const auto pose = estimation::planar_pose_ippe(cam, target.p_f0_hub, pixels);
        if (!pose) {
          ++declined;  // recovery asks cv::solvePnP then
          continue;
        }
        cv::Matx33d R;
        cv::Rodrigues(rvec, R);
        for (int r = 0; r < 3; ++r) {
          for (int q = 0; q < 3; ++q) worst_R = std::max(worst_R, std::abs(R(r, q) - pose->linear()(r, q)));
          worst_t_mm = std::max(worst_t_mm, std::abs(tvec(r) - pose->translation()(r)));
        }
        ++compared;
      }
    }
  }
  RecordProperty("compared", compared);
  RecordProperty("declined", declined);
  char worst[64];
  std::snprintf(worst, sizeof worst, "R %.1e, t %.1e mm", worst_R, worst_t_mm);
  RecordProperty("worst_difference", worst);
  EXPECT_EQ(opencv_failed, 0);
  EXPECT_LE(declined, compared / 100) << "planar_pose_ippe should answer nearly always";
  EXPECT_GT(compared, 3000);
  // Rounding, not a different pose: a pixel moves by ~1e-8 px at most (f ~ 800 px, depth ~ 1 m).
  EXPECT_LT(worst_R, 1e-9);
  EXPECT_LT(worst_t_mm, 1e-6);
}

TEST(PlanarPose, DeclinesWhereTheGeometryDecidesNothing) {
  RSMS_VERIFIES("LLR-EST-070");
  estimation::PlanarObject line{}, non_planar{};
  estimation::PlanarImage image{};
  for (std::size_t i = 0; i < line.size(); ++i) {
    line[i] = {10.0 * static_cast<double>(i), 0.0, 0.0};
    non_planar[i] = {10.0 * static_cast<double>(i % 4), 20.0 * static_cast<double>(i / 4), (i % 3 == 0) ? 5.0 : 0.0};
    image[i] = {300.0 + 5.0 * static_cast<double>(i), 200.0 + 9.0 * static_cast<double>(i % 4)};
  }
  estimation::CameraIntrinsics cam;
  cam.K << 800, 0, 320, 0, 800, 240, 0, 0, 1;
  EXPECT_FALSE(estimation::planar_pose_ippe(cam, line, image).has_value());
  EXPECT_FALSE(estimation::planar_pose_ippe(cam, non_planar, image).has_value());
  estimation::CameraIntrinsics skewed = cam;
  skewed.K(0, 1) = 0.5;
  EXPECT_FALSE(estimation::opencv_undistortion_applies(skewed));
  estimation::PlanarObject flat{};
  for (std::size_t i = 0; i < flat.size(); ++i)
    flat[i] = {30.0 * static_cast<double>(i % 4), 60.0 * static_cast<double>(i / 4), 0.0};
  EXPECT_FALSE(estimation::planar_pose_ippe(skewed, flat, image).has_value());
}
