// The pure parts of the monitors: the sliding window, the rate monitors with hysteresis, the bus monitor, the
// health log that counts repeated events.
#include <gtest/gtest.h>

#include <stdexcept>

#include "health/bus_monitor.hpp"
#include "health/event_log.hpp"
#include "health/rate_monitors.hpp"
#include "health/sliding_window.hpp"
#include "tests/support/requirement_tag.hpp"

using namespace std::chrono_literals;
using rsms::health::HealthLevel;

namespace {
struct Count {
  std::uint64_t n = 0;
};
}  // namespace

TEST(SlidingWindow, TheWindowsCountsAreTheCountersNowMinusTheOldestSnapshotInIt) {
  RSMS_VERIFIES("LLR-HLT-008");
  rsms::health::SlidingWindow<Count> window(1s, 10);
  const auto t0 = std::chrono::nanoseconds(5s);
  for (int i = 0; i <= 30; ++i)
    window.update(t0 + 100ms * i, Count{static_cast<std::uint64_t>(i * 10)}, i == 25 ? 7.0 : 1.0);
  // At t0 + 3 s the base is the snapshot one window old, of t0 + 2 s (value 200).
  EXPECT_EQ(window.base().n, 200u);
  EXPECT_EQ(window.span(t0 + 3s), 1s);
  EXPECT_EQ(window.max(), 7.0);
  for (int i = 31; i <= 45; ++i) window.update(t0 + 100ms * i, Count{static_cast<std::uint64_t>(i * 10)}, 1.0);
  EXPECT_EQ(window.max(), 1.0);  // the bucket of the 7 has left the window
}

TEST(RateMonitors, EachCameraMonitorHasItsThresholdsAndHysteresis) {
  RSMS_VERIFIES("LLR-HLT-008", "HLR-FLT-001");
  const rsms::health::CameraThresholds t;
  rsms::health::CameraLevels levels;
  rsms::health::CameraWindow w{1.0, 35, 35, 0, 0, true};
  EXPECT_EQ(rsms::health::assess_camera(w, t, 0.5, 1, levels).level, HealthLevel::kOk);
  // One frame missing of 35: 2.9 % missing (DEGRADED) and the frame rate 2.9 % off the trigger rate (within 5 %).
  w.frames = 34;
  w.missing = 1;
  auto a = rsms::health::assess_camera(w, t, 0.5, 1, levels);
  EXPECT_EQ(a.level, HealthLevel::kDegraded);
  EXPECT_EQ(a.reason, "2.9 % of 35 triggers without its frame");
  // Held by the hysteresis: 0.6 % is above 1 % x (1 - 0.5).
  w = {5.0, 170, 169, 1, 0, true};
  a = rsms::health::assess_camera(w, t, 0.5, 1, levels);
  EXPECT_EQ(a.level, HealthLevel::kDegraded);
  EXPECT_EQ(a.reason, "0.6 % of 170 triggers without its frame");
  w = {10.0, 300, 300, 0, 0, true};
  EXPECT_EQ(rsms::health::assess_camera(w, t, 0.5, 1, levels).level, HealthLevel::kOk);
  // Half the frames gone: FAILED by the missing share; the rate is off the trigger rate too.
  w = {1.0, 35, 17, 18, 0, true};
  a = rsms::health::assess_camera(w, t, 0.5, 1, levels);
  EXPECT_EQ(a.level, HealthLevel::kFailed);
  EXPECT_NE(a.reason.find("51.4 % of 35 triggers without its frame"), std::string::npos) << a.reason;
  // CRC rejects.
  rsms::health::CameraLevels fresh;
  w = {1.0, 35, 35, 0, 5, true};
  a = rsms::health::assess_camera(w, t, 0.0, 1, fresh);
  EXPECT_EQ(a.level, HealthLevel::kDegraded);
  EXPECT_EQ(a.reason, "12.5 % of 40 frames rejected by CRC");
  // A frame rate outside [min, max] on a full window, with the frames matching the triggers (a slow rotor).
  rsms::health::CameraLevels slow;
  w = {1.0, 8, 8, 0, 0, true};
  a = rsms::health::assess_camera(w, t, 0.0, 1, slow);
  EXPECT_EQ(a.level, HealthLevel::kDegraded);
  EXPECT_EQ(a.reason, "frame rate 8.0 Hz outside [10, 60] Hz");
  w.full = false;  // not judged on a window not yet full
  rsms::health::CameraLevels young;
  EXPECT_EQ(rsms::health::assess_camera(w, t, 0.0, 1, young).level, HealthLevel::kOk);
  // Too few triggers to judge.
  EXPECT_EQ(rsms::health::assess_camera({1.0, 0, 0, 0, 0, true}, t, 0.0, 1, young).level, HealthLevel::kOk);
}

