#pragma once
// The DEGRADED mode (ARCHITECTURE §4, issue 7 item 5): when only one camera's frame arrived for a trigger, the
// blade pose from that camera alone, by PnP against the known target, flagged DEGRADED with its (larger)
// 1-sigma per angle; or INVALID with the reason when the monocular pose cannot be trusted to the accuracy
// requirement (0.5 deg on each angle, HLR-ACC-001). Never a wrong number marked usable.
//
// One sample, top to bottom (MonocularEstimator::estimate):
//   blobs -> selection by area (as in stereo) -> exactly eight blobs (no 7-of-8 recovery with one camera: see
//   docs/monocular-mode.md) -> match_disks with that camera's ImageLayout (the stereo path's splitting line)
//   -> solve_monocular_pose: Levenberg-Marquardt on the distorted-pixel reprojection error over the hub-frame
//   pose (R, t) of p_f = R p_f0 + t, started at the zero-angle pose (the installation's own) -> checks:
//   reprojection RMS gate (a wrong or displaced blob), plausible angles (as stereo), 1-sigma per angle within
//   max_sigma_deg -> DEGRADED, angles and t as in the stereo path (same R = Rz(lag) Ry(flap) Rx(pitch)).
// The 1-sigma is the Gauss-Newton covariance sigma_px^2 (J^T J)^-1 of the pose at the solution (J: d(pixels)
// / d(rotation vector, t), analytic), its rotation block mapped to the three angles exactly as the stereo
// path does (angles_jacobian_wrt_rotation_vector); sigma_px is the assumed centroid noise or, when larger, the
// noise the fit's own reprojection RMS shows. Pure core: no I/O, no clock; no allocation per sample.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <span>
#include <string_view>

#include "components/estimation/blob.hpp"
#include "components/estimation/disk_matcher.hpp"
#include "components/estimation/pose_uncertainty.hpp"
#include "components/estimation/sample_estimator.hpp"
#include "components/estimation/stereo_model.hpp"
#include "components/estimation/target_model.hpp"

namespace rsms::estimation {

enum class CameraSide { kLeft, kRight };

const char* to_string(CameraSide side);  // "left", "right"

struct MonocularParameters {
  // Reprojection RMS bound of the monocular fit over the 16 pixel coordinates, px. 3x the assumed centroid
  // noise (0.05 px): a wrong or displaced blob shows far above it (docs/monocular-mode.md: the wrong-blob scan).
  double max_reprojection_rms_px = 0.15;
  // Largest 1-sigma accepted on any angle, degrees: 5 sigma within the 0.5 deg accuracy requirement.
  double max_sigma_deg = 0.1;
  int max_iterations = 30;  // Levenberg-Marquardt iterations (the rig's poses converge in 4..8)
};

// The pose of the target from one image: p_f = R p_f0 + t (hub frame, mm) at the minimum of the reprojection
// error, with the Gauss-Newton information matrix J^T J (px^-2 units dropped: multiply the inverse by
// sigma_px^2) over (rotation vector dtheta, hub frame, R' = exp([dtheta]x) R; t, mm).
struct MonocularPose {
  bool converged = false;  // false: a disk went behind the camera or the iterations ran out
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t_mm = Eigen::Vector3d::Zero();
  double rms_px = 0.0;         // sqrt(mean over the 2n coordinates of the squared reprojection error), px
  double mean_depth_mm = 0.0;  // mean distance of the disks along the optical axis, mm
  Eigen::Matrix<double, 6, 6> information = Eigen::Matrix<double, 6, 6>::Zero();  // J^T J, px^2 per unit
  int iterations = 0;
};

// p_f0_hub and uv_distorted: corresponding points (same length, 4..kDiskCount), uv in distorted pixels of
// the camera whose pose in the hub is hub_T_camera's inverse cam_T_hub. Throws std::invalid_argument when
// the spans differ in length or hold fewer than 4 or more than kDiskCount points.
MonocularPose solve_monocular_pose(const CameraIntrinsics& camera, const Eigen::Isometry3d& cam_T_hub,
                                   std::span<const Eigen::Vector3d> p_f0_hub,
                                   std::span<const Eigen::Vector2d> uv_distorted, int max_iterations);

// 1-sigma per angle (degrees) of a monocular pose for isotropic centroid noise sigma_px; valid false when
// the information matrix is singular.
PoseUncertainty monocular_pose_uncertainty(const MonocularPose& pose, double sigma_px);

struct MonocularEstimate {
  SampleStatus status = SampleStatus::kInvalid;  // kDegraded or kInvalid
  CameraSide camera = CameraSide::kLeft;         // the camera the pose comes from
  BladeAngles angles;                            // degrees (meaningless when INVALID)
  Eigen::Vector3d t_mm = Eigen::Vector3d::Zero();
  AngleSigma sigma;  // 1-sigma per angle, degrees
  int disks_used = 0;
  double reprojection_rms_px = 0.0;
  // The reprojection RMS scaled to the target's distance (rms_px * depth / f): the RMS miss in the target
  // plane, mm, so that BladeState.residual_mm keeps its unit in DEGRADED samples.
  double residual_mm = 0.0;
  // Which camera and why (fits BladeState.reason, string<128>; a fixed buffer: no allocation per sample).
  std::array<char, 128> reason_text{};
  std::string_view reason() const { return reason_text.data(); }
};

class MonocularEstimator {
 public:
  // The same model, target and estimator parameters as the stereo estimator (area limits, centroid sigma,
  // matching method, plausibility bound). Throws std::invalid_argument for a bad installation (as
  // make_matching_layout) or parameters out of range.
  MonocularEstimator(const StereoModel& model, const TargetModel& target, const EstimatorParameters& params = {},
                     const MonocularParameters& mono = {});

  // blobs: every blob `camera` reported, any order. other_camera_reason: why the other camera's frame is
  // missing (the acquisition's reason, e.g. "right: no frame within the timeout"), quoted in the reason.
  MonocularEstimate estimate(CameraSide camera, std::span<const Blob> blobs,
                             std::string_view other_camera_reason) const;

  const MonocularParameters& parameters() const { return mono_; }

 private:
  TargetModel target_;
  EstimatorParameters params_;
  MonocularParameters mono_;
  MatchingLayout layout_;
  std::array<CameraIntrinsics, 2> camera_;      // left, right
  std::array<Eigen::Isometry3d, 2> cam_T_hub_;  // left_T_hub, right_T_hub
};

}  // namespace rsms::estimation
