#pragma once
// Blade lag, flap and pitch and the rotation they make (ARCHITECTURE §1, fixed):
//   R = Rz(lag) * Ry(flap) * Rx(pitch), right-hand rotations about the hub axes X_f (to the tip), Y_f, Z_f
//   (towards the ground); p_f = R * p_f0 + t. Inverse: flap = asin(-R(2,0)), lag = atan2(R(1,0), R(0,0)),
//   pitch = atan2(R(2,1), R(2,2)). Positive flap lifts the tip (towards -Z_f). Degrees at this interface.
#include <Eigen/Core>

namespace rsms::estimation {

struct BladeAngles {
  double lag_deg = 0.0;
  double flap_deg = 0.0;
  double pitch_deg = 0.0;
};

Eigen::Matrix3d rotation_from_angles(const BladeAngles& angles);

// Reads the angles per the convention; R(2,0) is clamped to [-1, 1] so that a rotation with rounding error
// (or the pseudoinverse method's non-orthonormal matrix) gives a finite flap.
BladeAngles angles_from_rotation(const Eigen::Matrix3d& R);

// d(lag, flap, pitch)/d(theta) in deg/rad, where theta is a small rotation vector applied in the hub frame,
// R' = exp([theta]x) * R. Why: the attitude uncertainty is linearised as a rotation vector; this maps its
// covariance to the three angles. Singular at flap = +/-90 deg, far outside the blade's range.
Eigen::Matrix3d angles_jacobian_wrt_rotation_vector(const BladeAngles& angles);

}  // namespace rsms::estimation
