#pragma once
// 1-sigma uncertainty of lag, flap and pitch propagated from the centroid noise (issue 3 item 7, HLR-QLT-001).
// Model: each centroid coordinate (uL, vL, uR, vR) of each disk carries independent noise of sigma_px. It is
// linearised through the triangulation (TriangulatedPoint::d_p_hub_d_uv gives each point's 3x3 covariance in
// the hub frame) and through the rigid fit: for the least-squares rotation, a small rotation vector dtheta
// (hub frame, R' = exp([dtheta]x) R) satisfies dtheta = M sum_i S_i^T dY_i with S_i = -[R X_i]x (X_i the
// centred model points), M = (sum S_i^T S_i)^-1, so Cov(dtheta) = M (sum S_i^T Cov_i S_i) M^T. Centring does
// not change this because sum S_i = 0. Finally angles_jacobian_wrt_rotation_vector maps it to degrees.
// Valid while the noise is small against the target (linearisation), which holds by orders of magnitude.
#include <Eigen/Core>

#include <span>

#include "components/estimation/attitude_solver.hpp"
#include "components/estimation/triangulator.hpp"

namespace rsms::estimation {

struct AngleSigma {
  double lag_deg = 0.0;
  double flap_deg = 0.0;
  double pitch_deg = 0.0;
};

struct PoseUncertainty {
  AngleSigma sigma;                                                    // 1-sigma per angle, degrees
  Eigen::Matrix3d angle_covariance_deg2 = Eigen::Matrix3d::Zero();     // (lag, flap, pitch), deg^2
  Eigen::Matrix3d rotation_covariance_rad2 = Eigen::Matrix3d::Zero();  // dtheta, hub frame, rad^2
  bool valid = false;  // false for fewer than 3 points or a degenerate point set
};

// Covariance (mm^2, hub frame) of a triangulated point from isotropic pixel noise sigma_px.
Eigen::Matrix3d point_covariance(const Eigen::Matrix<double, 3, 4>& d_p_hub_d_uv, double sigma_px);

// R: the fitted rotation; p_f0: the model points used in the fit; cov_p_hub: their measured points'
// covariances, same order. Throws std::invalid_argument when the spans differ in length.
PoseUncertainty propagate_pose_uncertainty(const Eigen::Matrix3d& R, std::span<const Eigen::Vector3d> p_f0,
                                           std::span<const Eigen::Matrix3d> cov_p_hub);

// Convenience for one sample: the points exactly as triangulated for the fit (same order as p_f0).
PoseUncertainty propagate_pose_uncertainty(const AttitudeFit& fit, std::span<const Eigen::Vector3d> p_f0,
                                           std::span<const TriangulatedPoint> points, double sigma_px);

}  // namespace rsms::estimation
