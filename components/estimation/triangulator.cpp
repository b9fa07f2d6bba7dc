#include "components/estimation/triangulator.hpp"

#include <Eigen/LU>

#include <limits>
#include <stdexcept>

#include "components/estimation/lens_model.hpp"

namespace rsms::estimation {
namespace {

// The pair's geometry in the form the solver needs: right_T_left (left coordinates into the right camera).
struct RightFromLeft {
  Eigen::Matrix3d R;
  Eigen::Vector3d t;
};

RightFromLeft right_from_left(const StereoModel& model) {
  const Eigen::Matrix3d R_lr = model.left_T_right.linear();
  return {R_lr.transpose(), -R_lr.transpose() * model.left_T_right.translation()};
}

struct LeftPoint {
  Eigen::Vector3d p_left;
  Eigen::Matrix<double, 3, 4> d_p_d_uv;
  bool valid;
};

// Linear triangulation. With P_left = [I | 0] and P_right = [R | t], each normalised coordinate gives one
// row a_j . X = b_j (u * P.row(2) - P.row(k)); the 4x3 system is solved by least squares. Differentiating
// a_j . X - b_j = 0 by the coordinate gives a_j . dX = -depth_c du, hence dX/dn = -(A^T A)^-1 A^T diag(depth).
// nl, nr: the two pixels undistorted (undistort_pixel).
LeftPoint triangulate_linear(const RightFromLeft& rl, const NormalizedPoint& nl, const NormalizedPoint& nr) {
  Eigen::Matrix<double, 4, 3> A;
  Eigen::Vector4d b;
  A.row(0) << -1.0, 0.0, nl.xy.x();
  A.row(1) << 0.0, -1.0, nl.xy.y();
  A.row(2) = nr.xy.x() * rl.R.row(2) - rl.R.row(0);
  A.row(3) = nr.xy.y() * rl.R.row(2) - rl.R.row(1);
  b << 0.0, 0.0, rl.t.x() - nr.xy.x() * rl.t.z(), rl.t.y() - nr.xy.y() * rl.t.z();
  const Eigen::Matrix3d N_inv = (A.transpose() * A).inverse();
  LeftPoint out;
  out.p_left = N_inv * (A.transpose() * b);
  const double depth_left = out.p_left.z();
  const double depth_right = rl.R.row(2).dot(out.p_left) + rl.t.z();
  const Eigen::Matrix<double, 3, 4> d_p_d_n =
      -N_inv * A.transpose() * Eigen::Vector4d(depth_left, depth_left, depth_right, depth_right).asDiagonal();
  // Chain with the undistortion: n = (xl, yl, xr, yr) depends on (uL, vL) and (uR, vR) block-diagonally.
  out.d_p_d_uv.leftCols<2>() = d_p_d_n.leftCols<2>() * nl.d_xy_d_uv;
  out.d_p_d_uv.rightCols<2>() = d_p_d_n.rightCols<2>() * nr.d_xy_d_uv;
  out.valid = nl.converged && nr.converged && depth_left > 0.0 && depth_right > 0.0 && out.p_left.allFinite();
  return out;
}

// Gauss-Newton on the 4 pixel residuals. Why: the linear solution weights each row by depth^2 and by the
// local distortion, the pixel residual is what the centroid noise is isotropic in. A few iterations suffice
// from the linear start; the Jacobian of the converged estimate is (J^T J)^-1 J^T.
void refine(const StereoModel& model, const RightFromLeft& rl, const Eigen::Vector2d& uv_left,
            const Eigen::Vector2d& uv_right, LeftPoint& point) {
  constexpr int kMaxIterations = 10;
  constexpr double kStepMm = 1e-10;
  Eigen::Matrix<double, 4, 3> J;
  for (int i = 0; i < kMaxIterations; ++i) {
    const ProjectedPoint pl = project_to_pixel(model.left, point.p_left);
    const ProjectedPoint pr = project_to_pixel(model.right, rl.R * point.p_left + rl.t);
    Eigen::Vector4d r;
    r << pl.uv - uv_left, pr.uv - uv_right;
    J.topRows<2>() = pl.d_uv_d_p;
    J.bottomRows<2>() = pr.d_uv_d_p * rl.R;
    const Eigen::Matrix3d N_inv = (J.transpose() * J).inverse();
    const Eigen::Vector3d step = -N_inv * (J.transpose() * r);
    point.p_left += step;
    point.d_p_d_uv = N_inv * J.transpose();
    if (step.norm() < kStepMm) break;
  }
  const double depth_right = rl.R.row(2).dot(point.p_left) + rl.t.z();
  point.valid = point.valid && point.p_left.allFinite() && point.p_left.z() > 0.0 && depth_right > 0.0;
}

TriangulatedPoint triangulate_with(const StereoModel& model, const RightFromLeft& rl, const Eigen::Vector2d& uv_left,
                                   const NormalizedPoint& nl, const Eigen::Vector2d& uv_right,
                                   const NormalizedPoint& nr, TriangulationMethod method) {
  LeftPoint p = triangulate_linear(rl, nl, nr);
  if (method == TriangulationMethod::kRefined && p.valid) refine(model, rl, uv_left, uv_right, p);
  TriangulatedPoint out;
  out.valid = p.valid;
  out.p_hub = p.valid ? Eigen::Vector3d(model.hub_T_left * p.p_left)
                      : Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  out.d_p_hub_d_uv = model.hub_T_left.linear() * p.d_p_d_uv;
  return out;
}

}  // namespace

TriangulatedPoint triangulate_point(const StereoModel& model, const Eigen::Vector2d& uv_left,
                                    const Eigen::Vector2d& uv_right, TriangulationMethod method) {
  return triangulate_with(model, right_from_left(model), uv_left, undistort_pixel(model.left, uv_left), uv_right,
                          undistort_pixel(model.right, uv_right), method);
}

TriangulatedPoint triangulate_undistorted(const StereoModel& model, const Eigen::Vector2d& uv_left,
                                          const NormalizedPoint& n_left, const Eigen::Vector2d& uv_right,
                                          const NormalizedPoint& n_right, TriangulationMethod method) {
  return triangulate_with(model, right_from_left(model), uv_left, n_left, uv_right, n_right, method);
}

Eigen::Vector3d triangulate_hub(const StereoModel& model, const Eigen::Vector2d& uv_left,
                                const Eigen::Vector2d& uv_right, TriangulationMethod method) {
  return triangulate_point(model, uv_left, uv_right, method).p_hub;
}

void triangulate_hub(const StereoModel& model, std::span<const Eigen::Vector2d> uv_left,
                     std::span<const Eigen::Vector2d> uv_right, std::span<TriangulatedPoint> points,
                     TriangulationMethod method) {
  if (uv_left.size() != uv_right.size() || points.size() != uv_left.size()) {
    throw std::invalid_argument("triangulate_hub: uv_left, uv_right and points differ in length");
  }
  const RightFromLeft rl = right_from_left(model);
  for (std::size_t i = 0; i < uv_left.size(); ++i) {
    points[i] = triangulate_with(model, rl, uv_left[i], undistort_pixel(model.left, uv_left[i]), uv_right[i],
                                 undistort_pixel(model.right, uv_right[i]), method);
  }
}

}  // namespace rsms::estimation
