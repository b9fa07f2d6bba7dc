// The pure parts of the watchdogs: the keyed ping, the arrival watchdogs (frames, triggers), the external
// watchdog device.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <stdexcept>

#include "health/arrival_watchdog.hpp"
#include "health/external_watchdog.hpp"
#include "health/ping_watchdog.hpp"
#include "tests/support/requirement_tag.hpp"

using namespace std::chrono_literals;
using rsms::health::HealthLevel;

TEST(PingWatchdog, OnePingOutstandingJudgedByItsAgeOrItsAnswersDelay) {
  RSMS_VERIFIES("LLR-HLT-006", "HLR-FLT-001");
  rsms::health::PingWatchdog ping("acquisition", {20ms, 100ms});
  const auto t0 = std::chrono::nanoseconds(1s);
  const auto key = ping.due(t0, 10ms);
  ASSERT_TRUE(key.has_value());
  EXPECT_EQ(*key, 0u);
  EXPECT_FALSE(ping.due(t0 + 50ms, 10ms).has_value());  // one outstanding at a time
  EXPECT_EQ(ping.assess(t0 + 15ms).level, HealthLevel::kOk);
  const auto late = ping.assess(t0 + 30ms);
  EXPECT_EQ(late.level, HealthLevel::kDegraded);
  EXPECT_EQ(late.reason, "acquisition strand: ping 0 unanswered for 30 ms (warn 20 ms)");
  const auto hung = ping.assess(t0 + 101ms);
  EXPECT_EQ(hung.level, HealthLevel::kFailed);
  EXPECT_EQ(hung.reason, "acquisition strand: ping 0 unanswered for 101 ms (fatal 100 ms)");
  EXPECT_FALSE(ping.within_fatal(t0 + 101ms));
  ping.answered(0, t0 + 120ms);  // answered, late: FAILED until the next answer
  EXPECT_EQ(ping.assess(t0 + 121ms).reason, "acquisition strand: ping answered after 120 ms (fatal 100 ms)");
  EXPECT_EQ(ping.late_answers(), 1u);
  EXPECT_EQ(ping.worst_delay(), 120ms);
  const auto next = ping.due(t0 + 130ms, 10ms);
  ASSERT_TRUE(next.has_value());
  EXPECT_EQ(*next, 1u);
  ping.answered(0, t0 + 131ms);  // an old key changes nothing
  EXPECT_EQ(ping.answers(), 1u);
  ping.answered(1, t0 + 131ms);
  EXPECT_EQ(ping.assess(t0 + 132ms).level, HealthLevel::kOk);
  EXPECT_TRUE(ping.within_fatal(t0 + 132ms));
  EXPECT_FALSE(ping.due(t0 + 135ms, 10ms).has_value());  // the period since the last post
  EXPECT_TRUE(ping.due(t0 + 140ms, 10ms).has_value());
}

TEST(PingWatchdog, WarnAboveFatalOrNotPositiveIsRefusedNamingTheKeys) {
  RSMS_VERIFIES("LLR-HLT-006");
  try {
    rsms::health::validate(rsms::health::PingThresholds{200ms, 100ms}, "ping_acquisition_warn_s",
                           "ping_acquisition_fatal_s");
    FAIL() << "crossed thresholds accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "ping_acquisition_warn_s = 0.2 s is above ping_acquisition_fatal_s = 0.1 s (warn must be <= fatal)");
  }
  EXPECT_THROW(rsms::health::validate(rsms::health::PingThresholds{0ms, 100ms}, "w", "f"), std::invalid_argument);
  EXPECT_THROW(rsms::health::PingWatchdog("estimation", {300ms, 200ms}), std::invalid_argument);
  EXPECT_NO_THROW(rsms::health::validate(rsms::health::PingThresholds{100ms, 100ms}, "w", "f"));
}

TEST(ArrivalWatchdog, ACameraIsFailedOnlyWhenATriggerAfterItsLastFrameWentUnanswered) {
  RSMS_VERIFIES("LLR-HLT-007", "HLR-FLT-001");
  rsms::health::ArrivalWatchdog camera("frame", 43ms, true);
  const auto t0 = std::chrono::nanoseconds(10s);
  EXPECT_EQ(camera.assess(t0 + 1s).level, HealthLevel::kOk);  // nothing asked of it yet
  camera.demanded(t0);
  camera.arrived(t0 + 20ms);
  // The rotor stops: no trigger after the last frame, no failure however long the silence.
  EXPECT_EQ(camera.assess(t0 + 2s).level, HealthLevel::kOk);
  camera.demanded(t0 + 2s);                                              // a trigger it has to answer
  EXPECT_EQ(camera.assess(t0 + 2s + 10ms).level, HealthLevel::kFailed);  // silent since its last frame
  rsms::health::ArrivalWatchdog running("frame", 43ms, true);
  running.demanded(t0);
  running.arrived(t0 + 20ms);
  running.demanded(t0 + 28ms);                                   // the next trigger; its frame never comes
  EXPECT_EQ(running.assess(t0 + 63ms).level, HealthLevel::kOk);  // 43 ms since the last frame: not yet
  const auto failed = running.assess(t0 + 64ms);
  EXPECT_EQ(failed.level, HealthLevel::kFailed);
  EXPECT_EQ(failed.reason, "no frame for 44 ms (timeout 43 ms)");
  EXPECT_EQ(running.silent_for(t0 + 64ms), 44ms);
  running.arrived(t0 + 70ms);  // back
  EXPECT_EQ(running.assess(t0 + 71ms).level, HealthLevel::kOk);
  EXPECT_EQ(running.silent_for(t0 + 71ms), 0ms);
  rsms::health::ArrivalWatchdog never("frame", 43ms, true);
  never.demanded(t0);
  EXPECT_EQ(never.assess(t0 + 50ms).reason, "no frame for 50 ms (timeout 43 ms), none since start");
}

TEST(ArrivalWatchdog, NoTriggerForTheTimeoutIsStale) {
  RSMS_VERIFIES("LLR-HLT-007");
  rsms::health::ArrivalWatchdog trigger("trigger", 100ms, false);
  const auto t0 = std::chrono::nanoseconds(10s);
  trigger.arrived(t0);
  trigger.arrived(t0 - 5ms);  // out of order: the latest counts
  EXPECT_EQ(trigger.assess(t0 + 100ms).level, HealthLevel::kOk);
  const auto stale = trigger.assess(t0 + 150ms);
  EXPECT_EQ(stale.level, HealthLevel::kStale);
  EXPECT_EQ(stale.reason, "no trigger for 150 ms (timeout 100 ms)");
  EXPECT_EQ(trigger.arrivals(), 2u);
  EXPECT_THROW(rsms::health::ArrivalWatchdog("trigger", 0ms, false), std::invalid_argument);
}

TEST(DeviceWatchdog, EachStrokeIsOneByteAndAPathThatCannotBeOpenedIsRefusedNamingIt) {
  RSMS_VERIFIES("LLR-HLT-009");
  const auto path = std::filesystem::temp_directory_path() / ("rsms-device-watchdog-" + std::to_string(getpid()));
  std::filesystem::remove(path);
  {
    rsms::health::DeviceWatchdog device(path.string());
    EXPECT_TRUE(device.stroke());
    EXPECT_TRUE(device.stroke());
  }
  EXPECT_EQ(std::filesystem::file_size(path), 2u);
  std::filesystem::remove(path);
  try {
    rsms::health::DeviceWatchdog device("/nonexistent/dir/watchdog");
    FAIL() << "opened a path that cannot exist";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/watchdog"), std::string::npos) << e.what();
  }
}
