// The multi-blade stage: five blades' BladeStates in (each blade the rotor's motion at its own azimuth, blade 0 out of
// track), one RotorState per trigger out by the exact transform, its coordinates within their 4 sigma of the truth,
// a trigger with an absent blade still made (DEGRADED, the blade coasting), and bad input refused.
#include "components/rotor_state/multi_blade_stage.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>

#include "components/rotor_state/rotor_state_config.hpp"
#include "tests/components/rotor_state/blade_stream.hpp"
#include "tests/support/requirement_tag.hpp"

namespace rt = rsms::rotor_state::testing;
using rsms::rotor_state::kFlap;
using rsms::rotor_state::kLag;
using rsms::rotor_state::kPitch;

namespace {

constexpr int kBlades = 5;
constexpr double kTrackOffsetDeg = 0.5;  // blade 0's flap above the others'

// Blade b's BladeState at trigger j: the flight's motion at the blade's own azimuth psi + 2 pi b / B (blade 0 with the
// track offset), with the samples' own noise, as one trigger generator gives every blade at the same instant.
rsms::BladeState blade_state(const rt::Flight& f, int j, int b, std::mt19937_64& rng) {
  const int n = f.triggers_per_rev;
  const double psi = 2.0 * std::numbers::pi * j / n;  // blade 0's unwrapped azimuth at the trigger
  const double t = f.time_of_azimuth(psi);
  const double psi_b = psi + 2.0 * std::numbers::pi * b / kBlades;
  std::normal_distribution<double> noise(0.0, 1.0);
  double value[3];
  for (int a = 0; a < 3; ++a)
    value[a] = f.motion(a, t).at(psi_b) + f.sigma_deg[static_cast<std::size_t>(a)] * noise(rng) +
               (a == kFlap && b == 0 ? kTrackOffsetDeg : 0.0);
  rsms::BladeState s;
  s.blade_id(static_cast<std::uint16_t>(b));
  s.seq_no(static_cast<std::uint64_t>(j));
  s.revolution(static_cast<std::uint32_t>(j / n));
  s.k(static_cast<std::uint16_t>(j % n));
  // The blade's own azimuth, continuous with the revolution count (360 revolution + azimuth: unwrapped), so above
  // 360 deg for a blade ahead of blade 0 past the tail.
  s.azimuth_deg(360.0 * (j % n) / n + 360.0 * b / kBlades);
  s.trigger_time_ns(static_cast<std::int64_t>(std::llround(t * 1e9)));
  s.flap_deg(value[kFlap]);
  s.lag_deg(value[kLag]);
  s.pitch_deg(value[kPitch]);
  s.sigma_flap_deg(f.sigma_deg[kFlap]);
  s.sigma_lag_deg(f.sigma_deg[kLag]);
  s.sigma_pitch_deg(f.sigma_deg[kPitch]);
  s.status(rsms::sample_status::VALID);
  return s;
}

rsms::rotor_state::MultiBladeStage make_stage() {
  const rsms::rotor_state::RotorStateConfig config;
  const auto single = config.stage_options(kBlades, 0);
  return rsms::rotor_state::MultiBladeStage(config.filter_parameters(),
                                            {kBlades, single.max_coast_s, single.max_usable_sigma_deg});
}

}  // namespace

