// The trigger unit's reports as the acquisition's triggers (components/acquisition/reported_trigger.hpp): the
// counter unwrapped to seq_no, the host time at arrival less the link latency, the flags, lost reports filled in,
// stale reports refused, and a TG restart starting a new epoch. Time is given by hand; nothing sleeps.
#include "components/acquisition/reported_trigger.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <limits>
#include <vector>

#include "components/acquisition/trigger_report_codec.hpp"
#include "tests/support/requirement_tag.hpp"

namespace rsms::acquisition {
namespace {

using namespace std::chrono_literals;
using std::chrono::nanoseconds;

struct Collected {
  std::vector<ReportedTrigger> out;
  ReportedTriggerConverter::Sink sink() {
    return [this](const ReportedTrigger& t) { out.push_back(t); };
  }
};

TriggerReport report(std::uint32_t counter, std::uint32_t rev, std::uint8_t k, std::uint8_t flags = 0) {
  TriggerReport r;
  r.counter = counter;
  r.revolution = rev;
  r.k = k;
  r.triggers_per_rev = 7;
  r.flags = flags;
  return r;
}

TEST(ReportedTrigger, TheTgsReportsBecomeTriggersWithTheirCounterTheirArrivalLessTheLatencyAndTheirFlags) {
  RSMS_VERIFIES("LLR-ACQ-030");
  // The TG's firmware model, 293 rpm, 7/rev, a revolution whose 1/rev pulse is lost: its reports as the host gets
  // them, each arriving 2.5 ms after its trigger; the link latency configured is 2.17 ms (25 bytes at 115200).
  ReportedTriggerConfig c;
  c.psi0_deg = 10.0;
  c.link_latency = serial_frame_time(kTriggerFrameBytes, 115200);
  EXPECT_EQ(c.link_latency, 2'170'138ns);
  ReportedTriggerConverter conv(c);
  TriggerUnitConfig tc;
  tc.generator.psi0_deg = 10.0;
  TriggerUnitModel tg(tc);
  const nanoseconds period(static_cast<std::int64_t>(60.0e9 / 293.0));
  Collected got;
  std::vector<FiredTrigger> fired;
  for (int r = 0; r <= 8; ++r) {
    const nanoseconds pulse = r * period;
    while (auto f = tg.poll(pulse)) fired.push_back(*f);
    if (r != 5) tg.on_pulse(pulse);  // revolution 5's pulse is lost
  }
  for (const auto& f : fired) conv.on_report(f.report, f.trigger.time + 2500us, got.sink());
  ASSERT_EQ(got.out.size(), fired.size());
  ASSERT_GT(fired.size(), 30U);
  bool saw_lost = false;
  for (std::size_t i = 0; i < fired.size(); ++i) {
    const Trigger& t = got.out[i].trigger;
    const Trigger& truth = fired[i].trigger;
    EXPECT_EQ(t.seq_no, fired[i].report.counter) << i;
    EXPECT_EQ(t.revolution, truth.revolution) << i;
    EXPECT_EQ(t.k, truth.k) << i;
    EXPECT_NEAR(t.azimuth_deg, truth.azimuth_deg, 1e-9) << i;
    EXPECT_EQ(t.time, truth.time + 2500us - c.link_latency) << i;
    EXPECT_EQ(t.extrapolated, truth.extrapolated) << i;
    EXPECT_EQ(got.out[i].pulse_lost, (fired[i].report.flags & kTriggerFlagPulseLost) != 0) << i;
    EXPECT_FALSE(got.out[i].filled);
    saw_lost = saw_lost || got.out[i].pulse_lost;
  }
  EXPECT_TRUE(saw_lost);
  EXPECT_GT(conv.counters().extrapolated, 0U);
  EXPECT_EQ(conv.counters().pulse_lost, conv.counters().extrapolated);  // no pulse at all, not a displaced one
  EXPECT_EQ(conv.counters().triggers, fired.size());
}

TEST(ReportedTrigger, TheCounterIsUnwrappedPastTwoToThe32SoItsLowBitsStayTheCamerasFrameCounter) {
  RSMS_VERIFIES("LLR-ACQ-030");
  ReportedTriggerConverter conv(ReportedTriggerConfig{});
  Collected got;
  const std::uint32_t top = std::numeric_limits<std::uint32_t>::max();
  conv.on_report(report(top - 1, 9, 5), 1ms, got.sink());
  conv.on_report(report(top, 9, 6), 2ms, got.sink());
  conv.on_report(report(0, 10, 0), 3ms, got.sink());
  conv.on_report(report(1, 10, 1), 4ms, got.sink());
  ASSERT_EQ(got.out.size(), 4U);
  EXPECT_EQ(got.out[0].trigger.seq_no, std::uint64_t{top} - 1);
  EXPECT_EQ(got.out[2].trigger.seq_no, std::uint64_t{top} + 1);
  EXPECT_EQ(got.out[3].trigger.seq_no, std::uint64_t{top} + 2);
  EXPECT_EQ(static_cast<std::uint32_t>(got.out[3].trigger.seq_no), 1U);  // what the camera's frame counter reads
}

TEST(ReportedTrigger, LostReportsAreFilledInStaleOnesRefusedAndTimeNeverGoesBack) {
  RSMS_VERIFIES("LLR-ACQ-031");
  ReportedTriggerConverter conv(ReportedTriggerConfig{});
  Collected got;
  conv.on_report(report(100, 14, 2), 10ms, got.sink());
  conv.on_report(report(103, 14, 5), 16ms, got.sink());  // 101 and 102 lost on the link
  ASSERT_EQ(got.out.size(), 4U);
  EXPECT_TRUE(got.out[1].filled);
  EXPECT_TRUE(got.out[2].filled);
  EXPECT_EQ(got.out[1].trigger.seq_no, 101U);
  EXPECT_EQ(got.out[1].trigger.k, 3U);
  EXPECT_EQ(got.out[2].trigger.k, 4U);
  EXPECT_EQ(got.out[1].trigger.time, 12ms);
  EXPECT_EQ(got.out[2].trigger.time, 14ms);
  EXPECT_TRUE(got.out[1].trigger.extrapolated);  // no report timed it
  EXPECT_FALSE(got.out[3].filled);
  EXPECT_EQ(got.out[3].trigger.seq_no, 103U);
  // Across a revolution: (14, 6) then (15, 0) filled.
  conv.on_report(report(106, 15, 1), 20ms, got.sink());
  ASSERT_EQ(got.out.size(), 7U);
  EXPECT_EQ(got.out[4].trigger.revolution, 14U);
  EXPECT_EQ(got.out[4].trigger.k, 6U);
  EXPECT_EQ(got.out[5].trigger.revolution, 15U);
  EXPECT_EQ(got.out[5].trigger.k, 0U);
  // A repeat and an older report are refused; a report stamped earlier than the last is taken at the last's time.
  conv.on_report(report(106, 15, 1), 21ms, got.sink());
  conv.on_report(report(90, 12, 6), 22ms, got.sink());
  EXPECT_EQ(got.out.size(), 7U);
  EXPECT_EQ(conv.counters().refused_stale, 2U);
  conv.on_report(report(107, 15, 2), 19ms, got.sink());
  ASSERT_EQ(got.out.size(), 8U);
  EXPECT_EQ(got.out[7].trigger.time, 20ms);
  // Another N than configured: refused, counted.
  TriggerReport wrong_n = report(108, 15, 3);
  wrong_n.triggers_per_rev = 8;
  conv.on_report(wrong_n, 23ms, got.sink());
  EXPECT_EQ(got.out.size(), 8U);
  EXPECT_EQ(conv.counters().refused_n, 1U);
  EXPECT_EQ(conv.counters().filled, 4U);
  EXPECT_EQ(conv.counters().reports, 7U);
  EXPECT_EQ(conv.counters().triggers, 8U);
  for (std::size_t i = 1; i < got.out.size(); ++i) {
    EXPECT_EQ(got.out[i].trigger.seq_no, got.out[i - 1].trigger.seq_no + 1);
    EXPECT_GE(got.out[i].trigger.time, got.out[i - 1].trigger.time);
  }
}

TEST(ReportedTrigger, ARestartOrAJumpBeyondTheFilledGapStartsANewEpochWithContiguousRecords) {
  RSMS_VERIFIES("LLR-ACQ-031");
  ReportedTriggerConfig c;
  c.max_filled_gap = 10;
  ReportedTriggerConverter conv(c);
  Collected got;
  conv.on_report(report(500, 71, 3), 1ms, got.sink());
  conv.on_report(report(0, 0, 0, kTriggerFlagRestart), 2ms, got.sink());  // TG power cycle
  conv.on_report(report(1, 0, 1), 3ms, got.sink());
  conv.on_report(report(13, 1, 6), 4ms, got.sink());  // 11 lost: more than 10, a new epoch
  ASSERT_EQ(got.out.size(), 4U);
  EXPECT_EQ(got.out[1].trigger.seq_no, 501U);
  EXPECT_EQ(got.out[2].trigger.seq_no, 502U);
  EXPECT_EQ(got.out[3].trigger.seq_no, 503U);
  EXPECT_EQ(conv.counters().epochs, 2U);
  EXPECT_EQ(conv.counters().filled, 0U);
}

TEST(ReportedTrigger, AConfigurationOutOfBoundsIsRefusedNamingTheValueAndTheBound) {
  RSMS_VERIFIES("LLR-ACQ-030");
  ReportedTriggerConfig c;
  c.link_latency = -1ns;
  EXPECT_EQ(validate(c), "link_latency = -1 ns is outside [0, 1e9) ns");
  c = {};
  c.psi0_deg = 60.0;
  EXPECT_NE(validate(c).find("psi0_deg = 60 is outside [0, 51.4"), std::string::npos);
  c = {};
  c.max_filled_gap = 0;
  EXPECT_EQ(validate(c), "max_filled_gap = 0 is outside 1..1048576");
  EXPECT_THROW(ReportedTriggerConverter{c}, std::invalid_argument);
  EXPECT_EQ(validate(ReportedTriggerConfig{}), "");
}

}  // namespace
}  // namespace rsms::acquisition
