#include "components/estimation/lens_model.hpp"

#include <Eigen/LU>

#include <cmath>

namespace rsms::estimation {

DistortedPoint distort_normalized(const DistortionCoefficients& D, const Eigen::Vector2d& xy) {
  const double k1 = D(0), k2 = D(1), p1 = D(2), p2 = D(3), k3 = D(4);
  const double x = xy.x(), y = xy.y();
  const double r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (k1 + r2 * (k2 + r2 * k3));
  // g = d(radial)/d(r2); d(radial)/dx = 2 x g.
  const double g = k1 + r2 * (2.0 * k2 + 3.0 * k3 * r2);
  DistortedPoint out;
  out.xy_distorted.x() = x * radial + 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x);
  out.xy_distorted.y() = y * radial + p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y;
  const double cross = 2.0 * x * y * g + 2.0 * p1 * x + 2.0 * p2 * y;
  out.jacobian << radial + 2.0 * x * x * g + 2.0 * p1 * y + 6.0 * p2 * x, cross,  //
      cross, radial + 2.0 * y * y * g + 6.0 * p1 * y + 2.0 * p2 * x;
  return out;
}

NormalizedPoint undistort_pixel(const CameraIntrinsics& camera, const Eigen::Vector2d& uv) {
  constexpr int kMaxIterations = 20;
  constexpr double kStopResidual = 1e-15;       // normalised units; ~1e-12 px
  constexpr double kConvergedResidual = 1e-10;  // ~1e-7 px: good for any use downstream
  const double fx = camera.K(0, 0), fy = camera.K(1, 1);
  const Eigen::Vector2d target((uv.x() - camera.K(0, 2)) / fx, (uv.y() - camera.K(1, 2)) / fy);
  NormalizedPoint out;
  Eigen::Vector2d xy = target;  // the distortion is a small perturbation of the identity
  DistortedPoint d = distort_normalized(camera.D, xy);
  double residual = (d.xy_distorted - target).lpNorm<Eigen::Infinity>();
  for (int i = 0; i < kMaxIterations && residual > kStopResidual; ++i) {
    xy -= d.jacobian.inverse() * (d.xy_distorted - target);
    d = distort_normalized(camera.D, xy);
    residual = (d.xy_distorted - target).lpNorm<Eigen::Infinity>();
  }
  out.xy = xy;
  out.converged = std::isfinite(residual) && residual <= kConvergedResidual;
  // d(xy)/d(uv) = (d(uv)/d(xy))^-1 = (d(distorted)/d(xy))^-1 * diag(1/fx, 1/fy).
  out.d_xy_d_uv = d.jacobian.inverse() * Eigen::Vector2d(1.0 / fx, 1.0 / fy).asDiagonal();
  return out;
}

ProjectedPoint project_to_pixel(const CameraIntrinsics& camera, const Eigen::Vector3d& p_cam) {
  const double iz = 1.0 / p_cam.z();
  const Eigen::Vector2d xy(p_cam.x() * iz, p_cam.y() * iz);
  const DistortedPoint d = distort_normalized(camera.D, xy);
  const Eigen::Vector2d f(camera.K(0, 0), camera.K(1, 1));
  ProjectedPoint out;
  out.uv = f.cwiseProduct(d.xy_distorted) + Eigen::Vector2d(camera.K(0, 2), camera.K(1, 2));
  Eigen::Matrix<double, 2, 3> d_xy_d_p;
  d_xy_d_p << iz, 0.0, -xy.x() * iz,  //
      0.0, iz, -xy.y() * iz;
  out.d_uv_d_p = f.asDiagonal() * d.jacobian * d_xy_d_p;
  return out;
}

}  // namespace rsms::estimation
