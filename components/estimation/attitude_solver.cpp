#include "components/estimation/attitude_solver.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>

#include <cmath>
#include <stdexcept>

namespace rsms::estimation {
namespace {

// Relative size below which a singular value (or eigenvalue of X X^T) counts as zero: the points then do not
// span that direction. Well below any real target (2x4 grid: ratio ~0.1), well above rounding (1e-16).
constexpr double kRankTolerance = 1e-9;

struct Centred {
  Eigen::Vector3d mean_f0 = Eigen::Vector3d::Zero();
  Eigen::Vector3d mean_f = Eigen::Vector3d::Zero();
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();  // sum X_i Y_i^T
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();  // sum X_i X_i^T
  bool finite = true;
};

Centred centre(std::span<const Eigen::Vector3d> p_f0, std::span<const Eigen::Vector3d> p_f, bool with_C) {
  if (p_f0.size() != p_f.size()) throw std::invalid_argument("fit_attitude: p_f0 and p_f differ in length");
  Centred c;
  const double n = static_cast<double>(p_f0.size());
  for (std::size_t i = 0; i < p_f0.size(); ++i) {
    c.mean_f0 += p_f0[i];
    c.mean_f += p_f[i];
  }
  c.mean_f0 /= n;
  c.mean_f /= n;
  for (std::size_t i = 0; i < p_f0.size(); ++i) {
    const Eigen::Vector3d X = p_f0[i] - c.mean_f0;
    const Eigen::Vector3d Y = p_f[i] - c.mean_f;
    c.H += X * Y.transpose();
    if (with_C) c.C += X * X.transpose();  // only the pseudoinverse needs it
  }
  c.finite = c.H.allFinite() && c.C.allFinite();
  return c;
}

void finish(std::span<const Eigen::Vector3d> p_f0, std::span<const Eigen::Vector3d> p_f, const Centred& c,
            AttitudeFit& fit) {
  fit.t_mm = c.mean_f - fit.R * c.mean_f0;
  double sum_sq = 0.0;
  for (std::size_t i = 0; i < p_f0.size(); ++i) sum_sq += (fit.R * p_f0[i] + fit.t_mm - p_f[i]).squaredNorm();
  fit.rms_residual_mm = std::sqrt(sum_sq / static_cast<double>(p_f0.size()));
  fit.angles = angles_from_rotation(fit.R);
  fit.valid = true;
}

}  // namespace

AttitudeFit fit_attitude_svd(std::span<const Eigen::Vector3d> p_f0, std::span<const Eigen::Vector3d> p_f) {
  AttitudeFit fit;
  if (p_f0.size() != p_f.size()) throw std::invalid_argument("fit_attitude_svd: p_f0 and p_f differ in length");
  if (p_f0.size() < 3) return fit;
  const Centred c = centre(p_f0, p_f, false);  // steps 1-3
  if (!c.finite) return fit;
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(c.H, Eigen::ComputeFullU | Eigen::ComputeFullV);  // step 4
  const Eigen::Vector3d& s = svd.singularValues();
  if (!(s(1) > kRankTolerance * s(0))) return fit;  // collinear (or coincident) points fix no rotation
  const Eigen::Matrix3d& U = svd.matrixU();
  const Eigen::Matrix3d& V = svd.matrixV();
  const double d = (V * U.transpose()).determinant() > 0.0 ? 1.0 : -1.0;
  fit.R = V * Eigen::Vector3d(1.0, 1.0, d).asDiagonal() * U.transpose();  // step 5
  finish(p_f0, p_f, c, fit);
  return fit;
}

AttitudeFit fit_attitude_pseudoinverse(std::span<const Eigen::Vector3d> p_f0, std::span<const Eigen::Vector3d> p_f) {
  AttitudeFit fit;
  if (p_f0.size() != p_f.size()) {
    throw std::invalid_argument("fit_attitude_pseudoinverse: p_f0 and p_f differ in length");
  }
  if (p_f0.size() < 3) return fit;
  const Centred c = centre(p_f0, p_f, true);
  if (!c.finite) return fit;
  // X^+ = X^T (X X^T)^+, so A = Y X^+ = H^T C^+ with C = X X^T; C^+ from its eigen-decomposition.
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(c.C);
  const Eigen::Vector3d& lambda = eig.eigenvalues();  // ascending
  const Eigen::Matrix3d& W = eig.eigenvectors();
  if (!(lambda(1) > kRankTolerance * lambda(2))) return fit;  // collinear
  const bool planar = !(lambda(0) > kRankTolerance * lambda(2));
  Eigen::Matrix3d C_pinv = Eigen::Matrix3d::Zero();
  for (int k = planar ? 1 : 0; k < 3; ++k) C_pinv += W.col(k) * W.col(k).transpose() / lambda(k);
  Eigen::Matrix3d A = c.H.transpose() * C_pinv;
  if (planar) {
    const Eigen::Vector3d u1 = W.col(1), u2 = W.col(2);
    const Eigen::Vector3d n0 = u1.cross(u2);
    A += ((A * u1).cross(A * u2) - A * n0) * n0.transpose();
  }
  fit.R = A;
  finish(p_f0, p_f, c, fit);
  return fit;
}

}  // namespace rsms::estimation
