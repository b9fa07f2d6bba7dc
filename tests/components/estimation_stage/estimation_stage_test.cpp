// The estimation stage on wire values: exactly one BladeState per StereoCentroids, MISSING for incomplete
// triggers, harmonics per revolution, counters that add up. Poses projected through the virtual rig.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "components/estimation/estimation_stage.hpp"
#include "simulation/centroid_projector.hpp"
#include "simulation/virtual_installation.hpp"
#include "tests/support/allocation_counter.hpp"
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
  c.complete(false);  // neither camera (one camera only is the DEGRADED mode, below)
  c.left().received(false);
  c.left().blobs().clear();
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

namespace {

// The trigger as the acquisition publishes it when one camera's frame did not arrive: complete = FALSE, the
// lost camera's part not received and empty, the assembler's reason.
rsms::StereoCentroids one_camera_lost(rsms::StereoCentroids c, bool right_lost) {
  c.complete(false);
  rsms::CameraCentroids& lost = right_lost ? c.right() : c.left();
  lost.received(false);
  lost.blobs().clear();
  c.reason(right_lost ? "right: no frame within the timeout" : "left: no frame within the timeout");
  return c;
}

}  // namespace

TEST(EstimationStage, OneCameraLostGivesADegradedSampleFromTheOther) {
  RSMS_VERIFIES("LLR-EST-085", "HLR-FLT-001", "HLR-QLT-001");
  Rig rig;
  for (bool right_lost : {true, false}) {
    const auto complete = rig.centroids(3, 4, -2.0, 6.0, 11.0);
    const auto stereo = rig.stage.process(complete, 0).state;
    const auto out = rig.stage.process(one_camera_lost(complete, right_lost), 0);
    const auto& s = out.state;
    ASSERT_EQ(s.status(), ss::DEGRADED) << s.reason();
    EXPECT_EQ(s.reason(), right_lost ? "left camera only: right: no frame within the timeout"
                                     : "right camera only: left: no frame within the timeout");
    EXPECT_EQ(s.seq_no(), 3u * kN + 4u);
    EXPECT_NEAR(s.lag_deg(), -2.0, 1e-3);
    EXPECT_NEAR(s.flap_deg(), 6.0, 1e-3);
    EXPECT_NEAR(s.pitch_deg(), 11.0, 1e-3);
    EXPECT_NEAR(s.t_mm()[2], 0.3, 0.05);
    EXPECT_EQ(s.disks_used(), 8);
    EXPECT_EQ(s.dropped_disk(), ' ');
    // Flagged with its larger sigma (the centroids are float on the wire; the stage assumes 0.05 px).
    EXPECT_GT(s.sigma_lag_deg(), stereo.sigma_lag_deg());
    EXPECT_GT(s.sigma_flap_deg(), stereo.sigma_flap_deg());
    EXPECT_GT(s.sigma_pitch_deg(), stereo.sigma_pitch_deg());
    EXPECT_TRUE(std::isfinite(s.residual_mm()));
  }
}

TEST(EstimationStage, OneCameraWithWrongBlobsGivesInvalidAndNoCameraGivesMissing) {
  RSMS_VERIFIES("LLR-EST-085", "HLR-ACT-001", "HLR-REC-002");
  Rig rig;
  auto c = one_camera_lost(rig.centroids(0, 1, 0, 0, 0), true);
  c.left().blobs()[2].x_px(c.left().blobs()[2].x_px() + 12.0f);
  auto out = rig.stage.process(c, 0);
  EXPECT_EQ(out.state.status(), ss::INVALID);
  EXPECT_EQ(out.state.reason().to_string().rfind("left camera only: reprojection RMS", 0), 0u) << out.state.reason();
  EXPECT_TRUE(std::isnan(out.state.flap_deg()));
  EXPECT_TRUE(std::isnan(out.state.sigma_pitch_deg()));
  // Neither camera: MISSING as before.
  auto none = rig.centroids(0, 2, 0, 0, 0);
  none.complete(false);
  none.left().received(false);
  none.right().received(false);
  none.left().blobs().clear();
  none.right().blobs().clear();
  none.reason("left: no frame within the timeout; right: no frame within the timeout");
  out = rig.stage.process(none, 0);
  EXPECT_EQ(out.state.status(), ss::MISSING);
  EXPECT_EQ(out.state.disks_used(), 0);
  EXPECT_TRUE(std::isnan(out.state.lag_deg()));
}

