// The DEGRADED mode in the chain (issue 7 item 5): the virtual rig's two simulated cameras on real
// pseudo-terminals, the real acquisition component reading them, and the estimation stage on every
// StereoCentroids it publishes. The right camera is unplugged for a second (its pty closed, then a new one
// behind the same path): its triggers come out DEGRADED from the left camera alone (MISSING at most for the
// triggers in flight), and stereo is back after the replug, with no restart of anything. The same for the left
// camera stalled for a second (frames made but not written).
#include <gtest/gtest.h>

#include <algorithm>
#include <boost/asio/io_context.hpp>
#include <boost/asio/steady_timer.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <numbers>
#include <vector>

#include "components/estimation/estimation_stage.hpp"
#include "simulation/rotor_model.hpp"
#include "simulation/virtual_installation.hpp"
#include "tests/support/requirement_tag.hpp"
#include "tools/run/simulated_acquisition.hpp"

namespace est = rsms::estimation;
namespace ss = rsms::sample_status;

namespace {

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace

namespace {

// Runs the chain for 4.2 s and takes camera `lost` (0 left, 1 right) away 1.2 s in for 1 s: unplugged (pty
// closed, a new one after the second) or stalled (frames made but not written), then checks the records.
void run_camera_loss(int lost, bool stall) {
  boost::asio::io_context io;
  rsms::tools::SimulatedAcquisitionOptions o;  // 293 rpm, 7 triggers per revolution, 0.05 px, pattern C
  std::unique_ptr<est::EstimationStage> stage;
  std::vector<rsms::BladeState> states;
  std::map<std::uint32_t, int> harmonics_per_revolution;
  rsms::tools::SimulatedAcquisition rig(io, o, [&](const rsms::StereoCentroids& c) {
    auto out = stage->process(c, now_ns());
    states.push_back(out.state);
    if (out.harmonics) ++harmonics_per_revolution[out.harmonics->revolution()];
  });
  const auto& installation = rig.installation();
  stage = std::make_unique<est::EstimationStage>(
      est::SampleEstimator(installation.stereo, rsms::simulation::target_for(installation, o.pattern)), 7);
  rig.start();

  using std::chrono::milliseconds;
  boost::asio::steady_timer unplug(io), stop(io);
  std::size_t before_unplug = 0;
  unplug.expires_after(milliseconds(1200));
  unplug.async_wait([&](const boost::system::error_code&) {
    before_unplug = states.size();
    if (stall) {
      rig.camera(lost).stall(true);
    } else {
      rig.camera(lost).unplug(std::chrono::seconds(1));
    }
  });
  boost::asio::steady_timer unstall(io);
  unstall.expires_after(milliseconds(2200));
  unstall.async_wait([&](const boost::system::error_code&) {
    if (stall) rig.camera(lost).stall(false);
  });
  stop.expires_after(milliseconds(4200));
  bool done = false;
  stop.async_wait([&](const boost::system::error_code&) { rig.finish([&] { done = true; }); });
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (!done && std::chrono::steady_clock::now() < deadline && io.run_one_for(std::chrono::seconds(5))) {
  }
  ASSERT_TRUE(done);

  // Every trigger exactly one record (the acquisition publishes in completion order: a trigger waiting for its
  // timeout can come after a later one); the counters add up.
  ASSERT_GT(states.size(), 120u);
  std::size_t out_of_order = 0;
  for (std::size_t i = 1; i < states.size(); ++i) {
    if (states[i].seq_no() < states[i - 1].seq_no()) {
      ++out_of_order;
    }
  }
  std::sort(states.begin(), states.end(), [](const auto& a, const auto& b) { return a.seq_no() < b.seq_no(); });
  for (std::size_t i = 1; i < states.size(); ++i) ASSERT_EQ(states[i].seq_no(), states[i - 1].seq_no() + 1);
  const auto& n = stage->counters();
  EXPECT_EQ(n.triggers, states.size());
  EXPECT_EQ(n.triggers, n.valid + n.recovered + n.degraded + n.invalid + n.missing);

  // The sequence: stereo, then the lost camera's outage (DEGRADED, MISSING only for triggers in flight), then
  // stereo again to the end. The outage is the longest run of records that are not VALID: on a loaded machine a
  // frame can also miss the assembler's timeout now and then (a lone DEGRADED or MISSING record elsewhere).
  std::size_t first_off = 0, run_length = 0;
  for (std::size_t i = 0, run = 0; i < states.size(); ++i) {
    run = states[i].status() == ss::VALID ? 0 : run + 1;
    if (run > run_length) run_length = run, first_off = i + 1 - run;
  }
  ASSERT_GT(run_length, 0u) << "no trigger left stereo";
  const std::size_t last_off = first_off + run_length - 1;
  EXPECT_GE(first_off + 3, before_unplug) << "the outage began before the camera was taken away";
  std::map<ss::SampleStatus, int> during;
  for (std::size_t i = first_off; i <= last_off; ++i) ++during[states[i].status()];
  const int degraded = during[ss::DEGRADED], missing = during[ss::MISSING];
  // Elsewhere: stereo, but for the records a loaded machine delays past the timeout.
  std::size_t valid_before = 0, valid_after = 0;
  for (std::size_t i = 0; i < first_off; ++i) valid_before += states[i].status() == ss::VALID;
  for (std::size_t i = last_off + 1; i < states.size(); ++i) valid_after += states[i].status() == ss::VALID;
  const std::size_t after = states.size() - 1 - last_off;
  std::printf("%zu records published after a later trigger's\n", out_of_order);
  std::printf(
      "%zu triggers: %zu/%zu VALID before the outage, outage %zu..%zu: %d DEGRADED, %d MISSING; %zu/%zu VALID "
      "after\n",
      states.size(), valid_before, first_off, first_off, last_off, degraded, missing, valid_after, after);
  // A second at 34.2 triggers/s, plus the acquisition's reopen period (200 ms) after a replug. Every trigger whose
  // surviving camera's frame arrived is DEGRADED; a MISSING one is a trigger in flight when the camera went away
  // or one whose surviving frame was late as well (a loaded machine): its reason names both cameras. On a quiet
  // machine there are none (docs/monocular-mode.md).
  EXPECT_GE(degraded + missing, 30);
  EXPECT_LE(degraded + missing, 50);
  EXPECT_GE(degraded, 20);
  EXPECT_EQ(degraded + missing, static_cast<int>(run_length)) << "nothing but DEGRADED or MISSING in the outage";
  const char* survivor = lost == 1 ? "left: " : "right: ";
  for (std::size_t i = first_off; i <= last_off; ++i) {
    if (states[i].status() != ss::MISSING) continue;
    EXPECT_NE(states[i].reason().to_string().find(survivor), std::string::npos)
        << "trigger " << states[i].seq_no()
        << " MISSING though the surviving camera's frame arrived: " << states[i].reason();
  }
  EXPECT_GE(valid_before, first_off * 3 / 4);
  // Stereo again without a restart, for at least the last second.
  EXPECT_GE(after, 30u);
  EXPECT_GE(valid_after, after * 3 / 4);
  EXPECT_EQ(n.invalid, 0u);

  // Each DEGRADED sample says which camera and why, is flagged with its larger sigma, and is right to 0.5 deg
  // against the rotor's truth at the trigger's azimuth (LLR-EST-086, HLR-REC-002). The VALID ones are stereo
  // samples of pattern C at 0.05 px, whose bound is 0.1 deg (LLR-EST-061; HLR-ACC-002): 0.5 deg would let a stereo
  // regression five times the accuracy budget pass.
  double sigma_valid = 0.0, sigma_degraded = 0.0;
  std::map<ss::SampleStatus, double> max_error;
  for (const auto& s : states) {
    if (s.status() != ss::VALID && s.status() != ss::DEGRADED) continue;
    const auto truth = rsms::simulation::blade_pose_at(o.motion, s.azimuth_deg() * std::numbers::pi / 180.0);
    const double bound = s.status() == ss::VALID ? 0.1 : 0.5;
    const char* status = s.status() == ss::VALID ? "VALID " : "DEGRADED ";
    EXPECT_NEAR(s.lag_deg(), truth.lag_deg, bound) << status << s.seq_no();
    EXPECT_NEAR(s.flap_deg(), truth.flap_deg, bound) << status << s.seq_no();
    EXPECT_NEAR(s.pitch_deg(), truth.pitch_deg, bound) << status << s.seq_no();
    max_error[s.status()] =
        std::max({max_error[s.status()], std::abs(s.lag_deg() - truth.lag_deg), std::abs(s.flap_deg() - truth.flap_deg),
                  std::abs(s.pitch_deg() - truth.pitch_deg)});
    if (s.status() == ss::DEGRADED) {
      if (s.seq_no() >= states[first_off].seq_no() && s.seq_no() <= states[last_off].seq_no()) {
        EXPECT_EQ(
            s.reason().to_string().rfind(lost == 1 ? "left camera only: right: " : "right camera only: left: ", 0), 0u)
            << s.reason();
      }
      sigma_degraded = std::max(sigma_degraded, s.sigma_lag_deg());
    } else {
      sigma_valid = std::max(sigma_valid, s.sigma_lag_deg());
    }
  }
  EXPECT_GT(sigma_degraded, sigma_valid);
  std::printf("max |error| over the angles: VALID %.3f deg, DEGRADED %.3f deg\n", max_error[ss::VALID],
              max_error[ss::DEGRADED]);

  // One RotorHarmonics per revolution, the outage's included (a late record does not reopen its revolution).
  for (const auto& [revolution, count] : harmonics_per_revolution) EXPECT_EQ(count, 1) << "revolution " << revolution;
  EXPECT_GE(harmonics_per_revolution.size(), 17u);
}

}  // namespace

TEST(CameraLossChain, RightCameraUnpluggedForASecondIsDegradedThenStereoAgainWithoutARestart) {
  RSMS_VERIFIES("LLR-EST-086", "HLR-FLT-001", "HLR-ACT-001", "HLR-REC-002");
  run_camera_loss(1, false);
}

TEST(CameraLossChain, LeftCameraStalledForASecondIsDegradedThenStereoAgain) {
  RSMS_VERIFIES("LLR-EST-086", "HLR-FLT-001", "HLR-ACT-001", "HLR-REC-002");
  run_camera_loss(0, true);
}
