// The virtual rotor: the azimuth is the exact integral of the speed profile, pulses fall at whole turns,
// and the trimmed-flight motion is the harmonic series it claims to be.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "simulation/rotor_model.hpp"
#include "tests/support/requirement_tag.hpp"

using namespace std::chrono_literals;
using rsms::simulation::RotorSpeedProfile;

namespace {
constexpr double kTwoPi = 2 * std::numbers::pi;
}

TEST(RotorModel, ConstantSpeedGivesPulsesEveryPeriod) {
  RSMS_VERIFIES("LLR-SIM-010");
  const RotorSpeedProfile rotor(293.0);
  const auto pulses = rotor.pulses_between(0ns, 10s);
  ASSERT_EQ(pulses.size(), 48u);  // 293 rpm for 10 s: 48.8 turns
  const double period_ns = 60e9 / 293.0;
  for (std::size_t i = 0; i < pulses.size(); ++i) {
    EXPECT_NEAR(static_cast<double>(pulses[i].count()), period_ns * static_cast<double>(i + 1), 1.0);
  }
  EXPECT_NEAR(rotor.azimuth_rad(std::chrono::nanoseconds(static_cast<long long>(period_ns / 4))), kTwoPi / 4, 1e-8);
}

TEST(RotorModel, RampAndStepIntegrateExactly) {
  RSMS_VERIFIES("LLR-SIM-010");
  // 1 % per second ramp from 293 rpm for 20 s, then a step to 110 % of the end speed.
  RotorSpeedProfile rotor(293.0);
  rotor.then(10s, 293.0).then(30s, 293.0 * 1.2).then(30s + 1ns, 293.0 * 1.2 * 1.1);
  EXPECT_NEAR(rotor.rpm_at(20s), 293.0 * 1.1, 1e-9);
  EXPECT_NEAR(rotor.rpm_at(40s), 293.0 * 1.32, 1e-9);
  // Azimuth at 30 s: 10 s at 293 rpm, then a linear ramp: mean speed over the ramp.
  const double w0 = 293.0 * kTwoPi / 60, w1 = 1.2 * w0;
  EXPECT_NEAR(rotor.azimuth_rad(30s), 10 * w0 + 20 * 0.5 * (w0 + w1), 1e-6);
  // time_at_azimuth inverts azimuth_rad everywhere, ramp included.
  for (const auto t : {3s, 15s, 29s, 31s, 50s}) {
    const auto back = rotor.time_at_azimuth(rotor.azimuth_rad(t));
    EXPECT_NEAR(static_cast<double>(back.count()), static_cast<double>(std::chrono::nanoseconds(t).count()), 2.0);
  }
  // Every pulse is at a whole turn.
  for (const auto p : rotor.pulses_between(0s, 60s)) {
    const double turns = rotor.azimuth_rad(p) / kTwoPi;
    EXPECT_NEAR(turns, std::round(turns), 1e-7);
  }
}

TEST(RotorModel, TrimmedMotionIsItsHarmonicSeriesInsideTheRange) {
  RSMS_VERIFIES("LLR-SIM-010");
  const rsms::simulation::BladeMotion motion;
  const auto at0 = rsms::simulation::blade_pose_at(motion, 0.0);
  EXPECT_NEAR(at0.flap_deg, motion.flap.mean_deg + motion.flap.c1_deg + motion.flap.c2_deg, 1e-12);
  const auto at90 = rsms::simulation::blade_pose_at(motion, std::numbers::pi / 2);
  EXPECT_NEAR(at90.pitch_deg, motion.pitch.mean_deg + motion.pitch.s1_deg - motion.pitch.c2_deg, 1e-12);
  for (int i = 0; i < 360; ++i) {  // paper Table 1 range
    const auto p = rsms::simulation::blade_pose_at(motion, kTwoPi * i / 360.0);
    EXPECT_GE(p.lag_deg, -13.5);
    EXPECT_LE(p.lag_deg, 10.3);
    EXPECT_GE(p.flap_deg, -6.0);
    EXPECT_LE(p.flap_deg, 18.0);
    EXPECT_GE(p.pitch_deg, -22.0);
    EXPECT_LE(p.pitch_deg, 20.0);
  }
}

TEST(RotorModel, NonPositiveSpeedIsRefused) {
  RSMS_VERIFIES("LLR-SIM-010");
  EXPECT_THROW(RotorSpeedProfile(0.0), std::invalid_argument);
  RotorSpeedProfile rotor(293.0);
  EXPECT_THROW(rotor.then(1s, -5.0), std::invalid_argument);
  rotor.then(2s, 300.0);
  EXPECT_THROW(rotor.then(1s, 300.0), std::invalid_argument);
}
