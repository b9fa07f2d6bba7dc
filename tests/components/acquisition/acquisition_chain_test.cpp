// The acquisition chain end to end on real pseudo-terminals: simulated cameras write encoded frames into ptys,
// the acquisition component reads the slave sides like RS-422 devices, and every published StereoCentroids is
// checked against what the cameras sent (tests/components/acquisition/chain_fixture.hpp). Waits are bounded
// by wall-clock deadlines; nothing sleeps.
#include <gtest/gtest.h>

#include <algorithm>

#include "tests/components/acquisition/chain_fixture.hpp"
#include "tests/support/requirement_tag.hpp"

namespace {

using namespace std::chrono_literals;
using rsms::test::Chain;
using rsms::test::ChainOptions;

TEST(AcquisitionChain, ByteErrorsAndDropsOverRealPtysEveryTriggerAccountedNoCorruptedFrameAccepted) {
  RSMS_VERIFIES("LLR-ACQ-018", "LLR-ACQ-019", "LLR-ACQ-020", "LLR-ACQ-003", "LLR-SIM-020", "LLR-SIM-021",
                "LLR-SIM-022");
  ChainOptions o;
  // 2e-3 per byte: about 12 % of the 61-byte frames carry a flipped bit, so hundreds of rejections.
  o.left_faults = {2e-3, 0.02, 11};
  o.right_faults = {2e-3, 0.02, 12};
  Chain chain(o);
  chain.start();
  ASSERT_TRUE(chain.run_until_triggers(600));
  ASSERT_TRUE(chain.drain_and_stop());
  rsms::test::expect_every_trigger_accounted(chain);

  const auto c = chain.counters();
  const auto& a = chain.audit();
  EXPECT_GE(c.triggers, 600U);
  for (int cam = 0; cam < 2; ++cam) {
    SCOPED_TRACE(cam == 0 ? "left" : "right");
    const auto sent = chain.camera(cam).log().counters();
    EXPECT_GT(sent.corrupted, 20U);  // the faults were really injected ...
    EXPECT_GT(sent.dropped, 3U);
    const auto& d = c.camera[cam].decoder;
    EXPECT_GT(d.bad_crc + d.bad_length + d.truncated + d.bad_count, 10U);  // ... and really rejected
    // Every corrupted frame is lost at trigger level as 'rejected', every dropped one as 'never arrived'.
    EXPECT_EQ(a.camera[cam].lost_rejected, sent.corrupted);
    EXPECT_EQ(a.camera[cam].lost_never_arrived, sent.dropped);
    EXPECT_EQ(c.camera[cam].assembler.late, 0U);
    EXPECT_EQ(c.camera[cam].wrong_camera_id, 0U);
  }
  EXPECT_GT(c.paired, c.triggers * 6 / 10);  // (1 - 0.14)^2 = 0.74 expected
  EXPECT_EQ(c.stereo.overflow, 0U);
}

TEST(AcquisitionChain, AStalledCameraGivesMissingRecordsNamingItThenPairingResumes) {
  RSMS_VERIFIES("LLR-ACQ-011", "LLR-ACQ-019", "LLR-ACQ-022", "LLR-SIM-021");
  Chain chain;
  chain.start();
  ASSERT_TRUE(chain.run_until_triggers(100));
  chain.camera(1).stall(true);
  const auto stalled_from = chain.counters().triggers;
  ASSERT_TRUE(chain.run_until_triggers(stalled_from + 60));
  chain.camera(1).stall(false);
  const auto resumed_at = chain.counters().triggers;
  ASSERT_TRUE(chain.run_until_triggers(resumed_at + 100));
  ASSERT_TRUE(chain.drain_and_stop());
  rsms::test::expect_every_trigger_accounted(chain);

  const auto stalled = chain.camera(1).log().counters().stalled;
  EXPECT_GE(stalled, 50U);
  std::uint64_t right_missing = 0;
  for (const auto& s : chain.samples) {
    if (s.right) continue;
    ++right_missing;
    EXPECT_TRUE(s.left) << "seq " << s.seq;  // the other camera carries on
    EXPECT_NE(s.reason.find("right: no frame within the timeout"), std::string::npos) << s.reason;
    EXPECT_EQ(s.reason.find("left"), std::string::npos) << s.reason;
  }
  EXPECT_EQ(right_missing, stalled);
  EXPECT_EQ(chain.audit().camera[1].lost_never_arrived, stalled);
  // After the stall every sample pairs again (the last 50 seq nos).
  std::uint64_t last_paired = 0;
  for (const auto& s : chain.samples) {
    if (s.seq + 50 >= chain.counters().triggers) last_paired += s.complete;
  }
  EXPECT_EQ(last_paired, 50U);
}

TEST(AcquisitionChain, AnUnpluggedCameraIsReconnectedWithoutRestartAndPairingResumes) {
  RSMS_VERIFIES("LLR-ACQ-015", "LLR-ACQ-022", "LLR-ACQ-020", "LLR-SIM-021");
  Chain chain;
  chain.start();
  ASSERT_TRUE(chain.run_until_triggers(100));
  chain.camera(0).unplug(300ms);  // about 100 triggers without the left camera
  ASSERT_TRUE(chain.run_until([&] { return chain.counters().camera[0].link_losses >= 1; }, 5s));
  ASSERT_TRUE(chain.run_until([&] { return chain.counters().camera[0].link_opens >= 2; }, 10s));
  const auto back_at = chain.counters().triggers;
  ASSERT_TRUE(chain.run_until_triggers(back_at + 150));
  ASSERT_TRUE(chain.drain_and_stop());
  rsms::test::expect_every_trigger_accounted(chain);

  const auto c = chain.counters();
  EXPECT_EQ(c.camera[0].link_losses, 1U);
  EXPECT_EQ(c.camera[0].link_opens, 2U);
  EXPECT_EQ(c.camera[1].link_losses, 0U);
  EXPECT_EQ(chain.camera(0).log().counters().plugs, 2U);
  EXPECT_GE(chain.camera(0).log().counters().unplugged, 60U);
  EXPECT_GE(c.camera[0].assembler.never_arrived, 60U);
  // Recovered without a restart: the last 100 triggers pair again (the frame counters stayed aligned).
  std::uint64_t last_paired = 0;
  for (const auto& s : chain.samples) {
    if (s.seq + 100 >= c.triggers) last_paired += s.complete;
  }
  EXPECT_EQ(last_paired, 100U);
}

TEST(AcquisitionChain, StopClosesEveryOpenTriggerAsOneMissingRecord) {
  RSMS_VERIFIES("LLR-ACQ-021", "LLR-ACQ-011");
  ChainOptions o;
  o.processing_delay = 300ms;  // every frame is still in its camera when the acquisition stops
  o.timeout = 500ms;
  Chain chain(o);
  chain.start();
  ASSERT_TRUE(chain.run_until_triggers(40));
  ASSERT_TRUE(chain.stop_now());
  const auto c = chain.counters();
  EXPECT_GE(c.triggers, 40U);
  EXPECT_EQ(c.samples, c.triggers);
  EXPECT_EQ(c.missing, c.triggers);
  ASSERT_EQ(chain.samples.size(), c.triggers);
  for (const auto& s : chain.samples) {
    EXPECT_EQ(
        s.reason,
        "left: acquisition stopped before the frame was due; right: acquisition stopped before the frame was due");
  }
  EXPECT_EQ(chain.audit().next_seq, c.triggers);
  EXPECT_EQ(chain.audit().duplicate_seq, 0U);
  // Nothing after the stop: the cameras' frames come out of their ptys, but no record and no trigger.
  chain.run_until([] { return false; }, 400ms);
  EXPECT_EQ(chain.samples.size(), c.triggers);
  EXPECT_EQ(chain.counters().triggers, c.triggers);
}

}  // namespace
