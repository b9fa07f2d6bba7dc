#pragma once
// Blade attitude from corresponding disk centres (paper §3.1): given p_f0 (zero-angle model points, hub
// frame, mm) and p_f (measured points, hub frame, mm), find R and t with p_f = R p_f0 + t.
// Both fits take spans of corresponding points, so any subset (7 of 8 in recovery) can be solved; at least
// 3 points, not all on one line.
#include <Eigen/Core>

#include <span>

#include "components/estimation/blade_angles.hpp"

namespace rsms::estimation {

struct AttitudeFit {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  // maps p_f0 into p_f (hub frame)
  Eigen::Vector3d t_mm = Eigen::Vector3d::Zero();   // bearing deformation, hub frame, mm
  BladeAngles angles;                               // read from R per the convention, degrees
  double rms_residual_mm = 0.0;                     // sqrt(mean |R p_f0 + t - p_f|^2), mm
  // False when the input cannot determine a rotation (fewer than 3 points, collinear, or non-finite);
  // nothing else in the fit is meaningful then.
  bool valid = false;
};

// The paper's SVD method (Kabsch/Arun, [34]), its five steps:
//   1. centroids of p_f0 and p_f; 2. X_i = p_f0_i - mean, Y_i = p_f_i - mean; 3. H = sum X_i Y_i^T;
//   4. H = U Lambda V^T; 5. R = V diag(1, 1, det(V U^T)) U^T (the determinant term turns a reflection into
//   the nearest proper rotation). Then t = mean(p_f) - R mean(p_f0).
// Throws std::invalid_argument when the spans differ in length (a programming error).
AttitudeFit fit_attitude_svd(std::span<const Eigen::Vector3d> p_f0, std::span<const Eigen::Vector3d> p_f);

// The pseudoinverse method the paper compares against (its ref. [31]), as implemented here (the text of
// [31] is not available; this is our reading of "the pseudoinverse of the rotation matrix"):
//   A = Y X^+ is the least-squares linear map of the centred model points onto the centred measured points
//   (X, Y 3xn; X^+ the Moore-Penrose pseudoinverse). The target is planar, so X has rank 2 and A is blind
//   along the target normal n0; the missing column is completed as A n0 = (A u1) x (A u2) for an in-plane
//   orthonormal pair u1 x u2 = n0. The angles are read from the entries of that matrix with the convention's
//   formulas, without orthonormalising it: that is what makes the method sensitive to noise in flap (asin of
//   a raw entry) where SVD is not. R in the result is that non-orthonormal matrix; t = mean(p_f) - R mean(p_f0).
AttitudeFit fit_attitude_pseudoinverse(std::span<const Eigen::Vector3d> p_f0, std::span<const Eigen::Vector3d> p_f);

}  // namespace rsms::estimation