TEST(MultiBladeStage, FiveBladesGiveTheExactTransformAtEveryTriggerWithinItsOwnSigma) {
  RSMS_VERIFIES("LLR-ROT-053", "HLR-RSF-001", "HLR-RSF-003");
  const rt::Flight f;
  auto stage = make_stage();
  std::mt19937_64 rng(53);
  const int triggers = 7 * 60;  // 60 revolutions
  const int absent_trigger = 300, absent_blade = 3;
  int made = 0, beyond = 0, checked = 0, first_valid = -1;
  for (int j = 0; j < triggers; ++j) {
    for (int b = 0; b < kBlades; ++b) {
      if (j == absent_trigger && b == absent_blade) continue;  // its frame was lost: no BladeState at all
      const rsms::BladeState s = blade_state(f, j, b, rng);
      const auto out = stage.process(s, 1'800'000'000'000'000'000LL + s.trigger_time_ns(), false);
      // A trigger's state comes with its last blade, or (the absent blade's trigger) with the next trigger's first.
      const bool expected = b == kBlades - 1 ? j != absent_trigger : (b == 0 && j == absent_trigger + 1);
      ASSERT_EQ(out.has_value(), expected) << j << " " << b;
      if (!out) continue;
      const rsms::RotorState& r = *out;
      EXPECT_EQ(r.seq_no(), static_cast<std::uint64_t>(made));
      ++made;
      EXPECT_EQ(r.estimate(), rsms::rotor_estimate::MULTI_BLADE_TRANSFORM);
      EXPECT_EQ(r.blade_count(), kBlades);
      ASSERT_EQ(r.blades().size(), static_cast<std::size_t>(kBlades));
      for (int c = 0; c < kBlades; ++c) EXPECT_EQ(r.blades()[static_cast<std::size_t>(c)].blade_id(), c);
      EXPECT_NEAR(r.azimuth_deg(), 360.0 * (r.seq_no() % 7) / 7.0, 1e-9);
      if (r.seq_no() == absent_trigger) {
        EXPECT_EQ(r.status(), rsms::sample_status::DEGRADED) << r.reason();
        EXPECT_EQ(std::string(r.reason()), "blade 3 no BladeState");
        EXPECT_FALSE(r.blades()[absent_blade].updated());
        EXPECT_EQ(r.blades()[absent_blade].blade_status(), rsms::sample_status::MISSING);
        EXPECT_GT(r.blades()[absent_blade].coast_time_s(), 0.0);
        continue;
      }
      if (r.status() != rsms::sample_status::VALID) {
        EXPECT_EQ(first_valid, -1) << r.seq_no() << ": " << r.reason();  // not VALID only while converging
        EXPECT_EQ(r.status(), rsms::sample_status::INVALID);
        continue;
      }
      if (first_valid < 0) first_valid = static_cast<int>(r.seq_no());
      // The truth of the exact transform: the rotor's harmonics, plus blade 0's offset seen through the transform
      // (offset / B in x_0, 2 offset / B cos(n psi) in x_nc, sin in x_ns).
      const double psi = r.azimuth_deg() * std::numbers::pi / 180.0;
      const double t = static_cast<double>(r.trigger_time_ns()) * 1e-9;
      const struct {
        const rsms::MultiBladeCoordinates* x;
        int angle;
        double offset;
      } angles[] = {{&r.flap(), kFlap, kTrackOffsetDeg}, {&r.lag(), kLag, 0.0}, {&r.pitch(), kPitch, 0.0}};
      for (const auto& a : angles) {
        const rt::Harmonics& h = f.motion(a.angle, t);
        const double k = 2.0 * a.offset / kBlades;
        const std::pair<const rsms::Coordinate*, double> pairs[] = {
            {&a.x->collective(), h.mean + a.offset / kBlades},
            {&a.x->cyclic_cos()[0], h.c1 + k * std::cos(psi)},
            {&a.x->cyclic_sin()[0], h.s1 + k * std::sin(psi)},
            {&a.x->cyclic_cos()[1], h.c2 + k * std::cos(2 * psi)},
            {&a.x->cyclic_sin()[1], h.s2 + k * std::sin(2 * psi)}};
        for (const auto& [c, truth] : pairs) {
          ++checked;
          if (std::abs(c->value_deg() - truth) > 4.0 * c->sigma_deg()) ++beyond;
          EXPECT_LT(std::abs(c->value_deg() - truth), 0.25) << r.seq_no();
        }
      }
    }
  }
  EXPECT_EQ(made, triggers);
  // Every blade measured: one instant's five angles determine x_0, x_1c, x_1s, x_2c, x_2s (each filter's angle at its
  // own sample is that sample), so the state is VALID from the first trigger; the single-blade estimate needs the
  // harmonics of one blade's revolution first (trigger 11-12).
  EXPECT_EQ(first_valid, 0);
  EXPECT_EQ(checked, (triggers - 1) * 3 * 5);
  EXPECT_LE(beyond, checked / 1000);
  std::cout << "[ numbers ] multi-blade stage, 5 blades, 7/rev: first VALID at trigger " << first_valid << ", "
            << checked << " coordinates, beyond 4 sigma " << beyond << "\n";
}

TEST(MultiBladeStage, BadInputIsRefused) {
  RSMS_VERIFIES("LLR-ROT-053");
  const rsms::rotor_state::RotorStateConfig config;
  EXPECT_THROW(rsms::rotor_state::MultiBladeStage(config.filter_parameters(), {1, 1.0, 0.125}), std::invalid_argument);
  EXPECT_THROW(rsms::rotor_state::MultiBladeStage(config.filter_parameters(), {8, 1.0, 0.125}), std::invalid_argument);
  EXPECT_THROW(rsms::rotor_state::MultiBladeStage(config.filter_parameters(), {5, 0.0, 0.125}), std::invalid_argument);
  auto stage = make_stage();
  const rt::Flight f;
  std::mt19937_64 rng(1);
  rsms::BladeState s = blade_state(f, 0, 0, rng);
  EXPECT_FALSE(stage.process(s, 0, false).has_value());
  EXPECT_THROW(stage.process(s, 0, false), std::invalid_argument);  // blade 0 twice for trigger 0
  s.blade_id(5);
  EXPECT_THROW(stage.process(s, 0, false), std::invalid_argument);  // no blade 5 on a five-blade rotor
}
