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

namespace {

constexpr int kMaxIterations = 20;
constexpr double kStopResidual = 1e-15;       // normalised units; ~1e-12 px
constexpr double kConvergedResidual = 1e-10;  // ~1e-7 px: good for any use downstream

// Newton's method on one pixel, one step at a time, so that undistort_pixels can advance two pixels in
// lockstep (their dependency chains, a division each step, then overlap in the processor).
struct Newton {
  Eigen::Vector2d target;
  Eigen::Vector2d xy;
  DistortedPoint d;
  double residual;
  int iterations = 0;

  Newton(const CameraIntrinsics& camera, const Eigen::Vector2d& uv)
      : target((uv.x() - camera.K(0, 2)) / camera.K(0, 0), (uv.y() - camera.K(1, 2)) / camera.K(1, 1)),
        xy(target),  // the distortion is a small perturbation of the identity
        d(distort_normalized(camera.D, xy)),
        residual((d.xy_distorted - target).lpNorm<Eigen::Infinity>()) {}

  bool running() const { return iterations < kMaxIterations && residual > kStopResidual; }

  void step(const CameraIntrinsics& camera) {
    xy -= d.jacobian.inverse() * (d.xy_distorted - target);
    d = distort_normalized(camera.D, xy);
    residual = (d.xy_distorted - target).lpNorm<Eigen::Infinity>();
    ++iterations;
  }

  NormalizedPoint result(const CameraIntrinsics& camera) const {
    NormalizedPoint out;
    out.xy = xy;
    out.converged = std::isfinite(residual) && residual <= kConvergedResidual;
    // d(xy)/d(uv) = (d(uv)/d(xy))^-1 = (d(distorted)/d(xy))^-1 * diag(1/fx, 1/fy).
    out.d_xy_d_uv = d.jacobian.inverse() * Eigen::Vector2d(1.0 / camera.K(0, 0), 1.0 / camera.K(1, 1)).asDiagonal();
    return out;
  }
};

}  // namespace

NormalizedPoint undistort_pixel(const CameraIntrinsics& camera, const Eigen::Vector2d& uv) {
  Newton n(camera, uv);
  while (n.running()) n.step(camera);
  return n.result(camera);
}

void undistort_pixels(const CameraIntrinsics& camera, std::span<const Eigen::Vector2d> uv,
                      std::span<NormalizedPoint> out) {
  std::size_t i = 0;
  for (; i + 1 < uv.size(); i += 2) {
    Newton a(camera, uv[i]), b(camera, uv[i + 1]);
    for (;;) {
      const bool ra = a.running(), rb = b.running();
      if (!ra && !rb) break;
      if (ra) a.step(camera);
      if (rb) b.step(camera);
    }
    out[i] = a.result(camera);
    out[i + 1] = b.result(camera);
  }
  if (i < uv.size()) out[i] = undistort_pixel(camera, uv[i]);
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
