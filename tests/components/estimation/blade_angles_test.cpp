// The fixed angle convention (ARCHITECTURE §1): R = Rz(lag) Ry(flap) Rx(pitch), its inverse, and the
// Jacobian the uncertainty propagation uses.
#include "components/estimation/blade_angles.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <random>

#include "tests/components/estimation/stereo_test_rig.hpp"
#include "tests/support/requirement_tag.hpp"

namespace rsms::estimation {
namespace {

TEST(BladeAngles, SingleAxisRotationsFollowTheConvention) {
  RSMS_VERIFIES("LLR-EST-009");
  // Positive flap lifts the tip: X_f (towards the tip) gains a negative Z_f component.
  const Eigen::Vector3d tip = rotation_from_angles({0.0, 10.0, 0.0}) * Eigen::Vector3d::UnitX();
  EXPECT_LT(tip.z(), 0.0);
  EXPECT_NEAR(tip.z(), -std::sin(10.0 * M_PI / 180.0), 1e-15);
  // Positive lag turns the tip from X_f towards Y_f (right hand about Z_f).
  EXPECT_GT((rotation_from_angles({10.0, 0.0, 0.0}) * Eigen::Vector3d::UnitX()).y(), 0.0);
  // Positive pitch turns Y_f towards Z_f (right hand about X_f).
  EXPECT_GT((rotation_from_angles({0.0, 0.0, 10.0}) * Eigen::Vector3d::UnitY()).z(), 0.0);
}

TEST(BladeAngles, OrderIsLagThenFlapThenPitchAboutHubAxes) {
  RSMS_VERIFIES("LLR-EST-009");
  const double lag = 0.2, flap = -0.3, pitch = 0.4;  // rad
  const Eigen::Matrix3d expected =
      (Eigen::AngleAxisd(lag, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(flap, Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  const Eigen::Matrix3d R = rotation_from_angles({lag * 180.0 / M_PI, flap * 180.0 / M_PI, pitch * 180.0 / M_PI});
  EXPECT_TRUE(R.isApprox(expected, 1e-15));
  EXPECT_NEAR(R(2, 0), std::sin(0.3), 1e-15);  // -sin(flap)
}

TEST(BladeAngles, AnglesRoundTripOverTheRange) {
  RSMS_VERIFIES("LLR-EST-009", "HLR-RNG-001");
  std::mt19937_64 rng(7);
  double worst = 0.0;
  for (int i = 0; i < 10000; ++i) {
    const BladeAngles a = testing::random_table1_angles(rng);
    const BladeAngles b = angles_from_rotation(rotation_from_angles(a));
    worst = std::max({worst, std::abs(a.lag_deg - b.lag_deg), std::abs(a.flap_deg - b.flap_deg),
                      std::abs(a.pitch_deg - b.pitch_deg)});
  }
  EXPECT_LT(worst, 1e-12);
}

TEST(BladeAngles, JacobianMatchesFiniteDifferences) {
  RSMS_VERIFIES("LLR-EST-015");
  const BladeAngles a{-8.0, 12.0, -17.0};
  const Eigen::Matrix3d R = rotation_from_angles(a);
  const Eigen::Matrix3d J = angles_jacobian_wrt_rotation_vector(a);
  constexpr double h = 1e-7;
  for (int k = 0; k < 3; ++k) {
    Eigen::Vector3d theta = Eigen::Vector3d::Zero();
    theta(k) = h;
    const Eigen::Matrix3d Rp = Eigen::AngleAxisd(h, theta.normalized()).toRotationMatrix() * R;
    const Eigen::Matrix3d Rm = Eigen::AngleAxisd(-h, theta.normalized()).toRotationMatrix() * R;
    const BladeAngles p = angles_from_rotation(Rp), m = angles_from_rotation(Rm);
    const Eigen::Vector3d numeric((p.lag_deg - m.lag_deg) / (2 * h), (p.flap_deg - m.flap_deg) / (2 * h),
                                  (p.pitch_deg - m.pitch_deg) / (2 * h));
    EXPECT_LT((numeric - J.col(k)).norm(), 1e-5 * J.norm()) << "column " << k;
  }
}

TEST(BladeAngles, NonOrthonormalInputGivesFiniteAngles) {
  RSMS_VERIFIES("LLR-EST-009");
  Eigen::Matrix3d R = rotation_from_angles({0.0, -89.9, 0.0});
  R *= 1.01;  // R(2,0) > 1
  const BladeAngles a = angles_from_rotation(R);
  EXPECT_TRUE(std::isfinite(a.flap_deg));
  EXPECT_DOUBLE_EQ(a.flap_deg, -90.0);
}

}  // namespace
}  // namespace rsms::estimation
