// The rotor-state stage on wire values: every BladeState of the measured blade becomes one RotorState of its
// trigger, the single-blade estimate, with the status scheme's status and reason through start-up, trimmed flight,
// a spike, a drop-out and a monocular sample.
#include "components/rotor_state/rotor_state_stage.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "components/rotor_state/rotor_state_config.hpp"
#include "tests/components/rotor_state/blade_state_stream.hpp"
#include "tests/support/requirement_tag.hpp"

namespace {

using namespace rsms::rotor_state;
using namespace rsms::rotor_state::testing;

RotorStateStage make_stage() {
  const RotorStateConfig config;
  return RotorStateStage(config.filter_parameters(), config.stage_options(5, 0));
}

}  // namespace

TEST(RotorStateStage, EveryBladeStateBecomesTheRotorStateOfItsTrigger) {
  RSMS_VERIFIES("LLR-ROT-040", "HLR-RSF-001");
  Flight flight;
  std::mt19937_64 rng(21);
  RotorStateStage stage = make_stage();
  int first_valid = -1;
  for (int j = 0; j < 7 * 30; ++j) {
    const rsms::BladeState in = blade_state_at(flight, j, rng);
    const rsms::RotorState out = stage.process(in, 1'797'000'000'000'000'000LL + j, true);
    EXPECT_EQ(out.seq_no(), in.seq_no());
    EXPECT_EQ(out.revolution(), in.revolution());
    EXPECT_EQ(out.k(), in.k());
    EXPECT_EQ(out.trigger_time_ns(), in.trigger_time_ns());
    EXPECT_EQ(out.trigger_utc_ns(), 1'797'000'000'000'000'000LL + j);
    EXPECT_TRUE(out.clock_synchronised());
    EXPECT_EQ(out.estimate(), rsms::rotor_estimate::SINGLE_BLADE_ESTIMATE);
    EXPECT_EQ(out.blade_count(), 5);
    ASSERT_EQ(out.blades().size(), 1u);
    EXPECT_TRUE(out.blades()[0].updated());
    EXPECT_EQ(out.blades()[0].coast_time_s(), 0.0);
    if (out.status() == rsms::sample_status::VALID) {
      if (first_valid < 0) first_valid = j;
      EXPECT_TRUE(out.reason().to_string().empty()) << out.reason();
      // Five blades: two cyclics, no differential.
      ASSERT_EQ(out.flap().cyclic_cos().size(), 2u);
      EXPECT_FALSE(out.flap().has_differential());
      const auto& x1c = out.flap().cyclic_cos()[0];
      EXPECT_LT(std::abs(x1c.value_deg() - (-1.5)), 4.0 * x1c.sigma_deg()) << j;
      EXPECT_LT(std::abs(out.pitch().cyclic_sin()[0].value_deg() - (-6.0)), 0.25) << j;
      EXPECT_NEAR(out.rpm(), 293.0, 0.01);
      EXPECT_NEAR(out.azimuth_deg(), in.azimuth_deg(), 1e-6);
    } else {
      // Only at the start: the filter is not converged yet and says so.
      EXPECT_EQ(first_valid, -1) << j << ": " << out.reason();
      EXPECT_EQ(out.status(), rsms::sample_status::INVALID) << j;
      EXPECT_NE(out.reason().to_string().find("sigma"), std::string::npos) << out.reason();
    }
  }
  std::printf("[ numbers ] stage: first VALID RotorState at trigger %d (%.2f rev)\n", first_valid, first_valid / 7.0);
  EXPECT_GE(first_valid, 3);
  EXPECT_LE(first_valid, 7 * 3);  // converged within three revolutions
  // A BladeState of another blade is not this stage's.
  rsms::BladeState other = blade_state_at(flight, 7 * 30, rng);
  other.blade_id(3);
  EXPECT_THROW(stage.process(other, 0, false), std::invalid_argument);
  EXPECT_THROW(RotorStateStage(RotorStateConfig().filter_parameters(), RotorStateConfig().stage_options(8, 0)),
               std::invalid_argument);
  EXPECT_THROW(RotorStateStage(RotorStateConfig().filter_parameters(), RotorStateConfig().stage_options(5, 5)),
               std::invalid_argument);
}

