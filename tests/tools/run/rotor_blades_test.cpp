// The rig's rotor of B blades: each blade flies the rotor's harmonics at its own azimuth (psi + 2 pi b / B), blade 0
// out of track and lag by the options, and the options out of bounds are refused naming option, value and bound.
#include "tools/run/rotor_blades.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "components/rotor_state/multi_blade_transform.hpp"
#include "tests/support/requirement_tag.hpp"

namespace {

using rsms::simulation::blade_pose_at;
using rsms::simulation::BladeMotion;
using rsms::tools::RotorBladesOptions;

std::string refusal(const RotorBladesOptions& o) {
  try {
    rsms::tools::validate(o);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(RotorBlades, EachBladeFliesTheRotorsMotionAtItsOwnAzimuthAndBladeZeroIsOffset) {
  RSMS_VERIFIES("LLR-ROT-052");
  const BladeMotion rotor;
  for (int blades = 2; blades <= 7; ++blades) {
    RotorBladesOptions o;
    o.blades = blades;
    o.track_offset_deg = 0.3;
    o.lag_offset_deg = -0.2;
    for (int b = 0; b < blades; ++b) {
      const BladeMotion m = rsms::tools::blade_motion(rotor, b, o);
      const double delta = 2.0 * std::numbers::pi * b / blades;
      EXPECT_DOUBLE_EQ(rsms::tools::blade_azimuth_offset_rad(b, blades), delta);
      for (int i = 0; i < 36; ++i) {
        const double psi = 2.0 * std::numbers::pi * i / 36.0 - 1.0;
        const auto got = blade_pose_at(m, psi);
        const auto want = blade_pose_at(rotor, psi + delta);
        EXPECT_NEAR(got.flap_deg, want.flap_deg + (b == 0 ? 0.3 : 0.0), 1e-12) << blades << " " << b << " " << psi;
        EXPECT_NEAR(got.lag_deg, want.lag_deg + (b == 0 ? -0.2 : 0.0), 1e-12) << blades << " " << b << " " << psi;
        EXPECT_NEAR(got.pitch_deg, want.pitch_deg, 1e-12) << blades << " " << b << " " << psi;
      }
    }
  }
}

TEST(RotorBlades, TheExactTransformOfTheRigsBladesShowsTheOddBladeByOffsetOverB) {
  RSMS_VERIFIES("LLR-ROT-052");
  // Five blades: the exact transform of their flaps at one instant gives the rotor's harmonics (B = 5 resolves the
  // 1/rev and 2/rev) plus blade 0's track offset: offset / B in x_0, 2 offset / B cos(n psi) in x_nc.
  const BladeMotion rotor;
  RotorBladesOptions o;
  o.blades = 5;
  o.track_offset_deg = 0.5;
  const double psi = 0.7;
  std::array<double, 5> flap{};
  for (int b = 0; b < 5; ++b) flap[b] = blade_pose_at(rsms::tools::blade_motion(rotor, b, o), psi).flap_deg;
  const auto z = rsms::rotor_state::to_multi_blade(flap, psi);
  EXPECT_NEAR(z.collective.value_deg, rotor.flap.mean_deg + 0.5 / 5, 1e-12);
  EXPECT_NEAR(z.cyclic_cos[0].value_deg, rotor.flap.c1_deg + 2 * 0.5 / 5 * std::cos(psi), 1e-12);
  EXPECT_NEAR(z.cyclic_sin[0].value_deg, rotor.flap.s1_deg + 2 * 0.5 / 5 * std::sin(psi), 1e-12);
  EXPECT_NEAR(z.cyclic_cos[1].value_deg, rotor.flap.c2_deg + 2 * 0.5 / 5 * std::cos(2 * psi), 1e-12);
  EXPECT_NEAR(z.cyclic_sin[1].value_deg, rotor.flap.s2_deg + 2 * 0.5 / 5 * std::sin(2 * psi), 1e-12);
  // Identical blades (no offset): the harmonics exactly.
  o.track_offset_deg = 0.0;
  o.lag_offset_deg = 0.0;
  for (int b = 0; b < 5; ++b) flap[b] = blade_pose_at(rsms::tools::blade_motion(rotor, b, o), psi).flap_deg;
  const auto same = rsms::rotor_state::to_multi_blade(flap, psi);
  EXPECT_NEAR(same.collective.value_deg, rotor.flap.mean_deg, 1e-12);
  EXPECT_NEAR(same.cyclic_cos[0].value_deg, rotor.flap.c1_deg, 1e-12);
  EXPECT_NEAR(same.cyclic_sin[0].value_deg, rotor.flap.s1_deg, 1e-12);
}

TEST(RotorBlades, OptionsOutOfBoundsAreRefusedNamingOptionValueAndBound) {
  RSMS_VERIFIES("LLR-ROT-052");
  EXPECT_EQ(refusal({}), "");  // the defaults: one blade, 0.1 deg track, 0.05 deg lag
  EXPECT_EQ(refusal({8, 0.1, 0.05}), "--blades 8 is out of range (expected 1 or 2..7)");
  EXPECT_EQ(refusal({0, 0.1, 0.05}), "--blades 0 is out of range (expected 1 or 2..7)");
  EXPECT_EQ(refusal({5, 1.5, 0.05}), "--track-offset 1.5 deg is out of range (expected [-1, 1] deg)");
  EXPECT_EQ(refusal({5, 0.1, -2.5}), "--lag-offset -2.5 deg is out of range (expected [-2, 2] deg)");
  EXPECT_NE(refusal({5, std::nan(""), 0.0}), "");
  EXPECT_THROW(rsms::tools::blade_motion(BladeMotion{}, 5, {5, 0.0, 0.0}), std::invalid_argument);
  EXPECT_THROW(rsms::tools::blade_motion(BladeMotion{}, -1, {5, 0.0, 0.0}), std::invalid_argument);
}
