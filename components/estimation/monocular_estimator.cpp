#include "components/estimation/monocular_estimator.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "components/estimation/blob_selection.hpp"
#include "components/estimation/lens_model.hpp"

namespace rsms::estimation {
namespace {

using Matrix6 = Eigen::Matrix<double, 6, 6>;
using Vector6 = Eigen::Matrix<double, 6, 1>;

// Sum of squared reprojection errors at (R, t), with J^T J and J^T r into `normal`. Infinity when a disk is
// not in front of the camera (no pose there).
struct Normal {
  Matrix6 JtJ = Matrix6::Zero();
  Vector6 Jtr = Vector6::Zero();
  double depth_sum_mm = 0.0;
};
double evaluate(const CameraIntrinsics& camera, const Eigen::Isometry3d& cam_T_hub,
                std::span<const Eigen::Vector3d> p_f0, std::span<const Eigen::Vector2d> uv, const Eigen::Matrix3d& R,
                const Eigen::Vector3d& t, Normal& normal) {
  double cost = 0.0;
  const Eigen::Matrix3d R_ch = cam_T_hub.linear();
  for (std::size_t i = 0; i < p_f0.size(); ++i) {
    const Eigen::Vector3d rotated = R * p_f0[i];
    const Eigen::Vector3d p_cam = cam_T_hub * (rotated + t);
    if (!(p_cam.z() > 1e-6)) return std::numeric_limits<double>::infinity();
    const ProjectedPoint proj = project_to_pixel(camera, p_cam);
    const Eigen::Vector2d r = proj.uv - uv[i];
    cost += r.squaredNorm();
    // d(p_hub)/d(dtheta) = -[R p_f0]x for R' = exp([dtheta]x) R; d(p_hub)/dt = I.
    Eigen::Matrix<double, 2, 6> J;
    const Eigen::Matrix<double, 2, 3> d_uv_d_hub = proj.d_uv_d_p * R_ch;
    for (int k = 0; k < 3; ++k) J.col(k) = d_uv_d_hub * Eigen::Vector3d::Unit(k).cross(rotated);  // -[Rp]x e_k
    J.rightCols<3>() = d_uv_d_hub;
    normal.JtJ.noalias() += J.transpose() * J;
    normal.Jtr.noalias() += J.transpose() * r;
    normal.depth_sum_mm += p_cam.z();
  }
  return cost;
}

Eigen::Matrix3d exp_so3(const Eigen::Vector3d& w) {
  const double angle = w.norm();
  if (angle < 1e-300) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
}

// printf into a fixed reason buffer (truncated at its size; no allocation).
void set_reason(std::array<char, 128>& out, const char* fmt, ...) {
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(out.data(), out.size(), fmt, args);
  va_end(args);
}

}  // namespace

const char* to_string(CameraSide side) { return side == CameraSide::kLeft ? "left" : "right"; }

MonocularPose solve_monocular_pose(const CameraIntrinsics& camera, const Eigen::Isometry3d& cam_T_hub,
                                   std::span<const Eigen::Vector3d> p_f0_hub,
                                   std::span<const Eigen::Vector2d> uv_distorted, int max_iterations) {
  if (p_f0_hub.size() != uv_distorted.size()) {
    throw std::invalid_argument("solve_monocular_pose: p_f0_hub and uv_distorted differ in length");
  }
  if (p_f0_hub.size() < 4 || p_f0_hub.size() > static_cast<std::size_t>(kDiskCount)) {
    throw std::invalid_argument("solve_monocular_pose: needs 4..8 points");
  }
  MonocularPose pose;
  // Levenberg-Marquardt from the zero-angle pose: the blade's range (Table 1, within +/-22 deg) is a small
  // rotation of the installation's pose, far from the planar target's mirrored solution (docs).
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  Normal normal;
  double cost = evaluate(camera, cam_T_hub, p_f0_hub, uv_distorted, R, t, normal);
  if (!std::isfinite(cost)) return pose;
  double lambda = 1e-3;
  bool converged = false;
  int it = 0;
  for (; it < max_iterations && !converged; ++it) {
    bool stepped = false;
    while (!stepped && lambda < 1e12) {
      Matrix6 A = normal.JtJ;
      A.diagonal() *= 1.0 + lambda;
      const Vector6 delta = -A.ldlt().solve(normal.Jtr);
      if (!delta.allFinite()) return pose;
      // At the minimum (a step below 1e-10 rad and 1e-8 mm): rounding decides whether it lowers the cost, so do
      // not raise the damping over it.
      if (delta.head<3>().norm() < 1e-10 && delta.tail<3>().norm() < 1e-8) {
        converged = stepped = true;
        break;
      }
      const Eigen::Matrix3d R_new = exp_so3(delta.head<3>()) * R;
      const Eigen::Vector3d t_new = t + delta.tail<3>();
      // The normal equations at the trial point come with its cost: most trials are taken.
      Normal trial;
      const double cost_new = evaluate(camera, cam_T_hub, p_f0_hub, uv_distorted, R_new, t_new, trial);
      if (cost_new <= cost) {
        // Converged when the cost stalls under an undamped (Gauss-Newton) step: a heavily damped step is short
        // and lowers the cost little far from the minimum too.
        converged = lambda <= 1e-2 && cost - cost_new <= 1e-12 * std::max(cost, 1e-30);
        R = R_new;
        t = t_new;
        cost = cost_new;
        normal = trial;
        lambda = std::max(lambda * 0.1, 1e-12);
        stepped = true;
      } else {
        lambda *= 10.0;
      }
    }
    if (!stepped) {
      converged = true;  // no step lowers the cost: at the minimum within rounding
      break;
    }
  }
  // Re-orthonormalise (the products of exp() steps drift by rounding only, far below anything the cost or the
  // information matrix at (R, t) could show).
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
  R = svd.matrixU() * svd.matrixV().transpose();
  pose.converged = converged && std::isfinite(cost);
  pose.R = R;
  pose.t_mm = t;
  pose.iterations = it;
  pose.rms_px = std::sqrt(cost / static_cast<double>(2 * p_f0_hub.size()));
  pose.mean_depth_mm = normal.depth_sum_mm / static_cast<double>(p_f0_hub.size());
  pose.information = normal.JtJ;
  return pose;
}

PoseUncertainty monocular_pose_uncertainty(const MonocularPose& pose, double sigma_px) {
  PoseUncertainty out;
  const Eigen::FullPivLU<Matrix6> lu(pose.information);
  if (!pose.converged || !lu.isInvertible()) return out;
  const Matrix6 covariance = sigma_px * sigma_px * lu.inverse();
  out.rotation_covariance_rad2 = covariance.topLeftCorner<3, 3>();
  const Eigen::Matrix3d J = angles_jacobian_wrt_rotation_vector(angles_from_rotation(pose.R));
  out.angle_covariance_deg2 = J * out.rotation_covariance_rad2 * J.transpose();
  out.sigma.lag_deg = std::sqrt(std::max(0.0, out.angle_covariance_deg2(0, 0)));
  out.sigma.flap_deg = std::sqrt(std::max(0.0, out.angle_covariance_deg2(1, 1)));
  out.sigma.pitch_deg = std::sqrt(std::max(0.0, out.angle_covariance_deg2(2, 2)));
  out.valid = out.angle_covariance_deg2.allFinite();
  return out;
}

MonocularEstimator::MonocularEstimator(const StereoModel& model, const TargetModel& target,
                                       const EstimatorParameters& params, const MonocularParameters& mono)
    : target_(target), params_(params), mono_(mono), layout_(make_matching_layout(model, target)) {
  if (!(params.min_area_px >= 0.0 && params.max_area_px > params.min_area_px)) {
    throw std::invalid_argument("monocular estimator: area limits must satisfy 0 <= min_area_px < max_area_px");
  }
  if (!(params.centroid_sigma_px > 0.0)) {
    throw std::invalid_argument("monocular estimator: centroid_sigma_px must be > 0");
  }
  if (!(mono.max_reprojection_rms_px > 0.0) || !(mono.max_sigma_deg > 0.0) || mono.max_iterations < 1) {
    throw std::invalid_argument(
        "monocular estimator: max_reprojection_rms_px and max_sigma_deg must be > 0, max_iterations >= 1");
  }
  camera_ = {model.left, model.right};
  const Eigen::Isometry3d left_T_hub = model.hub_T_left.inverse();
  cam_T_hub_ = {left_T_hub, model.left_T_right.inverse() * left_T_hub};
}

MonocularEstimate MonocularEstimator::estimate(CameraSide camera, std::span<const Blob> blobs,
                                               std::string_view other_camera_reason) const {
  MonocularEstimate out;
  out.camera = camera;
  const char* name = to_string(camera);
  const int other_len = static_cast<int>(std::min<std::size_t>(other_camera_reason.size(), 100));
  const char* other = other_camera_reason.data();
  const auto side = static_cast<std::size_t>(camera == CameraSide::kLeft ? 0 : 1);

  // 1. Selection by area; exactly the eight disks (one image cannot verify a 7-of-8 hypothesis).
  const SelectedBlobs sel = select_blobs_by_area(blobs, params_.min_area_px, params_.max_area_px);
  if (sel.offered != kDiskCount) {
    set_reason(out.reason_text, "%s camera only: %d blobs after area selection (need 8); %.*s", name, sel.offered,
               other_len, other);
    return out;
  }
  // 2-4. Which blob is which disk (the stereo path's matcher with this camera's layout), the PnP against the
  // known target in the hub frame through this camera's calibrated pose, and the consistency checks: the
  // reprojection gate (a wrong labelling or a displaced blob misses by pixels) and plausible angles (as
  // stereo). With two cameras recovery can repair a mislabelled image from the other one; here the other
  // matching methods are tried in turn instead, and the first labelling that passes both checks is used
  // (docs/monocular-mode.md: a wrong labelling cannot pass the gate).
  const ImageLayout& layout = camera == CameraSide::kLeft ? layout_.left : layout_.right;
  const MatchingMethod configured = params_.recovery.matching;
  const std::array<MatchingMethod, 3> methods{
      configured, configured == MatchingMethod::kLineFit ? MatchingMethod::kSplittingLine : MatchingMethod::kLineFit,
      configured == MatchingMethod::kHorizontalSpacing ? MatchingMethod::kSplittingLine
                                                       : MatchingMethod::kHorizontalSpacing};
  MonocularPose pose;
  bool accepted = false;
  MatchingMethod used = configured;
  for (std::size_t m = 0; m < methods.size() && !accepted; ++m) {
    const auto labels = match_disks(sel.span(), layout, methods[m]);
    if (!labels) {
      if (m == 0)
        set_reason(out.reason_text, "%s camera only: the disks could not be matched; %.*s", name, other_len, other);
      continue;
    }
    std::array<Eigen::Vector2d, kDiskCount> uv;
    for (std::size_t i = 0; i < kDiskCount; ++i) uv[i] = sel.uv[static_cast<std::size_t>((*labels)[i])];
    const MonocularPose candidate =
        solve_monocular_pose(camera_[side], cam_T_hub_[side], target_.p_f0_hub, uv, mono_.max_iterations);
    const BladeAngles a = angles_from_rotation(candidate.R);
    const double bound = params_.recovery.max_abs_angle_deg;
    const bool plausible =
        std::abs(a.lag_deg) <= bound && std::abs(a.flap_deg) <= bound && std::abs(a.pitch_deg) <= bound;
    if (!candidate.converged) {
      if (m == 0)
        set_reason(out.reason_text, "%s camera only: no monocular pose (fit did not converge); %.*s", name, other_len,
                   other);
    } else if (candidate.rms_px > mono_.max_reprojection_rms_px) {
      if (m == 0)
        set_reason(out.reason_text, "%s camera only: reprojection RMS %.3f px > bound %.3f px; %.*s", name,
                   candidate.rms_px, mono_.max_reprojection_rms_px, other_len, other);
    } else if (!plausible) {
      if (m == 0)
        set_reason(out.reason_text, "%s camera only: implausible pose (lag %.1f, flap %.1f, pitch %.1f); %.*s", name,
                   a.lag_deg, a.flap_deg, a.pitch_deg, other_len, other);
    } else {
      pose = candidate;
      used = methods[m];
      accepted = true;
    }
  }
  if (!accepted) return out;
  out.angles = angles_from_rotation(pose.R);
  out.t_mm = pose.t_mm;
  out.disks_used = kDiskCount;
  out.reprojection_rms_px = pose.rms_px;
  out.residual_mm = pose.rms_px * pose.mean_depth_mm / camera_[side].K(0, 0);

  // 5. The accuracy the sigma allows.
  // The noise behind the sigma: the assumed centroid noise, or the one the fit itself shows when larger
  // (a-posteriori estimate from the reprojection RMS over 16 coordinates less 6 pose parameters), so that a
  // noisier image than assumed reports, and is gated on, its real uncertainty.
  const double dof = 2.0 * kDiskCount - 6.0;
  const double observed_sigma_px = pose.rms_px * std::sqrt(2.0 * kDiskCount / dof);
  const PoseUncertainty u = monocular_pose_uncertainty(pose, std::max(params_.centroid_sigma_px, observed_sigma_px));
  out.sigma = u.sigma;
  const double worst = std::max({u.sigma.lag_deg, u.sigma.flap_deg, u.sigma.pitch_deg});
  if (!u.valid || !(worst <= mono_.max_sigma_deg)) {
    set_reason(out.reason_text, "%s camera only: monocular 1-sigma %.3f deg > bound %.3f deg; %.*s", name, worst,
               mono_.max_sigma_deg, other_len, other);
    return out;
  }
  out.status = SampleStatus::kDegraded;
  if (used == configured) {
    set_reason(out.reason_text, "%s camera only: %.*s", name, other_len, other);
  } else {
    set_reason(out.reason_text, "%s camera only (disks matched by %s): %.*s", name, matching_method_name(used),
               other_len, other);
  }
  return out;
}

}  // namespace rsms::estimation