TEST(RotorStateStage, StatusFollowsSpikesDropOutsAndMonocularSamplesWithTheirReasons) {
  RSMS_VERIFIES("LLR-ROT-040", "HLR-RSF-002");
  Flight flight;
  std::mt19937_64 rng(23);
  RotorStateStage stage = make_stage();
  // Nothing usable yet: MISSING.
  const rsms::RotorState first = stage.process(missing(blade_state_at(flight, 0, rng)), 0, false);
  EXPECT_EQ(first.status(), rsms::sample_status::MISSING);
  EXPECT_NE(first.reason().to_string().find("no usable"), std::string::npos) << first.reason();
  int j = 1;
  for (; j < 7 * 10; ++j) stage.process(blade_state_at(flight, j, rng), 0, false);
  // A spike: RECOVERED, counted, the prediction stands in.
  rsms::BladeState spike = blade_state_at(flight, j++, rng);
  spike.flap_deg(spike.flap_deg() + 1.0);
  const rsms::RotorState recovered = stage.process(spike, 0, false);
  EXPECT_EQ(recovered.status(), rsms::sample_status::RECOVERED) << recovered.reason();
  EXPECT_EQ(recovered.gated_samples(), 1u);
  EXPECT_TRUE(recovered.blades()[0].gated());
  EXPECT_FALSE(recovered.blades()[0].updated());
  EXPECT_NE(recovered.reason().to_string().find("gated"), std::string::npos) << recovered.reason();
  EXPECT_LT(std::abs(recovered.flap().cyclic_cos()[0].value_deg() + 1.5), 0.1);
  // A monocular sample: DEGRADED, but taken.
  rsms::BladeState mono = blade_state_at(flight, j++, rng);
  mono.status(rsms::sample_status::DEGRADED);
  const rsms::RotorState degraded = stage.process(mono, 0, false);
  EXPECT_EQ(degraded.status(), rsms::sample_status::DEGRADED);
  EXPECT_TRUE(degraded.blades()[0].updated());
  EXPECT_NE(degraded.reason().to_string().find("DEGRADED"), std::string::npos) << degraded.reason();
  // A drop-out: DEGRADED while coasting (coast time reported), then INVALID once the sigma or the coast is too big,
  // then VALID again after the data come back.
  double last_coast = 0.0;
  bool went_invalid = false;
  double invalid_after_s = -1.0;
  for (int i = 0; i < 7 * 10; ++i) {
    const rsms::RotorState out = stage.process(missing(blade_state_at(flight, j++, rng)), 0, false);
    EXPECT_FALSE(out.blades()[0].updated());
    EXPECT_GT(out.blades()[0].coast_time_s(), last_coast);
    last_coast = out.blades()[0].coast_time_s();
    if (out.status() == rsms::sample_status::INVALID) {
      if (!went_invalid) invalid_after_s = last_coast;
      went_invalid = true;
    } else {
      EXPECT_FALSE(went_invalid) << "INVALID is not left while the drop-out lasts";
      EXPECT_EQ(out.status(), rsms::sample_status::DEGRADED);
      EXPECT_NE(out.reason().to_string().find("MISSING, coasting"), std::string::npos) << out.reason();
    }
  }
  std::printf("[ numbers ] stage: a drop-out makes the state INVALID after %.3f s of coasting\n", invalid_after_s);
  EXPECT_TRUE(went_invalid);
  EXPECT_LE(invalid_after_s, 1.0 + 60.0 / (293.0 * 7));  // at the first trigger past max_coast at the latest
  rsms::RotorState back;
  for (int i = 0; i < 7 * 5; ++i) back = stage.process(blade_state_at(flight, j++, rng), 0, false);
  EXPECT_EQ(back.status(), rsms::sample_status::VALID) << back.reason();
}
