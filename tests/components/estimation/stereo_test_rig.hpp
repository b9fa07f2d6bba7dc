#pragma once
// A realistic stereo rig and target for the geometry tests and benchmarks, built here rather than taken from
// simulation/ so that the geometry core is tested on its own. Header-only so bench/ can share it.
//
// Geometry (hub frame, mm; ARCHITECTURE §1): pattern C target on the tension link, centre (160, 0, -40),
// rows along +X_f, E column on the -Y_f side. Two 640x480 cameras, f = 4.5 mm on 7.4 um pixels (608 px),
// 100 mm apart along Y_f, 320 mm above the target plane (Z_f = -360), both aimed at the target centre (toe-in
// ~9 deg, so left_T_right has a real rotation). Moderate barrel distortion (about 8 px at the corners) and
// decentring, different per camera. Pixels are made with cv::projectPoints: the reference implementation of
// the distortion model, independent of components/estimation/lens_model.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/core/eigen.hpp>

#include <array>
#include <random>
#include <span>
#include <vector>

#include "components/estimation/blade_angles.hpp"
#include "components/estimation/stereo_model.hpp"
#include "components/estimation/target_model.hpp"

namespace rsms::estimation::testing {

// hub_T_camera for a camera at position_hub with its optical axis through aim_hub and image x along the
// component of right_hub perpendicular to the axis.
inline Eigen::Isometry3d camera_looking_at(const Eigen::Vector3d& position_hub, const Eigen::Vector3d& aim_hub,
                                           const Eigen::Vector3d& right_hub) {
  const Eigen::Vector3d z = (aim_hub - position_hub).normalized();
  const Eigen::Vector3d x = (right_hub - right_hub.dot(z) * z).normalized();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear().col(0) = x;
  T.linear().col(1) = z.cross(x);
  T.linear().col(2) = z;
  T.translation() = position_hub;
  return T;
}

inline const Eigen::Vector3d kTargetCentreHub(160.0, 0.0, -40.0);

inline StereoModel make_test_rig(double baseline_mm = 100.0, double height_mm = 320.0) {
  StereoModel m;
  m.image_width = 640;
  m.image_height = 480;
  const double f = 4.5 / 7.4e-3;
  m.left.K << f, 0.0, 321.8, 0.0, f, 237.6, 0.0, 0.0, 1.0;
  m.right.K << f * 1.002, 0.0, 318.1, 0.0, f * 1.001, 241.9, 0.0, 0.0, 1.0;
  m.left.D << -0.12, 0.05, 4e-4, -3e-4, -0.01;
  m.right.D << -0.11, 0.045, -3e-4, 5e-4, -0.012;
  const Eigen::Vector3d rig_centre = kTargetCentreHub + Eigen::Vector3d(-60.0, 0.0, -height_mm);
  const Eigen::Vector3d half_baseline(0.0, baseline_mm / 2.0, 0.0);
  const Eigen::Isometry3d hub_T_left =
      camera_looking_at(rig_centre - half_baseline, kTargetCentreHub, Eigen::Vector3d::UnitY());
  const Eigen::Isometry3d hub_T_right =
      camera_looking_at(rig_centre + half_baseline, kTargetCentreHub, Eigen::Vector3d::UnitY());
  m.hub_T_left = hub_T_left;
  m.left_T_right = hub_T_left.inverse() * hub_T_right;
  return m;
}

inline TargetModel make_test_target(Pattern pattern = Pattern::C) {
  TargetPlacement placement;
  placement.center_hub = kTargetCentreHub;
  placement.row_dir_hub = Eigen::Vector3d::UnitX();
  placement.col_dir_hub = Eigen::Vector3d::UnitY();
  return make_target_model(pattern, placement);
}

// p_f = R p_f0 + t for every disk.
inline std::array<Eigen::Vector3d, kDiskCount> posed_points(const TargetModel& target, const Eigen::Matrix3d& R,
                                                            const Eigen::Vector3d& t_mm) {
  std::array<Eigen::Vector3d, kDiskCount> p;
  for (std::size_t i = 0; i < p.size(); ++i) p[i] = R * target.p_f0_hub[i] + t_mm;
  return p;
}

// Distorted pixels of hub points in one camera through cv::projectPoints.
inline std::vector<Eigen::Vector2d> project_opencv(const CameraIntrinsics& camera, const Eigen::Isometry3d& hub_T_cam,
                                                   std::span<const Eigen::Vector3d> p_hub) {
  const Eigen::Isometry3d cam_T_hub = hub_T_cam.inverse();
  std::vector<cv::Point3d> object;
  for (const Eigen::Vector3d& p : p_hub) object.emplace_back(p.x(), p.y(), p.z());
  cv::Mat R_cv, rvec, K, D;
  const Eigen::Matrix3d R = cam_T_hub.linear();
  cv::eigen2cv(R, R_cv);
  cv::Rodrigues(R_cv, rvec);
  const Eigen::Vector3d t = cam_T_hub.translation();
  const cv::Mat tvec = (cv::Mat_<double>(3, 1) << t.x(), t.y(), t.z());
  cv::eigen2cv(camera.K, K);
  cv::eigen2cv(camera.D, D);
  std::vector<cv::Point2d> image;
  cv::projectPoints(object, rvec, tvec, K, D, image);
  std::vector<Eigen::Vector2d> uv;
  for (const cv::Point2d& q : image) uv.emplace_back(q.x, q.y);
  return uv;
}

struct StereoPixels {
  std::vector<Eigen::Vector2d> left;
  std::vector<Eigen::Vector2d> right;
};

inline StereoPixels project_stereo(const StereoModel& model, std::span<const Eigen::Vector3d> p_hub) {
  return {project_opencv(model.left, model.hub_T_left, p_hub),
          project_opencv(model.right, model.hub_T_left * model.left_T_right, p_hub)};
}

// Adds independent Gaussian noise of sigma_px to every coordinate.
inline void add_pixel_noise(StereoPixels& px, double sigma_px, std::mt19937_64& rng) {
  std::normal_distribution<double> noise(0.0, sigma_px);
  for (auto* side : {&px.left, &px.right}) {
    for (Eigen::Vector2d& uv : *side) uv += Eigen::Vector2d(noise(rng), noise(rng));
  }
}

// A uniformly random pose over the paper's Table 1 range (lag -13.5..10.3, flap -6..18, pitch -22..20 deg).
inline BladeAngles random_table1_angles(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> lag(-13.5, 10.3), flap(-6.0, 18.0), pitch(-22.0, 20.0);
  BladeAngles a;
  a.lag_deg = lag(rng);
  a.flap_deg = flap(rng);
  a.pitch_deg = pitch(rng);
  return a;
}

}  // namespace rsms::estimation::testing
