// The estimation stage on wire values: exactly one BladeState per StereoCentroids, MISSING for incomplete
// triggers, harmonics per revolution, counters that add up. Poses projected through the virtual rig.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "components/estimation/estimation_stage.hpp"
#include "simulation/centroid_projector.hpp"
#include "simulation/virtual_installation.hpp"
#include "tests/support/requirement_tag.hpp"
#include "tests/support/wire_centroids.hpp"

namespace est = rsms::estimation;
namespace sim = rsms::simulation;
namespace ss = rsms::sample_status;

namespace {

constexpr int kN = 7;

struct Rig {
  sim::VirtualInstallation installation = sim::default_virtual_installation();
  est::TargetModel target = sim::target_for(installation, est::Pattern::C);
  sim::CentroidProjector projector{installation.stereo, target};
  est::EstimationStage stage{est::SampleEstimator(installation.stereo, target), kN};

  rsms::StereoCentroids centroids(std::uint32_t rev, int k, double lag, double flap, double pitch) const {
    const auto sample = projector.project(sim::blade_rotation(lag, flap, pitch), Eigen::Vector3d(0.2, -0.1, 0.3),
                                          sim::ProjectionOptions{});
    rsms::StereoCentroids c = rsms::test::to_wire_centroids(sample);
    c.blade_id(1);
    c.seq_no(static_cast<std::uint64_t>(rev) * kN + static_cast<std::uint64_t>(k));
    c.revolution(rev);
    c.k(static_cast<std::uint16_t>(k));
    c.azimuth_deg(360.0 * k / kN);
    // 293 rpm: a revolution takes 204.78 ms, a trigger period 29.25 ms.
    c.trigger_time_ns(static_cast<std::int64_t>((rev * kN + k) * 29'254'000LL));
    c.frame_bytes_time_ns(c.trigger_time_ns() + 2'000'000);
    return c;
  }
};

double flap_at(int k) {  // 4 deg mean, beta_1c = -1.5, beta_1s = 0.8 deg
  const double psi = 2 * std::numbers::pi * k / kN;
  return 4.0 - 1.5 * std::cos(psi) + 0.8 * std::sin(psi);
}

}  // namespace

