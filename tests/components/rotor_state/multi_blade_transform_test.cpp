// The multi-blade transform: exact round trip for every blade count, known motion to known coordinates (with the
// aliasing the blade count implies), rates and sigma, and the sign conventions against the hub frame.
#include "components/rotor_state/multi_blade_transform.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "tests/support/requirement_tag.hpp"

namespace {

using namespace rsms::rotor_state;
constexpr double kPi = std::numbers::pi;

double blade_psi(int blades, int b, double psi) { return psi + 2.0 * kPi * b / blades; }

}  // namespace

TEST(MultiBladeTransform, RoundTripIsExactForTwoToSevenBlades) {
  RSMS_VERIFIES("LLR-ROT-010");
  std::mt19937_64 rng(18);
  std::uniform_real_distribution<double> angle(-20.0, 20.0);
  std::uniform_real_distribution<double> azimuth(-10.0, 10.0);
  for (int blades = kMinBlades; blades <= kMaxBlades; ++blades) {
    EXPECT_EQ(1 + 2 * cyclic_count(blades) + (has_differential(blades) ? 1 : 0), blades) << blades;
    for (int trial = 0; trial < 50; ++trial) {
      std::vector<double> x(static_cast<std::size_t>(blades));
      for (auto& v : x) v = angle(rng);
      const double psi = azimuth(rng);
      const auto z = to_multi_blade(x, psi);
      const auto back = from_multi_blade(z, psi);
      for (int b = 0; b < blades; ++b) {
        EXPECT_NEAR(back[static_cast<std::size_t>(b)], x[static_cast<std::size_t>(b)], 1e-12) << blades << " " << b;
      }
      const BladeMatrix identity = inverse_multi_blade_matrix(blades, psi) * multi_blade_matrix(blades, psi);
      EXPECT_LT((identity - BladeMatrix::Identity(blades, blades)).cwiseAbs().maxCoeff(), 1e-13) << blades;
    }
  }
  EXPECT_THROW(multi_blade_matrix(1, 0.0), std::invalid_argument);
  EXPECT_THROW(multi_blade_matrix(8, 0.0), std::invalid_argument);
}

TEST(MultiBladeTransform, IdenticalHarmonicMotionGivesItsCoefficients) {
  RSMS_VERIFIES("LLR-ROT-011");
  // Every blade follows x(psi) = 4 - 1.5 cos psi + 0.8 sin psi + 0.2 cos 2psi - 0.1 sin 2psi + 0.05 cos 3psi.
  const auto motion = [](double p) {
    return 4.0 - 1.5 * std::cos(p) + 0.8 * std::sin(p) + 0.2 * std::cos(2 * p) - 0.1 * std::sin(2 * p) +
           0.05 * std::cos(3 * p);
  };
  for (const double psi : {0.0, 0.3, 2.0, 5.9}) {
    // Seven blades resolve all three harmonics.
    {
      std::vector<double> x;
      for (int b = 0; b < 7; ++b) x.push_back(motion(blade_psi(7, b, psi)));
      const auto z = to_multi_blade(x, psi);
      EXPECT_NEAR(z.collective.value_deg, 4.0, 1e-12);
      EXPECT_NEAR(z.cyclic_cos[0].value_deg, -1.5, 1e-12);
      EXPECT_NEAR(z.cyclic_sin[0].value_deg, 0.8, 1e-12);
      EXPECT_NEAR(z.cyclic_cos[1].value_deg, 0.2, 1e-12);
      EXPECT_NEAR(z.cyclic_sin[1].value_deg, -0.1, 1e-12);
      EXPECT_NEAR(z.cyclic_cos[2].value_deg, 0.05, 1e-12);
      EXPECT_FALSE(z.has_differential);
    }
    // Five blades (AW139): x_2 holds 2/rev and aliases 3/rev (cos 3 psi_b = cos(5 psi_b - 2 psi_b) and 5 psi_b =
    // 5 psi + 2 pi b: cos 3 psi_b = cos(5 psi) cos 2 psi_b + sin(5 psi) sin 2 psi_b).
    {
      std::vector<double> x;
      for (int b = 0; b < 5; ++b) x.push_back(motion(blade_psi(5, b, psi)));
      const auto z = to_multi_blade(x, psi);
      EXPECT_NEAR(z.collective.value_deg, 4.0, 1e-12);
      EXPECT_NEAR(z.cyclic_cos[0].value_deg, -1.5, 1e-12);
      EXPECT_NEAR(z.cyclic_sin[0].value_deg, 0.8, 1e-12);
      EXPECT_NEAR(z.cyclic_cos[1].value_deg, 0.2 + 0.05 * std::cos(5 * psi), 1e-12);
      EXPECT_NEAR(z.cyclic_sin[1].value_deg, -0.1 + 0.05 * std::sin(5 * psi), 1e-12);
    }
    // Four blades: 2/rev is the differential mode, cos 2 psi_b = (-1)^b cos 2 psi (likewise sin).
    {
      std::vector<double> x;
      for (int b = 0; b < 4; ++b) x.push_back(motion(blade_psi(4, b, psi)) - 0.05 * std::cos(3 * blade_psi(4, b, psi)));
      const auto z = to_multi_blade(x, psi);
      EXPECT_NEAR(z.collective.value_deg, 4.0, 1e-12);
      EXPECT_NEAR(z.cyclic_cos[0].value_deg, -1.5, 1e-12);
      EXPECT_NEAR(z.cyclic_sin[0].value_deg, 0.8, 1e-12);
      ASSERT_TRUE(z.has_differential);
      EXPECT_NEAR(z.differential.value_deg, 0.2 * std::cos(2 * psi) - 0.1 * std::sin(2 * psi), 1e-12);
    }
  }
  // Two blades: no cyclic at all; the 1/rev is invisible to x_0 and the differential carries it.
  const double psi = 0.7;
  const std::vector<double> two{motion(psi), motion(psi + kPi)};
  const auto z2 = to_multi_blade(two, psi);
  EXPECT_NEAR(z2.collective.value_deg, 4.0 + 0.2 * std::cos(2 * psi) - 0.1 * std::sin(2 * psi), 1e-12);
  EXPECT_NEAR(z2.differential.value_deg, -1.5 * std::cos(psi) + 0.8 * std::sin(psi) + 0.05 * std::cos(3 * psi), 1e-12);
}