TEST(RateMonitors, EstimationRecoveredShareAndWorstLatency) {
  RSMS_VERIFIES("LLR-HLT-008");
  const rsms::health::EstimationThresholds t;
  rsms::health::EstimationLevels levels;
  EXPECT_EQ(rsms::health::assess_estimation({35, 3, 0.5}, t, 0.5, 1, levels).level, HealthLevel::kOk);
  auto a = rsms::health::assess_estimation({35, 10, 0.5}, t, 0.5, 1, levels);
  EXPECT_EQ(a.level, HealthLevel::kDegraded);
  EXPECT_EQ(a.reason, "28.6 % of 35 samples RECOVERED (7 of 8 disks)");
  rsms::health::EstimationLevels fresh;
  a = rsms::health::assess_estimation({35, 0, 150.0}, t, 0.5, 1, fresh);
  EXPECT_EQ(a.level, HealthLevel::kFailed);
  EXPECT_EQ(a.reason, "host latency up to 150.0 ms (threshold 100 ms)");
  a = rsms::health::assess_estimation({35, 0, 60.0}, t, 0.5, 1, fresh);  // held FAILED above 50 ms
  EXPECT_EQ(a.level, HealthLevel::kFailed);
  a = rsms::health::assess_estimation({35, 0, 30.0}, t, 0.5, 1, fresh);
  EXPECT_EQ(a.level, HealthLevel::kDegraded);
}

TEST(RateMonitors, CrossedThresholdsAreRefusedNamingTheKeys) {
  RSMS_VERIFIES("LLR-HLT-008");
  rsms::health::CameraThresholds c;
  c.crc_degraded = 0.5;
  c.crc_failed = 0.2;
  try {
    rsms::health::validate(c);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(
        std::string(e.what()).find("crc_reject_degraded_fraction = 0.5 is above crc_reject_failed_fraction = 0.2"),
        std::string::npos)
        << e.what();
  }
  rsms::health::EstimationThresholds e;
  e.latency_degraded_ms = 200.0;
  EXPECT_THROW(rsms::health::validate(e), std::invalid_argument);
  rsms::health::CameraThresholds r;
  r.frame_rate_min_hz = 70.0;
  EXPECT_THROW(rsms::health::validate(r), std::invalid_argument);
}

TEST(BusMonitor, ADeadlineMissedHoldsUntilDataAndLostSamplesForTheHoldNamingTheWriter) {
  RSMS_VERIFIES("LLR-HLT-011", "HLR-FLT-001");
  rsms::health::BusMonitor bus("rsms/BladeState", 1s);
  const auto t0 = std::chrono::nanoseconds(10s);
  EXPECT_EQ(bus.assess(t0).level, HealthLevel::kOk);
  bus.deadline_missed("rsms-estimation-primary (0f12)", t0);
  bus.deadline_missed("rsms-estimation-primary (0f12)", t0 + 57ms);
  auto a = bus.assess(t0 + 60ms);
  EXPECT_EQ(a.level, HealthLevel::kDegraded);
  EXPECT_EQ(a.reason, "deadline missed on rsms/BladeState (writer rsms-estimation-primary (0f12))");
  EXPECT_EQ(bus.deadlines_missed(), 2u);
  bus.data(t0 + 100ms);
  EXPECT_EQ(bus.assess(t0 + 100ms).level, HealthLevel::kOk);
  bus.samples_lost("rsms-estimation-backup (0a01)", 3, t0 + 200ms);
  a = bus.assess(t0 + 300ms);
  EXPECT_EQ(a.level, HealthLevel::kDegraded);
  EXPECT_EQ(a.reason, "3 samples lost on rsms/BladeState (writer rsms-estimation-backup (0a01))");
  EXPECT_EQ(bus.samples_lost(), 3u);
  EXPECT_EQ(bus.assess(t0 + 1201ms).level, HealthLevel::kOk);  // past the hold
}

TEST(EventLog, RepeatedIdenticalEventsAreCountedNotRelogged) {
  RSMS_VERIFIES("LLR-HLT-010", "HLR-FLT-001");
  EXPECT_EQ(rsms::health::reason_signature("no frame for 43.5 ms (timeout 43 ms)"), "no frame for # ms (timeout # ms)");
  rsms::health::EventLog log;
  EXPECT_TRUE(log.record("acquisition/camera-L", HealthLevel::kOk, "").empty());  // OK after nothing: quiet
  auto lines = log.record("acquisition/camera-L", HealthLevel::kFailed, "no frame for 43 ms (timeout 43 ms)");
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0], "acquisition/camera-L FAILED: no frame for 43 ms (timeout 43 ms)");
  for (int i = 1; i < 12; ++i) {
    EXPECT_TRUE(log.record("acquisition/camera-L", HealthLevel::kFailed,
                           "no frame for " + std::to_string(43 + 28 * i) + " ms (timeout 43 ms)")
                    .empty());
  }
  EXPECT_EQ(log.count("acquisition/camera-L"), 12u);
  // Another source does not end it.
  EXPECT_EQ(log.record("acquisition/camera-R", HealthLevel::kOk, "").size(), 0u);
  lines = log.record("acquisition/camera-L", HealthLevel::kOk, "");
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0], "acquisition/camera-L FAILED: no frame for 351 ms (timeout 43 ms) (x12)");
  EXPECT_EQ(lines[1], "acquisition/camera-L OK");
  // A flush reports an event still going on with its count, once.
  log.record("bus rsms/BladeState", HealthLevel::kDegraded, "deadline missed");
  log.record("bus rsms/BladeState", HealthLevel::kDegraded, "deadline missed");
  lines = log.flush();
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0], "bus rsms/BladeState DEGRADED: deadline missed (x2)");
  EXPECT_TRUE(log.flush().empty());
}
