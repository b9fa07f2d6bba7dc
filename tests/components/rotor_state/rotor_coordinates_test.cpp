// The rotor's coordinates from the filters: the exact B-blade transform of B blades' predictions, the single-blade
// estimate under the identical-blades assumption, where they agree (identical blades) and where they do not.
#include "components/rotor_state/rotor_coordinates.hpp"

#include <gtest/gtest.h>

#include <numbers>
#include <vector>

#include "components/rotor_state/rotor_state_config.hpp"
#include "tests/components/rotor_state/blade_stream.hpp"
#include "tests/support/requirement_tag.hpp"

namespace {

using namespace rsms::rotor_state;
using namespace rsms::rotor_state::testing;

// Blade b's sample at trigger j: the trigger's azimuth is blade 0's; blade b is 2 pi b / B ahead of it.
BladeSample blade_sample(const Flight& f, int j, int b, int blades, double flap_offset_deg, std::mt19937_64& rng) {
  BladeSample s = sample_at(f, j, rng);
  const double psi_b = s.azimuth_rad + 2.0 * std::numbers::pi * b / blades;
  const double t = seconds(s.time);
  std::normal_distribution<double> unit(0.0, 1.0);
  for (int a = 0; a < kAngleCount; ++a) {
    const auto i = static_cast<std::size_t>(a);
    const double noise = f.sigma_deg[i] == 0.0 ? 0.0 : f.sigma_deg[i] * unit(rng);
    s.value_deg[i] = f.motion(a, t).at(psi_b) + noise + (a == kFlap ? flap_offset_deg : 0.0);
  }
  s.azimuth_rad = psi_b;
  return s;
}

// B blades flown for `triggers` triggers (blade 2 with a flap track offset): the exact transform of their filters and
// blade 0's single-blade estimate at the last trigger, and blade 0's azimuth there.
struct Estimates {
  RotorCoordinates exact, single;
  double psi_rad = 0.0;
};
Estimates fly_rotor(const Flight& flight, int blades, int triggers, double blade2_offset_deg, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<BladeFilter> filters(static_cast<std::size_t>(blades),
                                   BladeFilter(RotorStateConfig().filter_parameters()));
  BladeSample last;
  for (int j = 0; j < triggers; ++j) {
    for (int b = 0; b < blades; ++b) {
      const BladeSample s = blade_sample(flight, j, b, blades, b == 2 ? blade2_offset_deg : 0.0, rng);
      filters[static_cast<std::size_t>(b)].add(s);
      if (b == 0) last = s;
    }
  }
  std::vector<BladePrediction> predictions;
  for (const auto& f : filters) predictions.push_back(f.predict(last.time));
  return {multi_blade_estimate(predictions, last.azimuth_rad), single_blade_estimate(filters[0], last.time, 0, blades),
          last.azimuth_rad};
}

}  // namespace

TEST(RotorCoordinates, SingleBladeEstimateEqualsTheExactTransformOnIdenticalBlades) {
  RSMS_VERIFIES("LLR-ROT-014", "HLR-RSF-001");
  for (const int blades : {2, 4, 5, 7}) {
    Flight flight;
    flight.sigma_deg = {0.0, 0.0, 0.0};  // noise-free: both must converge to the same numbers
    const auto [exact, single, psi] = fly_rotor(flight, blades, 7 * 30, 0.0, 1);
    EXPECT_NEAR(single.psi_rad, exact.psi_rad, 1e-12);
    EXPECT_NEAR(exact.psi_rad, psi, 1e-12);
    for (int a = 0; a < kAngleCount; ++a) {
      const auto& e = exact.angles[static_cast<std::size_t>(a)];
      const auto& s = single.angles[static_cast<std::size_t>(a)];
      EXPECT_NEAR(s.collective.value_deg, e.collective.value_deg, 1e-4) << blades << " " << a;
      EXPECT_NEAR(s.collective.rate_deg_s, e.collective.rate_deg_s, 1e-2) << blades << " " << a;
      for (int n = 0; n < cyclic_count(blades); ++n) {
        EXPECT_NEAR(s.cyclic_cos[static_cast<std::size_t>(n)].value_deg,
                    e.cyclic_cos[static_cast<std::size_t>(n)].value_deg, 1e-4);
        EXPECT_NEAR(s.cyclic_sin[static_cast<std::size_t>(n)].value_deg,
                    e.cyclic_sin[static_cast<std::size_t>(n)].value_deg, 1e-4);
      }
      EXPECT_EQ(s.has_differential, blades % 2 == 0);
      if (s.has_differential) {
        EXPECT_NEAR(s.differential.value_deg, e.differential.value_deg, 1e-4);
      }
    }
    // And both are the flight's coefficients (B = 5: x_1c of flap -1.5, x_2c 0.2).
    if (blades == 5) {
      EXPECT_NEAR(single.angles[kFlap].cyclic_cos[0].value_deg, -1.5, 1e-4);
      EXPECT_NEAR(single.angles[kFlap].cyclic_cos[1].value_deg, 0.2, 1e-4);
      EXPECT_NEAR(single.angles[kPitch].cyclic_sin[0].value_deg, -6.0, 1e-4);
    }
  }
  EXPECT_THROW(single_blade_estimate(BladeFilter(RotorStateConfig().filter_parameters()), {}, 5, 5),
               std::invalid_argument);
}

TEST(RotorCoordinates, TheExactTransformSeesADissimilarBladeTheSingleBladeEstimateCannot) {
  RSMS_VERIFIES("LLR-ROT-014");
  // Blade 2 of five tracks 0.5 deg high: x_0 rises by 0.1 deg and the cyclics x_nc, x_ns carry 2/B 0.5 cos(n psi_2)
  // (and sin), exactly what the transform of that one offset gives; blade 0's estimate shows none of it.
  const int blades = 5;
  Flight flight;
  const auto [exact, single, psi] = fly_rotor(flight, blades, 7 * 60, 0.5, 2);
  const double psi_2 = psi + 2.0 * std::numbers::pi * 2 / blades;
  const auto& flap = exact.angles[kFlap];
  EXPECT_NEAR(flap.collective.value_deg, 4.0 + 0.1, 4.0 * flap.collective.sigma_deg);
  EXPECT_NEAR(flap.cyclic_cos[0].value_deg, -1.5 + 0.2 * std::cos(psi_2), 4.0 * flap.cyclic_cos[0].sigma_deg);
  EXPECT_NEAR(flap.cyclic_sin[1].value_deg, -0.1 + 0.2 * std::sin(2 * psi_2), 4.0 * flap.cyclic_sin[1].sigma_deg);
  EXPECT_NEAR(single.angles[kFlap].collective.value_deg, 4.0, 4.0 * single.angles[kFlap].collective.sigma_deg);
  EXPECT_LT(flap.collective.sigma_deg, 0.02);  // the offset is resolved, not buried in the noise
  const std::vector<BladePrediction> one(1);
  EXPECT_THROW(multi_blade_estimate(one, 0.0), std::invalid_argument);
}