TEST(MultiBladeTransform, RatesAndSigmaFollowTheLinearMap) {
  RSMS_VERIFIES("LLR-ROT-012");
  // Five identical blades in steady 1/rev flapping at 30 rad/s: the fixed-frame coordinates do not move, so their
  // rates are zero although every blade flaps at up to 1.7 * 30 deg/s.
  const int blades = 5;
  const double omega = 30.0, psi = 1.1;
  BladeVector x(2 * blades);
  for (int b = 0; b < blades; ++b) {
    const double p = blade_psi(blades, b, psi);
    x(b) = 4.0 - 1.5 * std::cos(p) + 0.8 * std::sin(p);
    x(blades + b) = omega * (1.5 * std::sin(p) + 0.8 * std::cos(p));
  }
  // Independent blades, 0.1 deg and 2 deg/s 1-sigma each.
  BladeMatrix cov = BladeMatrix::Zero(2 * blades, 2 * blades);
  cov.diagonal().head(blades).setConstant(0.01);
  cov.diagonal().tail(blades).setConstant(4.0);
  const auto z = to_multi_blade(x, cov, psi, omega);
  EXPECT_NEAR(z.collective.value_deg, 4.0, 1e-12);
  EXPECT_NEAR(z.cyclic_cos[0].value_deg, -1.5, 1e-12);
  EXPECT_NEAR(z.collective.rate_deg_s, 0.0, 1e-11);
  EXPECT_NEAR(z.cyclic_cos[0].rate_deg_s, 0.0, 1e-11);
  EXPECT_NEAR(z.cyclic_sin[0].rate_deg_s, 0.0, 1e-11);
  // sigma(x_0) = 0.1 / sqrt(B); sigma(x_1c) = 0.1 sqrt(2 / B) (sum of cos^2 over B blades is B / 2).
  EXPECT_NEAR(z.collective.sigma_deg, 0.1 / std::sqrt(5.0), 1e-12);
  EXPECT_NEAR(z.cyclic_cos[0].sigma_deg, 0.1 * std::sqrt(2.0 / 5.0), 1e-12);
  EXPECT_NEAR(z.cyclic_sin[0].sigma_deg, 0.1 * std::sqrt(2.0 / 5.0), 1e-12);
  // The cyclic rate also carries the other cyclic's value noise, turned at n Omega.
  EXPECT_NEAR(z.cyclic_cos[0].rate_sigma_deg_s, std::sqrt(4.0 * 2.0 / 5.0 + omega * omega * 0.01 * 2.0 / 5.0), 1e-9);
  EXPECT_NEAR(z.collective.rate_sigma_deg_s, 2.0 / std::sqrt(5.0), 1e-12);
  // A cyclic that grows at 1 deg/s is a rate of 1 deg/s in the fixed frame.
  for (int b = 0; b < blades; ++b) {
    const double p = blade_psi(blades, b, psi);
    x(blades + b) += 1.0 * std::cos(p);
  }
  EXPECT_NEAR(to_multi_blade(x, cov, psi, omega).cyclic_cos[0].rate_deg_s, 1.0, 1e-11);
  EXPECT_THROW(to_multi_blade(x, BladeMatrix::Zero(3, 3), psi, omega), std::invalid_argument);
}

TEST(MultiBladeTransform, PositiveFirstCyclicsTiltTheTipPathPlaneAsDocumented) {
  RSMS_VERIFIES("LLR-ROT-013");
  // Blade attitude R = Rz(lag) Ry(flap) Rx(pitch) about the hub axes (X_f to the tip, Z_f towards the ground): the
  // tip at radius r is at R (r, 0, 0), its height above the hub -z = r sin(flap). With x_1c > 0 alone the tip is
  // highest at psi = 0 (over the tail); with x_1s > 0 alone at psi = 90 deg.
  const auto tip_height = [](double flap_deg) {
    const double f = flap_deg * kPi / 180.0;
    const Eigen::Matrix3d r =
        (Eigen::AngleAxisd(0.0, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(f, Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(0.0, Eigen::Vector3d::UnitX()))
            .toRotationMatrix();
    return -(r * Eigen::Vector3d(5000.0, 0.0, 0.0)).z();  // mm above the hub plane
  };
  for (const bool cosine : {true, false}) {
    MultiBladeCoordinates z;
    z.blades = 5;
    z.collective.value_deg = 4.0;
    (cosine ? z.cyclic_cos[0] : z.cyclic_sin[0]).value_deg = 1.0;
    double best_height = -1e9, best_psi_deg = -1.0;
    for (int step = 0; step < 360; ++step) {
      const double psi = step * kPi / 180.0;  // blade 0 at psi
      const double h = tip_height(from_multi_blade(z, psi)[0]);
      if (h > best_height) {
        best_height = h;
        best_psi_deg = step;
      }
    }
    EXPECT_EQ(best_psi_deg, cosine ? 0.0 : 90.0);
    EXPECT_NEAR(best_height, 5000.0 * std::sin(5.0 * kPi / 180.0), 1e-9);  // coning + tilt: 5 deg there
  }
}
