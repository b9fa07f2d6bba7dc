// StereoAssembler: pairing by frame counter and trigger index, MISSING records, late/duplicate/mismatched
// frames never merged, counters that add up; time injected, nothing sleeps.
#include "components/acquisition/stereo_assembler.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>
#include <vector>

#include "tests/support/requirement_tag.hpp"

namespace {

using namespace rsms::acquisition;
using namespace std::chrono_literals;
using std::chrono::nanoseconds;

constexpr nanoseconds kSpacing = 29ms;  // ~35 Hz

Trigger trigger(std::uint64_t seq, bool extrapolated = false) {
  Trigger t;
  t.seq_no = seq;
  t.revolution = static_cast<std::uint32_t>(1 + seq / 7);
  t.k = static_cast<std::uint16_t>(seq % 7);
  t.time = nanoseconds(1s) + static_cast<std::int64_t>(seq) * kSpacing;
  t.azimuth_deg = 360.0 * t.k / 7;
  t.extrapolated = extrapolated;
  return t;
}

// A frame whose first blob's x encodes (seq, camera), so a merge into the wrong sample is visible.
CameraFrame frame(std::uint64_t seq, std::uint8_t camera, std::uint32_t offset = 0) {
  CameraFrame f;
  f.camera_id = camera;
  f.frame_counter = static_cast<std::uint32_t>(seq) + offset;
  f.trigger_index = static_cast<std::uint8_t>(seq % 7);
  f.blob_count = 8;
  for (int i = 0; i < 8; ++i) f.blobs[i] = {static_cast<float>(seq % 500) + camera * 0.5F, 100.0F + i, 200.0F};
  return f;
}

struct Harness {
  std::vector<StereoSample> out;
  StereoAssembler assembler;
  explicit Harness(AssemblerConfig c = {}) : assembler(c, [this](const StereoSample& s) { out.push_back(s); }) {}
};

TEST(StereoAssembler, PairsBothFramesOfATriggerIntoOneCompleteSample) {
  RSMS_VERIFIES("LLR-ACQ-011", "LLR-ACQ-013");
  AssemblerConfig c;
  c.blade_id = 3;
  Harness h(c);
  const Trigger t = trigger(0, /*extrapolated=*/true);
  h.assembler.on_trigger(t);
  h.assembler.on_frame(frame(0, 1), t.time + 20ms);
  EXPECT_TRUE(h.out.empty());
  h.assembler.on_frame(frame(0, 0), t.time + 25ms);
  ASSERT_EQ(h.out.size(), 1u);
  const StereoSample& s = h.out[0];
  EXPECT_TRUE(s.complete);
  EXPECT_EQ(s.blade_id, 3);
  EXPECT_EQ(s.seq_no, 0u);
  EXPECT_EQ(s.revolution, t.revolution);
  EXPECT_EQ(s.k, t.k);
  EXPECT_EQ(s.triggers_per_rev, 7);
  EXPECT_EQ(s.azimuth_deg, t.azimuth_deg);
  EXPECT_EQ(s.trigger_time, t.time);
  EXPECT_TRUE(s.trigger_extrapolated);  // the flag travels with the sample
  EXPECT_TRUE(s.left.received);
  EXPECT_TRUE(s.right.received);
  EXPECT_EQ(s.left.blob_count, 8);
  EXPECT_EQ(s.right.blobs[0].x_px, 0.5F);
  EXPECT_EQ(s.left.blobs[0].x_px, 0.0F);
  EXPECT_EQ(s.frame_bytes_time, t.time + 25ms);
  EXPECT_EQ(describe_reason(s), "");
  EXPECT_EQ(h.assembler.pending(), 0u);
  EXPECT_EQ(h.assembler.counters().complete, 1u);
  EXPECT_EQ(h.assembler.counters().camera[0].accepted, 1u);
  EXPECT_EQ(h.assembler.counters().camera[1].accepted, 1u);
}

TEST(StereoAssembler, ATriggerWithoutBothFramesBecomesAMissingRecordAfterTheTimeout) {
  RSMS_VERIFIES("LLR-ACQ-011");
  Harness h;
  h.assembler.on_trigger(trigger(0));
  h.assembler.on_trigger(trigger(1));
  h.assembler.on_frame(frame(0, 0), trigger(0).time + 20ms);
  ASSERT_TRUE(h.assembler.next_deadline());
  EXPECT_EQ(*h.assembler.next_deadline(), trigger(0).time + 60ms);
  h.assembler.advance(trigger(0).time + 60ms - 1ns);
  EXPECT_TRUE(h.out.empty());
  h.assembler.advance(trigger(0).time + 60ms);
  ASSERT_EQ(h.out.size(), 1u);
  EXPECT_FALSE(h.out[0].complete);
  EXPECT_TRUE(h.out[0].left.received);
  EXPECT_FALSE(h.out[0].right.received);
  EXPECT_EQ(h.out[0].left_reason, MissingReason::kNone);
  EXPECT_EQ(h.out[0].right_reason, MissingReason::kNeverArrived);
  EXPECT_EQ(describe_reason(h.out[0]), "right: no frame within the timeout");
  h.assembler.advance(trigger(1).time + 1s);
  ASSERT_EQ(h.out.size(), 2u);
  EXPECT_EQ(describe_reason(h.out[1]), "left: no frame within the timeout; right: no frame within the timeout");
  EXPECT_EQ(h.assembler.counters().missing, 2u);
  EXPECT_EQ(h.assembler.counters().camera[0].never_arrived, 1u);
  EXPECT_EQ(h.assembler.counters().camera[1].never_arrived, 2u);
}

TEST(StereoAssembler, ALateFrameIsCountedAndNeverMergedIntoAnotherSample) {
  RSMS_VERIFIES("LLR-ACQ-012");
  Harness h;
  h.assembler.on_trigger(trigger(0));
  h.assembler.on_frame(frame(0, 0), trigger(0).time + 20ms);
  h.assembler.on_trigger(trigger(1));
  // Seq 0's right frame arrives exactly at its deadline: late. Seq 1 is open and must not take it.
  h.assembler.on_frame(frame(0, 1), trigger(0).time + 60ms);
  ASSERT_EQ(h.out.size(), 1u);
  EXPECT_FALSE(h.out[0].complete);
  EXPECT_EQ(h.assembler.counters().camera[1].late, 1u);
  h.assembler.on_frame(frame(1, 0), trigger(1).time + 20ms);
  h.assembler.on_frame(frame(1, 1), trigger(1).time + 21ms);
  ASSERT_EQ(h.out.size(), 2u);
  EXPECT_TRUE(h.out[1].complete);
  EXPECT_EQ(h.out[1].right.blobs[0].x_px, 1.5F);  // seq 1's own frame
  EXPECT_EQ(h.assembler.counters().camera[1].accepted, 1u);
}

TEST(StereoAssembler, DuplicateMismatchedUnexpectedAndUnknownFramesAreCountedAndDiscarded) {
  RSMS_VERIFIES("LLR-ACQ-012");
  Harness h;
  h.assembler.on_trigger(trigger(0));
  h.assembler.on_trigger(trigger(1));
  const nanoseconds now = trigger(1).time;
  h.assembler.on_frame(frame(0, 0), now);
  h.assembler.on_frame(frame(0, 0), now);  // duplicate while open
  CameraFrame wrong_k = frame(1, 1);
  wrong_k.trigger_index = 5;
  h.assembler.on_frame(wrong_k, now);
  h.assembler.on_frame(frame(7, 0), now);  // no trigger 7 yet
  CameraFrame stranger = frame(0, 0);
  stranger.camera_id = 2;
  h.assembler.on_frame(stranger, now);
  h.assembler.on_frame(frame(0, 1), now);  // completes seq 0
  h.assembler.on_frame(frame(0, 1), now);  // duplicate after completion
  const auto& k = h.assembler.counters();
  EXPECT_EQ(k.camera[0].duplicate, 1u);
  EXPECT_EQ(k.camera[1].duplicate, 1u);
  EXPECT_EQ(k.camera[1].mismatched, 1u);
  EXPECT_EQ(k.camera[0].unexpected, 1u);
  EXPECT_EQ(k.unknown_camera, 1u);
  ASSERT_EQ(h.out.size(), 1u);
  EXPECT_TRUE(h.out[0].complete);
  h.assembler.on_frame(frame(1, 0), now + 1ms);
  h.assembler.advance(now + 1s);
  ASSERT_EQ(h.out.size(), 2u);
  EXPECT_FALSE(h.out[1].complete);
  EXPECT_EQ(h.out[1].right_reason, MissingReason::kIndexMismatch);
}

TEST(StereoAssembler, CounterOffsetsAndWrapAroundAtTwoToThe32) {
  RSMS_VERIFIES("LLR-ACQ-011");
  AssemblerConfig c;
  c.counter_offset = {0xFFFFFFF0u, 1000u};  // the left camera wraps during the run
  Harness h(c);
  for (std::uint64_t seq = 0; seq < 40; ++seq) {
    h.assembler.on_trigger(trigger(seq));
    h.assembler.on_frame(frame(seq, 0, c.counter_offset[0]), trigger(seq).time + 20ms);
    h.assembler.on_frame(frame(seq, 1, c.counter_offset[1]), trigger(seq).time + 22ms);
  }
  ASSERT_EQ(h.out.size(), 40u);
  for (std::uint64_t seq = 0; seq < 40; ++seq) {
    EXPECT_TRUE(h.out[seq].complete) << seq;
    EXPECT_EQ(h.out[seq].left.frame_counter, static_cast<std::uint32_t>(0xFFFFFFF0u + seq));
  }
}

TEST(StereoAssembler, OverflowForcesTheOldestOutAndShutdownClosesTheRest) {
  RSMS_VERIFIES("LLR-ACQ-011");
  AssemblerConfig c;
  c.max_pending = 4;
  Harness h(c);
  for (std::uint64_t seq = 0; seq < 6; ++seq) h.assembler.on_trigger(trigger(seq));
  ASSERT_EQ(h.out.size(), 2u);
  EXPECT_EQ(h.out[0].seq_no, 0u);
  EXPECT_EQ(h.out[0].left_reason, MissingReason::kOverflow);
  EXPECT_EQ(h.assembler.counters().overflow, 2u);
  h.assembler.close_all();
  ASSERT_EQ(h.out.size(), 6u);
  EXPECT_EQ(h.out[5].right_reason, MissingReason::kShutdown);
  EXPECT_EQ(h.assembler.pending(), 0u);
}

TEST(StereoAssembler, InvalidConfigurationIsRefused) {
  RSMS_VERIFIES("LLR-ACQ-011");
  AssemblerConfig c;
  c.timeout = 0ns;
  EXPECT_NE(validate(c).find("timeout"), std::string::npos);
  EXPECT_THROW(StereoAssembler(c, {}), std::invalid_argument);
  c = {};
  c.max_pending = 0;
  EXPECT_FALSE(validate(c).empty());
}

// Seeded soak: 20,000 triggers; frames dropped, delayed (some past the timeout), duplicated, reordered.
TEST(StereoAssembler, SoakEveryTriggerYieldsExactlyOneRecordAndCountersAddUp) {
  RSMS_VERIFIES("LLR-ACQ-011", "LLR-ACQ-012");
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  struct Arrival {
    nanoseconds at;
    CameraFrame f;
  };
  const std::uint64_t n = 20000;
  std::vector<Arrival> arrivals;
  std::uint64_t expected_late[2] = {0, 0}, expected_dup[2] = {0, 0}, dropped[2] = {0, 0};
  const nanoseconds timeout = 60ms;
  for (std::uint64_t seq = 0; seq < n; ++seq) {
    for (std::uint8_t cam = 0; cam < 2; ++cam) {
      if (u(rng) < 0.01) {
        ++dropped[cam];
        continue;
      }
      // Mostly 20-40 ms after the trigger; 1 % between 60 and 100 ms (late).
      const bool late = u(rng) < 0.01;
      const auto delay = late ? nanoseconds(std::llround((60 + 40 * u(rng)) * 1e6))
                              : nanoseconds(std::llround((20 + 20 * u(rng)) * 1e6));
      arrivals.push_back({trigger(seq).time + delay, frame(seq, cam)});
      if (late) ++expected_late[cam];
      if (!late && u(rng) < 0.005) {  // a duplicate, also on time
        arrivals.push_back({trigger(seq).time + delay + 1ms, frame(seq, cam)});
        ++expected_dup[cam];
      }
    }
  }
  std::stable_sort(arrivals.begin(), arrivals.end(), [](const Arrival& a, const Arrival& b) { return a.at < b.at; });
  Harness h;
  std::size_t next_arrival = 0;
  for (std::uint64_t seq = 0; seq < n; ++seq) {
    const Trigger t = trigger(seq);
    while (next_arrival < arrivals.size() && arrivals[next_arrival].at < t.time) {
      h.assembler.on_frame(arrivals[next_arrival].f, arrivals[next_arrival].at);
      ++next_arrival;
    }
    h.assembler.advance(t.time);
    h.assembler.on_trigger(t);
  }
  for (; next_arrival < arrivals.size(); ++next_arrival)
    h.assembler.on_frame(arrivals[next_arrival].f, arrivals[next_arrival].at);
  h.assembler.advance(trigger(n).time + timeout);
  EXPECT_EQ(h.assembler.pending(), 0u);

  ASSERT_EQ(h.out.size(), n);
  std::vector<int> seen(n, 0);
  for (const StereoSample& s : h.out) {
    ++seen.at(s.seq_no);
    for (const CameraCentroids* part : {&s.left, &s.right}) {
      if (part->received) {
        EXPECT_EQ(static_cast<std::uint64_t>(part->blobs[0].x_px), s.seq_no % 500);  // its own frame
      }
    }
  }
  EXPECT_TRUE(std::all_of(seen.begin(), seen.end(), [](int c) { return c == 1; }));
  const auto& k = h.assembler.counters();
  EXPECT_EQ(k.triggers, n);
  EXPECT_EQ(k.complete + k.missing, n);
  for (int cam = 0; cam < 2; ++cam) {
    EXPECT_EQ(k.camera[cam].accepted + k.camera[cam].never_arrived, n) << cam;
    EXPECT_EQ(k.camera[cam].never_arrived, dropped[cam] + expected_late[cam]) << cam;
    EXPECT_EQ(k.camera[cam].late, expected_late[cam]) << cam;
    EXPECT_EQ(k.camera[cam].duplicate, expected_dup[cam]) << cam;
    EXPECT_GT(k.camera[cam].late, 100u);
  }
}

}  // namespace
