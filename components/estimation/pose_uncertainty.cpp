#include "components/estimation/pose_uncertainty.hpp"

#include <Eigen/LU>

#include <array>
#include <cmath>
#include <stdexcept>

namespace rsms::estimation {
namespace {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0.0, -v.z(), v.y(),  //
      v.z(), 0.0, -v.x(),   //
      -v.y(), v.x(), 0.0;
  return m;
}

// Upper bound on the points one sample can carry (8 disks; recovery passes subsets). Keeps the hot path free
// of allocations.
constexpr std::size_t kMaxPoints = 16;

}  // namespace

Eigen::Matrix3d point_covariance(const Eigen::Matrix<double, 3, 4>& d_p_hub_d_uv, double sigma_px) {
  return sigma_px * sigma_px * d_p_hub_d_uv * d_p_hub_d_uv.transpose();
}

PoseUncertainty propagate_pose_uncertainty(const Eigen::Matrix3d& R, std::span<const Eigen::Vector3d> p_f0,
                                           std::span<const Eigen::Matrix3d> cov_p_hub) {
  if (p_f0.size() != cov_p_hub.size()) {
    throw std::invalid_argument("propagate_pose_uncertainty: p_f0 and cov_p_hub differ in length");
  }
  PoseUncertainty out;
  if (p_f0.size() < 3) return out;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : p_f0) mean += p;
  mean /= static_cast<double>(p_f0.size());
  Eigen::Matrix3d information = Eigen::Matrix3d::Zero();  // sum S_i^T S_i
  Eigen::Matrix3d noise = Eigen::Matrix3d::Zero();        // sum S_i^T Cov_i S_i
  for (std::size_t i = 0; i < p_f0.size(); ++i) {
    const Eigen::Matrix3d S = -skew(R * (p_f0[i] - mean));
    information.noalias() += S.transpose() * S;
    noise.noalias() += S.transpose() * cov_p_hub[i] * S;
  }
  bool invertible = false;
  double det = 0.0;
  Eigen::Matrix3d M;
  information.computeInverseAndDetWithCheck(M, det, invertible, 1e-12 * std::pow(information.trace(), 3));
  if (!invertible) return out;
  out.rotation_covariance_rad2 = M * noise * M.transpose();
  const Eigen::Matrix3d J = angles_jacobian_wrt_rotation_vector(angles_from_rotation(R));
  out.angle_covariance_deg2 = J * out.rotation_covariance_rad2 * J.transpose();
  out.sigma.lag_deg = std::sqrt(out.angle_covariance_deg2(0, 0));
  out.sigma.flap_deg = std::sqrt(out.angle_covariance_deg2(1, 1));
  out.sigma.pitch_deg = std::sqrt(out.angle_covariance_deg2(2, 2));
  out.valid = out.angle_covariance_deg2.allFinite();
  return out;
}

PoseUncertainty propagate_pose_uncertainty(const AttitudeFit& fit, std::span<const Eigen::Vector3d> p_f0,
                                           std::span<const TriangulatedPoint> points, double sigma_px) {
  if (p_f0.size() != points.size()) {
    throw std::invalid_argument("propagate_pose_uncertainty: p_f0 and points differ in length");
  }
  if (points.size() > kMaxPoints) throw std::invalid_argument("propagate_pose_uncertainty: too many points");
  std::array<Eigen::Matrix3d, kMaxPoints> cov;
  for (std::size_t i = 0; i < points.size(); ++i) cov[i] = point_covariance(points[i].d_p_hub_d_uv, sigma_px);
  if (!fit.valid) return {};
  return propagate_pose_uncertainty(fit.R, p_f0, std::span<const Eigen::Matrix3d>(cov.data(), points.size()));
}

}  // namespace rsms::estimation
