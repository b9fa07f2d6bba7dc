#pragma once
// The pinhole + OpenCV 5-term distortion model (k1 k2 p1 p2 k3) of one camera, both ways: projecting a
// point in the camera frame to a distorted pixel, and undistorting a pixel to normalised image coordinates.
// Pixels: origin at the centre of the top-left pixel, u right, v down (OpenCV). Camera frame (OpenCV): z
// along the optical axis, x right, y down, mm. Normalised coordinates: (x/z, y/z) of the undistorted ray.
// The camera matrix is fx, fy, cx, cy without skew (the calibration loader enforces this), as in
// cv::projectPoints.
#include <Eigen/Core>

#include <span>

#include "components/estimation/stereo_model.hpp"

namespace rsms::estimation {

using DistortionCoefficients = Eigen::Matrix<double, 5, 1>;

// Applies the distortion to undistorted normalised coordinates; also returns d(distorted)/d(undistorted).
struct DistortedPoint {
  Eigen::Vector2d xy_distorted;
  Eigen::Matrix2d jacobian;
};
DistortedPoint distort_normalized(const DistortionCoefficients& D, const Eigen::Vector2d& xy);

// A distorted pixel undistorted to normalised coordinates, with d(xy)/d(uv) (1/px) for error propagation.
// converged is false when Newton's method did not reach 1e-10 in normalised units (the pixel lies where the
// distortion model folds over); xy is then the last iterate and must not be used.
struct NormalizedPoint {
  Eigen::Vector2d xy;
  Eigen::Matrix2d d_xy_d_uv;
  bool converged = false;
};
// Why Newton and not OpenCV's fixed-point loop: it converges quadratically (3-4 iterations to machine
// precision over the whole image) where the fixed point needs dozens near the corners, and it yields the
// Jacobian the uncertainty propagation needs at no extra cost.
NormalizedPoint undistort_pixel(const CameraIntrinsics& camera, const Eigen::Vector2d& uv);

// undistort_pixel of each uv[i] into out[i] (out at least as long as uv), bit for bit; two pixels at a time,
// so that their Newton iterations overlap (an estimate undistorts sixteen).
void undistort_pixels(const CameraIntrinsics& camera, std::span<const Eigen::Vector2d> uv,
                      std::span<NormalizedPoint> out);

// Projects p_cam (mm, camera frame, z > 0) to a distorted pixel; also d(uv)/d(p_cam) (px/mm).
struct ProjectedPoint {
  Eigen::Vector2d uv;
  Eigen::Matrix<double, 2, 3> d_uv_d_p;
};
ProjectedPoint project_to_pixel(const CameraIntrinsics& camera, const Eigen::Vector3d& p_cam);

}  // namespace rsms::estimation