// A revolution with the right camera lost from k = 2 on: DEGRADED samples count and take part in the harmonics
// like VALID ones; the counters add up.
TEST(EstimationStage, DegradedSamplesEnterTheHarmonicsAndTheCountersAddUp) {
  RSMS_VERIFIES("LLR-EST-085", "LLR-EST-101", "HLR-ACT-001", "HLR-HRM-001");
  Rig rig;
  std::optional<rsms::RotorHarmonics> h;
  for (int k = 0; k < kN; ++k) {
    auto c = rig.centroids(4, k, 1.0, flap_at(k), 5.0);
    if (k >= 2 && k != 5) c = one_camera_lost(c, true);
    if (k == 5) {  // neither camera
      c.complete(false);
      c.left().received(false);
      c.right().received(false);
    }
    const auto out = rig.stage.process(c, 0);
    if (out.harmonics) h = out.harmonics;
  }
  ASSERT_TRUE(h.has_value());
  EXPECT_EQ(h->samples_used(), kN - 1);  // 2 VALID + 4 DEGRADED
  EXPECT_TRUE(h->samples_missing());
  EXPECT_NEAR(h->flap().mean_deg(), 4.0, 0.05);
  EXPECT_NEAR(h->flap().cos_deg()[0], -1.5, 0.05);
  EXPECT_NEAR(h->flap().sin_deg()[0], 0.8, 0.05);
  const auto& n = rig.stage.counters();
  EXPECT_EQ(n.triggers, 7u);
  EXPECT_EQ(n.valid, 2u);
  EXPECT_EQ(n.degraded, 4u);
  EXPECT_EQ(n.missing, 1u);
  EXPECT_EQ(n.triggers, n.valid + n.recovered + n.degraded + n.invalid + n.missing);
}

// A DEGRADED sample costs the stage no more heap allocations than a VALID one (none of its own: BladeState.reason
// is a fixed string and the monocular core allocates nothing). The stage's only allocations are its
// revolution bookkeeping (the list of usable samples, the harmonics), the same for both.
TEST(EstimationStage, DegradedSamplesAllocateNoMoreThanValidOnes) {
  RSMS_VERIFIES("LLR-EST-085", "LLR-EST-084");
  auto allocations = [](bool with_degraded) {
    Rig rig;
    const auto complete = rig.centroids(1, 0, 2.0, 3.0, -4.0);
    const auto degraded = one_camera_lost(complete, true);
    (void)rig.stage.process(complete, 0);
    (void)rig.stage.process(degraded, 0);
    const std::size_t before = rsms::test::allocation_count();
    for (int i = 0; i < 100; ++i) {
      const auto out = rig.stage.process(with_degraded && i % 2 ? degraded : complete, 0);
      EXPECT_EQ(out.state.status(), with_degraded && i % 2 ? ss::DEGRADED : ss::VALID);
    }
    return rsms::test::allocation_count() - before;
  };
  EXPECT_EQ(allocations(true), allocations(false)) << "100 samples, half of them DEGRADED, against 100 VALID";
}

// When a camera comes back, the trigger before the first complete one still waits for that camera's timeout
// and reaches the stage after it (measured in the camera-loss chain). A late record of a revolution already
// closed is counted and published, but does not open that revolution again (no second, one-sample harmonics).
TEST(EstimationStage, ALateRecordOfAClosedRevolutionDoesNotReopenIt) {
  RSMS_VERIFIES("LLR-EST-085", "LLR-EST-101", "HLR-ACT-001");
  Rig rig;
  int harmonics = 0;
  for (int k = 0; k < kN - 1; ++k)
    harmonics += rig.stage.process(rig.centroids(6, k, 0, flap_at(k), 0), 0).harmonics ? 1 : 0;
  // k = 6 complete closes revolution 6; k = 5 (DEGRADED, after its timeout) comes next.
  harmonics += rig.stage.process(rig.centroids(6, kN - 1, 0, flap_at(kN - 1), 0), 0).harmonics ? 1 : 0;
  const auto late = rig.stage.process(one_camera_lost(rig.centroids(6, kN - 2, 0, flap_at(kN - 2), 0), true), 0);
  EXPECT_EQ(late.state.status(), ss::DEGRADED);
  EXPECT_FALSE(late.harmonics.has_value());
  for (int k = 0; k < kN; ++k) {
    const auto out = rig.stage.process(rig.centroids(7, k, 0, flap_at(k), 0), 0);
    if (out.harmonics) {
      ++harmonics;
      EXPECT_EQ(out.harmonics->revolution(), 7u);
      EXPECT_EQ(out.harmonics->samples_used(), kN);
    }
  }
  EXPECT_EQ(harmonics, 2);
  EXPECT_FALSE(rig.stage.flush().has_value());
  EXPECT_EQ(rig.stage.counters().triggers, 2u * kN + 1u);
  // A restarted acquisition (sequence numbers from 0 again) is a new run, not a late record.
  Rig restarted;
  for (int k = 0; k < kN; ++k) (void)restarted.stage.process(restarted.centroids(40, k, 0, 0, 0), 0);
  const auto again = restarted.stage.process(restarted.centroids(0, 0, 0, 0, 0), 0);
  EXPECT_FALSE(again.harmonics.has_value());
  const auto flushed = restarted.stage.flush();
  ASSERT_TRUE(flushed.has_value());
  EXPECT_EQ(flushed->revolution(), 0u);
}