TEST(EstimationStage, CompleteSampleBecomesAValidBladeStateWithItsIdentity) {
  RSMS_VERIFIES("LLR-EST-100", "HLR-QLT-001");
  Rig rig;
  const auto out = rig.stage.process(rig.centroids(5, 2, 3.0, 8.0, -8.0),
                                     2'000'000 + 5 * kN * 29'254'000LL + 2 * 29'254'000LL + 40'000);
  const auto& s = out.state;
  EXPECT_EQ(s.status(), ss::VALID) << s.reason();
  EXPECT_EQ(s.blade_id(), 1);
  EXPECT_EQ(s.seq_no(), 5u * kN + 2u);
  EXPECT_EQ(s.revolution(), 5u);
  EXPECT_EQ(s.k(), 2);
  // Centroids travel as float (as the camera link's fixed point would): a few 1e-4 deg at most.
  EXPECT_NEAR(s.lag_deg(), 3.0, 2e-3);
  EXPECT_NEAR(s.flap_deg(), 8.0, 2e-3);
  EXPECT_NEAR(s.pitch_deg(), -8.0, 5e-3);
  EXPECT_NEAR(s.t_mm()[2], 0.3, 0.05);
  EXPECT_EQ(s.disks_used(), 8);
  EXPECT_EQ(s.dropped_disk(), ' ');
  EXPECT_GT(s.sigma_pitch_deg(), 0.0);
  EXPECT_EQ(s.host_latency_ns(), 40'000);
  EXPECT_FALSE(out.harmonics.has_value());
}

TEST(EstimationStage, IncompleteTriggerBecomesMissingWithReasonAndNoNumbers) {
  RSMS_VERIFIES("LLR-EST-100", "HLR-ACT-001");
  Rig rig;
  auto c = rig.centroids(0, 1, 0, 0, 0);
  c.complete(false);
  c.right().received(false);
  c.right().blobs().clear();
  c.reason("camera-R: no frame 12 ms after the trigger");
  const auto out = rig.stage.process(c, 0);
  EXPECT_EQ(out.state.status(), ss::MISSING);
  EXPECT_EQ(out.state.reason(), "camera-R: no frame 12 ms after the trigger");
  EXPECT_TRUE(std::isnan(out.state.flap_deg()));
  EXPECT_TRUE(std::isnan(out.state.sigma_flap_deg()));
  EXPECT_EQ(out.state.disks_used(), 0);
}

TEST(EstimationStage, RevolutionClosesWithItsHarmonicsAndTilt) {
  RSMS_VERIFIES("LLR-EST-101", "HLR-HRM-001");
  Rig rig;
  std::optional<rsms::RotorHarmonics> h;
  for (int k = 0; k < kN; ++k) {
    const auto out = rig.stage.process(rig.centroids(9, k, 1.0, flap_at(k), 5.0), 0);
    EXPECT_EQ(out.state.status(), ss::VALID);
    if (k < kN - 1) {
      EXPECT_FALSE(out.harmonics.has_value()) << k;
    }
    if (out.harmonics) h = out.harmonics;
  }
  ASSERT_TRUE(h.has_value());
  EXPECT_EQ(h->revolution(), 9u);
  EXPECT_EQ(h->blade_id(), 1);
  EXPECT_TRUE(h->determined());
  EXPECT_FALSE(h->samples_missing());
  EXPECT_EQ(h->samples_used(), kN);
  EXPECT_NEAR(h->flap().mean_deg(), 4.0, 2e-3);
  ASSERT_EQ(h->flap().cos_deg().size(), 3u);  // 7 samples: harmonics 1..3
  EXPECT_NEAR(h->flap().cos_deg()[0], -1.5, 2e-3);
  EXPECT_NEAR(h->flap().sin_deg()[0], 0.8, 2e-3);
  EXPECT_NEAR(h->tpp_longitudinal_tilt_deg(), -1.5, 2e-3);
  EXPECT_NEAR(h->tpp_lateral_tilt_deg(), 0.8, 2e-3);
  EXPECT_NEAR(h->rpm(), 60e9 / (29'254'000.0 * kN), 0.01);
  EXPECT_NEAR(h->lag().mean_deg(), 1.0, 2e-3);
}

TEST(EstimationStage, OneMissingSampleStillDeterminesTheRevolutionFlagged) {
  RSMS_VERIFIES("LLR-EST-101", "HLR-HRM-001");
  Rig rig;
  std::optional<rsms::RotorHarmonics> h;
  for (int k = 0; k < kN; ++k) {
    auto c = rig.centroids(2, k, 0.0, flap_at(k), 0.0);
    if (k == 4) c.complete(false);
    const auto out = rig.stage.process(c, 0);
    if (out.harmonics) h = out.harmonics;
  }
  ASSERT_TRUE(h.has_value());
  EXPECT_TRUE(h->determined());
  EXPECT_TRUE(h->samples_missing());
  EXPECT_EQ(h->samples_used(), kN - 1);
  EXPECT_EQ(h->flap().cos_deg().size(), 2u);  // 6 samples: harmonics 1..2
  EXPECT_NEAR(h->flap().cos_deg()[0], -1.5, 5e-3);
  EXPECT_NEAR(h->flap().sin_deg()[0], 0.8, 5e-3);
}

TEST(EstimationStage, ALaterRevolutionClosesAnUnfinishedOneAndCountersAddUp) {
  RSMS_VERIFIES("LLR-EST-101", "HLR-ACT-001");
  Rig rig;
  for (int k = 0; k < 3; ++k) EXPECT_FALSE(rig.stage.process(rig.centroids(0, k, 0, 0, 0), 0).harmonics);
  auto gap = rig.centroids(1, 0, 0, 0, 0);
  gap.complete(false);
  const auto out = rig.stage.process(gap, 0);
  ASSERT_TRUE(out.harmonics.has_value());
  EXPECT_EQ(out.harmonics->revolution(), 0u);
  EXPECT_TRUE(out.harmonics->determined());  // 3 samples determine the mean and the first harmonic
  EXPECT_TRUE(out.harmonics->samples_missing());
  EXPECT_EQ(out.harmonics->flap().cos_deg().size(), 1u);
  const auto flushed = rig.stage.flush();
  ASSERT_TRUE(flushed.has_value());
  EXPECT_EQ(flushed->revolution(), 1u);
  EXPECT_FALSE(flushed->determined());  // its only sample is MISSING
  EXPECT_TRUE(std::isnan(flushed->tpp_longitudinal_tilt_deg()));
  EXPECT_FALSE(rig.stage.flush().has_value());
  const auto& c = rig.stage.counters();
  EXPECT_EQ(c.triggers, 4u);
  EXPECT_EQ(c.triggers, c.valid + c.recovered + c.degraded + c.invalid + c.missing);
  EXPECT_EQ(c.missing, 1u);
  EXPECT_EQ(c.harmonics_published, 2u);
}
