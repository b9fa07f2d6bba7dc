#include "components/estimation/blade_angles.hpp"

#include <Eigen/Geometry>
#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace rsms::estimation {
namespace {
constexpr double kDegPerRad = 180.0 / std::numbers::pi;
constexpr double kRadPerDeg = std::numbers::pi / 180.0;
}  // namespace

Eigen::Matrix3d rotation_from_angles(const BladeAngles& angles) {
  return (Eigen::AngleAxisd(angles.lag_deg * kRadPerDeg, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(angles.flap_deg * kRadPerDeg, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(angles.pitch_deg * kRadPerDeg, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

BladeAngles angles_from_rotation(const Eigen::Matrix3d& R) {
  BladeAngles a;
  a.flap_deg = std::asin(std::clamp(-R(2, 0), -1.0, 1.0)) * kDegPerRad;
  a.lag_deg = std::atan2(R(1, 0), R(0, 0)) * kDegPerRad;
  a.pitch_deg = std::atan2(R(2, 1), R(2, 2)) * kDegPerRad;
  return a;
}

Eigen::Matrix3d angles_jacobian_wrt_rotation_vector(const BladeAngles& angles) {
  // The hub-frame angular velocity of R = Rz(psi) Ry(beta) Rx(phi) is
  //   omega = psi' e_z + beta' Rz(psi) e_y + phi' Rz(psi) Ry(beta) e_x = E (psi', beta', phi'),
  // so d(angles) = E^-1 d(theta).
  const Eigen::Matrix3d Rz =
      Eigen::AngleAxisd(angles.lag_deg * kRadPerDeg, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Matrix3d Ry =
      Eigen::AngleAxisd(angles.flap_deg * kRadPerDeg, Eigen::Vector3d::UnitY()).toRotationMatrix();
  Eigen::Matrix3d E;
  E.col(0) = Eigen::Vector3d::UnitZ();
  E.col(1) = Rz * Eigen::Vector3d::UnitY();
  E.col(2) = Rz * Ry * Eigen::Vector3d::UnitX();
  return kDegPerRad * E.inverse();
}

}  // namespace rsms::estimation
