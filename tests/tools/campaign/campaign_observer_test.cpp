// The fault campaign's judge on made-up event streams: what counts as detection for each kind of fault, the
// time to detect, the samples affected, a wrong number marked usable, and counters that add up.
#include "tools/campaign/campaign_observer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "tools/campaign/campaign_report.hpp"

#include "tests/support/json_files.hpp"
#include "tests/support/requirement_tag.hpp"

namespace {

using rsms::campaign::CampaignObserver;
using rsms::simulation::Fault;
using rsms::simulation::FaultKind;
using rsms::simulation::FaultPlan;
namespace ss = rsms::sample_status;

rsms::BladeState sample(std::uint64_t seq, ss::SampleStatus status, const std::string& reason = "") {
  rsms::BladeState s;
  s.seq_no(seq);
  s.status(status);
  s.reason(reason);
  return s;
}

FaultPlan plan_of(std::vector<Fault> faults, double period_s = 100.0) {
  FaultPlan p;
  p.faults = std::move(faults);
  p.period_s = period_s;
  return p;
}

Fault fault(FaultKind kind, double start, double duration, int camera = 0) {
  Fault f;
  f.name = std::string(rsms::simulation::fault_kind_name(kind));
  f.kind = kind;
  f.start_s = start;
  f.duration_s = duration;
  f.camera = camera;
  return f;
}

}  // namespace

TEST(CampaignObserver, ACameraFaultIsDetectedByTheFirstReportNamingThatCamera) {
  RSMS_VERIFIES("LLR-CMP-004", "HLR-FLT-001");
  const FaultPlan plan = plan_of({fault(FaultKind::kCameraStall, 1.0, 1.0, 0)});
  CampaignObserver judge(plan, 10.0, 293.0);
  for (std::uint64_t seq = 0; seq < 4; ++seq)
    judge.on_trigger(seq, 1.0 + 0.01 * static_cast<double>(seq), seq != 1 && seq != 2);  // 1, 2: no left frame
  rsms::campaign::RigDamage damage{};
  judge.injected(0, 1.0, damage);
  judge.on_sample(sample(0, ss::VALID), 1.01, 1.05, {});
  judge.on_sample(sample(1, ss::MISSING, "right: no frame within the timeout"), 1.03, 1.07, {});  // other camera
  rsms::HealthStatus h;
  h.component_name("acquisition");
  h.unit_name("camera-L");
  h.state(rsms::health_state::FAILED);
  h.reason("no frame for 43 ms");
  judge.on_health(h, 1.045);
  judge.on_sample(sample(2, ss::DEGRADED, "right camera only: left: no frame within the timeout"), 1.06, 1.12, {});
  damage[0].stalled = 34;  // the rig's truth: the left camera's frames it did not send
  judge.lifted(0, 2.0, damage);
  judge.on_sample(sample(3, ss::VALID), 2.03, 2.05, {});
  const auto r = judge.report(4);
  ASSERT_EQ(r.faults.size(), 1U);
  const auto& f = r.faults[0];
  EXPECT_EQ(f.injected, 1U);
  EXPECT_EQ(f.detected, 1U);
  ASSERT_TRUE(f.time_to_detect_ms.has_value());
  EXPECT_NEAR(*f.time_to_detect_ms, 45.0, 1e-6);
  EXPECT_NE(f.detected_by.find("camera-L FAILED"), std::string::npos) << f.detected_by;
  EXPECT_EQ(f.samples_affected, 2U);  // the MISSING and the DEGRADED samples triggered during the fault
  ASSERT_TRUE(f.restored_after_ms.has_value());
  EXPECT_NEAR(*f.restored_after_ms, 30.0, 1e-6);
  EXPECT_TRUE(r.counters_add_up);
  EXPECT_EQ(r.wrong, 0U);
}

TEST(CampaignObserver, AFaultNobodyReportedIsNotDetected) {
  RSMS_VERIFIES("LLR-CMP-004");
  const FaultPlan plan = plan_of({fault(FaultKind::kLostPulses, 1.0, 1.0), fault(FaultKind::kSpuriousBlobs, 3.0, 1.0)});
  CampaignObserver judge(plan, 10.0, 293.0);
  judge.on_trigger(0, 1.5, true);
  judge.on_trigger(1, 2.5, true);
  judge.injected(0, 1.0);
  judge.on_sample(sample(0, ss::VALID), 1.5, 1.52, {});  // not flagged trigger_extrapolated
  judge.lifted(0, 2.0);
  judge.on_sample(sample(1, ss::VALID), 2.5, 3.5, {});  // evidence after end + 1 s does not count either
  judge.injected(1, 3.0);
  judge.lifted(1, 4.0);  // the rig damaged no frame: nothing to detect
  const auto r = judge.report(2);
  EXPECT_EQ(r.faults[0].detected, 0U);
  EXPECT_FALSE(r.faults[0].time_to_detect_ms.has_value());
  EXPECT_EQ(r.faults[0].verdict, rsms::campaign::kNotDetected);
  EXPECT_EQ(r.faults[1].detected, 0U) << "damaging nothing is not being detected";
  EXPECT_EQ(r.faults[1].nothing_damaged, 1U);
  EXPECT_EQ(r.faults[1].verdict, rsms::campaign::kNothingDamaged);
}

TEST(CampaignObserver, AUsableSampleOffByMoreThanHalfADegreeIsWrongAndGapsBreakTheCount) {
  RSMS_VERIFIES("LLR-CMP-004", "HLR-REC-002", "HLR-ACT-001");
  const FaultPlan plan = plan_of({fault(FaultKind::kMissingDisk, 1.0, 1.0)});
  CampaignObserver judge(plan, 10.0, 293.0);
  for (std::uint64_t seq = 0; seq < 5; ++seq) judge.on_trigger(seq, 0.1 * static_cast<double>(seq + 1), seq != 3);
  judge.on_sample(sample(0, ss::VALID), 0.1, 0.2, {0.1, -0.2, 0.3});
  judge.on_sample(sample(1, ss::RECOVERED), 0.2, 0.3, {0.0, 0.6, 0.0});  // wrong
  judge.on_sample(sample(2, ss::INVALID), 0.3, 0.4, {5.0, 5.0, 5.0});    // marked: not wrong
  judge.on_sample(sample(4, ss::VALID), 0.5, 0.6, {0.0, 0.0, 0.0});      // seq 3 never came
  auto r = judge.report(5);
  EXPECT_EQ(r.wrong, 1U);
  EXPECT_NEAR(r.max_usable_error_deg, 0.6, 1e-12);
  EXPECT_EQ(r.unaccounted, 1U);
  EXPECT_FALSE(r.counters_add_up);
  judge.on_sample(sample(3, ss::MISSING), 0.4, 0.7, {});
  r = judge.report(5);
  EXPECT_EQ(r.unaccounted, 0U);
  EXPECT_TRUE(r.counters_add_up);
  judge.on_sample(sample(3, ss::MISSING), 0.4, 0.8, {});  // the same again: an ownership handover's repeat
  r = judge.report(5);
  EXPECT_EQ(r.repeated, 1U);
  rsms::BladeState nan_missing = sample(2, ss::MISSING);  // a record without angles carries NaN: still the same
  nan_missing.lag_deg(std::nan(""));
  nan_missing.flap_deg(std::nan(""));
  nan_missing.pitch_deg(std::nan(""));
  rsms::campaign::CampaignObserver nan_judge(plan, 10.0, 293.0);
  nan_judge.on_trigger(2, 0.3, false);
  nan_judge.on_sample(nan_missing, 0.3, 0.4, {});
  nan_judge.on_sample(nan_missing, 0.3, 0.5, {});
  EXPECT_EQ(nan_judge.report(1).repeated, 1U);
  EXPECT_EQ(nan_judge.report(1).duplicates, 0U);
  EXPECT_TRUE(nan_judge.report(1).counters_add_up);
  EXPECT_EQ(r.samples, 5U);
  EXPECT_TRUE(r.counters_add_up);
  judge.on_sample(sample(3, ss::INVALID, "left: no frame"), 0.4, 0.9, {});  // another answer for the same trigger
  r = judge.report(5);
  EXPECT_EQ(r.duplicates, 1U);
  EXPECT_FALSE(r.counters_add_up);
  ASSERT_EQ(r.duplicate_examples.size(), 1U) << "each duplicate is shown, with both answers";
  EXPECT_EQ(r.duplicate_examples[0].rfind("seq 3 at 0.900 s (trigger 0.400 s): first MISSING", 0), 0U)
      << r.duplicate_examples[0];
  EXPECT_NE(r.duplicate_examples[0].find("now INVALID"), std::string::npos) << r.duplicate_examples[0];
  EXPECT_NE(r.duplicate_examples[0].find("left: no frame"), std::string::npos) << r.duplicate_examples[0];
  EXPECT_FALSE(judge.report(7).counters_add_up) << "two triggers without a sample";
}

TEST(CampaignObserver, ASpeedFaultIsDetectedWhenTheMeasuredRpmFollows) {
  RSMS_VERIFIES("LLR-CMP-004", "HLR-TRG-001");
  const FaultPlan plan = plan_of({fault(FaultKind::kRpmStep, 1.0, 3.0)});
  CampaignObserver judge(plan, 10.0, 300.0);
  judge.injected(0, 1.0);
  rsms::RotorHarmonics h;
  h.rpm(303.0);  // within 2 %: not yet
  judge.on_harmonics(h, 1.2);
  h.rpm(440.0);
  judge.on_harmonics(h, 1.4);
  const auto r = judge.report(0);
  ASSERT_TRUE(r.faults[0].time_to_detect_ms.has_value());
  EXPECT_NEAR(*r.faults[0].time_to_detect_ms, 400.0, 1e-6);
}

TEST(CampaignObserver, TriggersWithoutABladeStateWhileNoEstimationWasAliveAreLostWithTheProcess) {
  RSMS_VERIFIES("LLR-CMP-004", "HLR-ACT-001", "HLR-FLT-001");
  Fault kill = fault(FaultKind::kEstimationKilled, 1.0, 1.0);
  kill.with_backup = false;
  const FaultPlan plan = plan_of({kill});
  CampaignObserver judge(plan, 10.0, 293.0);
  for (std::uint64_t seq = 0; seq < 10; ++seq)
    judge.on_trigger(seq, 0.5 * static_cast<double>(seq), true);  // 0 .. 4.5 s
  judge.on_sample(sample(0, ss::VALID), 0.0, 0.03, {});
  judge.on_sample(sample(1, ss::VALID), 0.5, 0.53, {});
  judge.injected(0, 0.9);  // seq 2 (1.0 s) .. 5 (2.5 s) never answered
  rsms::HealthStatus h;
  h.component_name("estimation");
  h.state(rsms::health_state::FAILED);
  h.reason("0 of 1 BladeState writers alive");
  judge.on_health(h, 1.04);
  judge.lifted(0, 2.0);  // restarted; it answers from seq 6 on
  for (std::uint64_t seq = 6; seq < 10; ++seq)
    judge.on_sample(sample(seq, ss::VALID), 0.5 * static_cast<double>(seq), 0.5 * static_cast<double>(seq) + 0.03, {});
  auto r = judge.report(10);
  EXPECT_EQ(r.lost_with_process, 4U);
  EXPECT_EQ(r.unaccounted, 0U);
  EXPECT_TRUE(r.counters_add_up);
  EXPECT_EQ(r.faults[0].lost_with_process, 4U);
  EXPECT_EQ(r.faults[0].detected, 1U);
  EXPECT_NEAR(*r.faults[0].time_to_detect_ms, 140.0, 1e-6);
  // With a backup: the handover's triggers are lost with the process; one unanswered before the kill is not.
  Fault with_backup = kill;
  with_backup.with_backup = true;
  const FaultPlan plan2 = plan_of({with_backup});
  CampaignObserver judge2(plan2, 10.0, 293.0);
  judge2.on_trigger(0, 0.5, true);
  judge2.on_trigger(1, 1.0, true);
  judge2.on_trigger(2, 1.1, true);
  judge2.injected(0, 0.9);
  judge2.on_sample(sample(2, ss::VALID), 1.1, 1.2, {});  // the backup took over from seq 2
  judge2.lifted(0, 2.0);
  r = judge2.report(3);
  EXPECT_EQ(r.lost_with_process, 1U);
  EXPECT_EQ(r.unaccounted, 1U);
  EXPECT_FALSE(r.counters_add_up);
}

TEST(CampaignObserver, AFaultCutShortByTheEndOfTheRunIsJudgedOnWhatItDid) {
  RSMS_VERIFIES("LLR-CMP-004");
  const FaultPlan plan = plan_of({fault(FaultKind::kSun, 1.0, 5.0)});
  CampaignObserver judge(plan, 3.0, 293.0);
  judge.injected(0, 1.0);
  judge.end_of_run(3.0);  // the sun damaged nothing before the run ended
  const auto r = judge.report(0);
  EXPECT_EQ(r.faults[0].injected, 1U);
  EXPECT_EQ(r.faults[0].detected, 0U);
  EXPECT_EQ(r.faults[0].nothing_damaged, 1U);
  EXPECT_EQ(r.faults[0].verdict, rsms::campaign::kNothingDamaged);
}

TEST(CampaignObserver, APartitionIsDetectedByTheWritersLivelinessAndItsUnansweredTriggersAreLostInIt) {
  RSMS_VERIFIES("LLR-CMP-004", "LLR-CMP-006", "HLR-FLT-001", "HLR-ACT-001");
  const FaultPlan plan = plan_of({fault(FaultKind::kNetworkPartition, 1.0, 1.0)});
  CampaignObserver judge(plan, 10.0, 293.0);
  for (std::uint64_t seq = 0; seq < 10; ++seq)
    judge.on_trigger(seq, 0.5 * static_cast<double>(seq), true);  // 0 .. 4.5 s
  judge.on_sample(sample(0, ss::VALID), 0.0, 0.03, {});
  judge.on_sample(sample(1, ss::VALID), 0.5, 0.53, {});
  judge.injected(0, 0.95);
  // A camera's status names no writer: no evidence of a partition.
  rsms::HealthStatus camera;
  camera.component_name("acquisition");
  camera.unit_name("camera-L");
  camera.state(rsms::health_state::FAILED);
  judge.on_health(camera, 1.0);
  rsms::HealthStatus h;
  h.component_name("estimation");
  h.state(rsms::health_state::FAILED);
  h.reason("no BladeState writer alive (0 of 1 BladeState writers alive; lost: rsms-estimation-primary (01))");
  judge.on_health(h, 1.1);
  judge.lifted(0, 2.0);
  // seq 2 (1.0 s) was retransmitted and arrives late, after the link is back; 3 (1.5 s) and 4 (2.0 s) never do;
  // from seq 5 (2.5 s) on the stream is back.
  judge.on_sample(sample(2, ss::VALID), 1.0, 2.12, {});
  for (std::uint64_t seq = 5; seq < 10; ++seq)
    judge.on_sample(sample(seq, ss::VALID), 0.5 * static_cast<double>(seq), 0.5 * static_cast<double>(seq) + 0.03, {});
  const auto r = judge.report(10);
  EXPECT_EQ(r.samples, 8U);
  EXPECT_EQ(r.lost_in_partition, 2U);
  EXPECT_EQ(r.lost_with_process, 0U);
  EXPECT_EQ(r.unaccounted, 0U);
  EXPECT_TRUE(r.counters_add_up);
  const auto& f = r.faults[0];
  EXPECT_EQ(f.detected, 1U);
  EXPECT_NEAR(*f.time_to_detect_ms, 150.0, 1e-6);
  EXPECT_NE(f.detected_by.find("rsms-estimation-primary"), std::string::npos) << f.detected_by;
  EXPECT_EQ(f.lost_in_partition, 2U);
  EXPECT_EQ(f.samples_affected, 2U);
  ASSERT_TRUE(f.resumed_after_ms.has_value());
  EXPECT_NEAR(*f.resumed_after_ms, 120.0, 1e-6) << "the first BladeState to arrive after the link came back";
  EXPECT_NE(f.outcome.find("2 triggers without a BladeState"), std::string::npos) << f.outcome;
  // A trigger unanswered long after the partition is not the partition's.
  CampaignObserver judge2(plan, 10.0, 293.0);
  judge2.on_trigger(0, 1.2, true);
  judge2.on_trigger(1, 3.0, true);
  judge2.on_trigger(2, 4.0, true);
  judge2.injected(0, 1.0);
  judge2.lifted(0, 2.0);
  judge2.on_sample(sample(1, ss::VALID), 3.0, 3.03, {});
  judge2.end_of_run(10.0);
  const auto r2 = judge2.report(3);
  EXPECT_EQ(r2.lost_in_partition, 1U);
  EXPECT_EQ(r2.unaccounted, 1U);
  EXPECT_FALSE(r2.counters_add_up);
  EXPECT_EQ(r2.not_resumed, 0U) << "BladeState flowed again 1 s after the link was back";
  // Deaf after the partition: every later trigger is lost in it and the counters add up, but the stream never
  // came back, and that fails the run.
  CampaignObserver judge3(plan, 10.0, 293.0);
  judge3.on_trigger(0, 0.5, true);
  judge3.on_sample(sample(0, ss::VALID), 0.5, 0.53, {});
  judge3.injected(0, 1.0);
  judge3.lifted(0, 2.0);
  for (std::uint64_t seq = 1; seq < 10; ++seq) judge3.on_trigger(seq, 0.5 + static_cast<double>(seq), true);
  judge3.end_of_run(10.0);
  const auto r3 = judge3.report(10);
  EXPECT_TRUE(r3.counters_add_up);
  EXPECT_EQ(r3.not_resumed, 1U);
  EXPECT_EQ(r3.faults[0].not_resumed, 1U);
  EXPECT_NE(r3.faults[0].outcome.find("did not flow again"), std::string::npos) << r3.faults[0].outcome;
  EXPECT_FALSE(rsms::campaign::passed(r3, rsms::campaign::RunFacts{}));
}

TEST(CampaignObserver, AFaultThatWasNotInjectedFailsTheCampaignUnlessThePlanMarksItOptional) {
  RSMS_VERIFIES("LLR-CMP-007", "LLR-CMP-005", "HLR-FLT-001");
  // The partition without root: every occurrence skipped. The old judge said detected == injected (0 == 0).
  for (const bool optional : {false, true}) {
    Fault partition = fault(FaultKind::kNetworkPartition, 2.0, 1.0);
    partition.optional = optional;
    const FaultPlan plan = plan_of({fault(FaultKind::kLostPulses, 1.0, 0.5), partition});
    CampaignObserver judge(plan, 10.0, 293.0);
    judge.not_injectable(1, "needs root");
    judge.on_trigger(0, 1.2, true);
    judge.injected(0, 1.0);
    rsms::BladeState s = sample(0, ss::VALID);
    s.trigger_extrapolated(true);
    judge.on_sample(s, 1.2, 1.25, {});
    judge.lifted(0, 1.5);
    judge.end_of_run(10.0);
    const auto r = judge.report(1);
    EXPECT_TRUE(r.counters_add_up);
    EXPECT_EQ(r.faults[0].verdict, rsms::campaign::kDetected);
    EXPECT_EQ(r.faults[1].verdict, rsms::campaign::kNotInjected);
    EXPECT_EQ(r.faults[1].not_injected_reason, "needs root");
    EXPECT_EQ(r.faults[1].optional, optional);
    EXPECT_NE(r.faults[1].outcome.find("needs root"), std::string::npos) << r.faults[1].outcome;
    EXPECT_FALSE(r.complete);
    EXPECT_EQ(r.not_injected, std::vector<std::string>{"network_partition"});
    EXPECT_EQ(rsms::campaign::passed(r, rsms::campaign::RunFacts{}), optional);
    const nlohmann::json json = rsms::test::parse_json(rsms::campaign::to_json(r, rsms::campaign::RunFacts{}));
    EXPECT_FALSE(json.at("complete").get<bool>()) << json;
    EXPECT_EQ(json.at("not_injected"), nlohmann::json::array({"network_partition"})) << json;
    EXPECT_EQ(json.at("faults").at(1).at("verdict").get<std::string>(), "NOT INJECTED") << json;
    EXPECT_EQ(json.at("passed").get<bool>(), optional) << json;
  }
  // Everything injected: complete. A fault the run ended before is not scheduled: not complete, not failed.
  const FaultPlan plan = plan_of({fault(FaultKind::kLostPulses, 1.0, 0.5), fault(FaultKind::kCameraStall, 20.0, 1.0)});
  CampaignObserver judge(plan, 10.0, 293.0);
  judge.on_trigger(0, 1.2, true);
  judge.injected(0, 1.0);
  rsms::BladeState s = sample(0, ss::VALID);
  s.trigger_extrapolated(true);
  judge.on_sample(s, 1.2, 1.25, {});
  judge.end_of_run(10.0);
  auto r = judge.report(1);
  EXPECT_FALSE(r.complete);
  EXPECT_EQ(r.faults[1].verdict, rsms::campaign::kNotScheduled);
  EXPECT_EQ(r.not_scheduled, std::vector<std::string>{"camera_stall"});
  EXPECT_TRUE(r.not_injected.empty());
  EXPECT_TRUE(rsms::campaign::passed(r, rsms::campaign::RunFacts{}));
  CampaignObserver whole(plan, 30.0, 293.0);
  whole.injected(0, 1.0);
  whole.injected(1, 20.0);
  r = whole.report(0);
  EXPECT_TRUE(r.complete);
}

TEST(CampaignObserver, TheCountersAddUpOnlyWhenCountsKeptApartAgree) {
  RSMS_VERIFIES("LLR-CMP-009", "LLR-CMP-004", "HLR-ACT-001");
  const FaultPlan plan = plan_of({fault(FaultKind::kLostPulses, 20.0, 1.0)});  // after the run: not scheduled
  using rsms::campaign::ChainCounts;
  // Three triggers, each closed as a record and answered: every count agrees.
  auto judged = [&](bool missing_for_a_pair) {
    auto judge = std::make_unique<CampaignObserver>(plan, 10.0, 293.0);
    judge->on_trigger(0, 0.1, true);
    judge->on_trigger(1, 0.2, false);  // one frame only
    judge->on_trigger(2, 0.3, true);
    judge->on_sample(sample(0, ss::VALID), 0.1, 0.15, {});
    judge->on_sample(sample(1, ss::DEGRADED, "left: no frame"), 0.2, 0.25, {});
    judge->on_sample(sample(2, missing_for_a_pair ? ss::MISSING : ss::RECOVERED), 0.3, 0.35, {});
    return judge;
  };
  const auto judge = judged(false);
  const ChainCounts agree{3, 3, 1, 3, 0};
  auto r = judge->report(agree);
  EXPECT_TRUE(r.counters_add_up);
  EXPECT_TRUE(r.counter_mismatches.empty());
  EXPECT_EQ(r.records_seen, 3U);
  EXPECT_EQ(r.records_incomplete_seen, 1U);
  // The old check (statuses sum to the samples) could not fail: it was one count twice. Each of these can.
  struct Case {
    ChainCounts chain;
    const char* named;
  };
  for (const Case& c : {Case{{3, 2, 1, 3, 0}, "the acquisition's records 2 != the trigger generator's triggers 3"},
                        Case{{3, 3, 1, 2, 0}, "published in order up to 2 of 3"}, Case{{3, 3, 1, 3, 1}, "1 twice"},
                        Case{{3, 3, 0, 3, 0}, "incomplete records the judge saw 1 != the acquisition's 0"},
                        Case{{4, 4, 1, 4, 0}, "records the judge saw 3 != the acquisition's records 4"}}) {
    r = judge->report(c.chain);
    EXPECT_FALSE(r.counters_add_up) << c.named;
    ASSERT_FALSE(r.counter_mismatches.empty()) << c.named;
    bool found = false;
    for (const auto& m : r.counter_mismatches) found = found || m.find(c.named) != std::string::npos;
    EXPECT_TRUE(found) << c.named << ": " << r.counter_mismatches[0];
  }
  // A sample whose status its record cannot give: MISSING for a record with both frames.
  r = judged(true)->report(agree);
  EXPECT_EQ(r.inconsistent, 1U);
  EXPECT_FALSE(r.counters_add_up);
  // An accepted frame the audit could not verify fails the run (it must stay 0).
  r = judge->report(agree);
  rsms::campaign::RunFacts facts;
  EXPECT_TRUE(rsms::campaign::passed(r, facts));
  facts.unverifiable_frames = 1;
  EXPECT_FALSE(rsms::campaign::passed(r, facts));
  EXPECT_EQ(rsms::test::parse_json(rsms::campaign::to_json(r, facts)).at("unverifiable_frames").get<long long>(), 1);
}

TEST(CampaignObserver, ABlobFaultIsDetectedOnlyByTheRecordOfAFrameItDamaged) {
  RSMS_VERIFIES("LLR-CMP-008", "LLR-CMP-004", "HLR-FLT-001");
  const FaultPlan plan = plan_of({fault(FaultKind::kMissingDisk, 1.0, 1.0)});
  CampaignObserver judge(plan, 10.0, 293.0);
  for (std::uint64_t seq = 0; seq < 4; ++seq) judge.on_trigger(seq, 1.1 + 0.1 * static_cast<double>(seq), true);
  judge.injected(0, 1.002);
  // A RECOVERED sample in the window, of a frame the rig did not change: not the fault's (the old judge took it).
  judge.on_sample(sample(0, ss::RECOVERED, "disk 3 rejected"), 1.1, 1.15, {});
  judge.on_sample(sample(1, ss::INVALID, "no match"), 1.2, 1.25, {});
  auto r = judge.report(4);
  EXPECT_EQ(r.faults[0].detected, 0U) << r.faults[0].detected_by;
  // The rig changed the left frame of seq 2 (a disk missing); its record is RECOVERED: that is the detection.
  judge.on_damaged_frame(2, 0, 1.3);
  judge.on_damaged_frame(7, 0, 2.5);  // after the fault: not its frame
  judge.on_sample(sample(2, ss::RECOVERED, "7 of 8 disks"), 1.3, 1.34, {});
  judge.on_sample(sample(3, ss::VALID), 1.4, 1.45, {});
  judge.lifted(0, 2.0);
  r = judge.report(4);
  const auto& f = r.faults[0];
  EXPECT_EQ(f.frames_damaged, 1U);
  EXPECT_EQ(f.detected, 1U);
  EXPECT_EQ(f.verdict, rsms::campaign::kDetected);
  ASSERT_TRUE(f.time_to_detect_ms.has_value());
  EXPECT_NEAR(*f.time_to_detect_ms, 338.0, 1e-6);
  EXPECT_NE(f.detected_by.find("sample 2 RECOVERED (the left frame damaged by the fault)"), std::string::npos)
      << f.detected_by;
  // Damaged frames whose records all came out VALID: the damage went unreported, and that fails the run.
  CampaignObserver unseen(plan, 10.0, 293.0);
  unseen.on_trigger(0, 1.3, true);
  unseen.injected(0, 1.0);
  unseen.on_damaged_frame(0, 1, 1.3);
  unseen.on_sample(sample(0, ss::VALID), 1.3, 1.33, {});
  unseen.on_sample(sample(9, ss::RECOVERED), 1.5, 1.53, {});  // no record of it even: no evidence either
  unseen.lifted(0, 2.0);
  r = unseen.report(1);
  EXPECT_EQ(r.faults[0].verdict, rsms::campaign::kNotDetected);
  EXPECT_FALSE(rsms::campaign::passed(r, rsms::campaign::RunFacts{}));
}

TEST(CampaignObserver, ACameraFaultThatDamagedNoFrameIsNothingDamagedNotDetected) {
  RSMS_VERIFIES("LLR-CMP-008", "HLR-FLT-001");
  Fault corruption = fault(FaultKind::kByteCorruption, 1.0, 1.0, 0);
  corruption.rate = 1e-7;
  const FaultPlan plan = plan_of({corruption});
  rsms::HealthStatus h;  // still DEGRADED from something else: it names the camera, but the fault changed nothing
  h.component_name("acquisition");
  h.unit_name("camera-L");
  h.state(rsms::health_state::DEGRADED);
  for (const std::uint64_t flipped : {0U, 3U}) {
    CampaignObserver judge(plan, 10.0, 293.0);
    judge.on_trigger(0, 1.2, true);
    rsms::campaign::RigDamage damage{};
    damage[0].corrupted = 5;
    damage[1].corrupted = 40;  // the other camera's frames are not this fault's
    judge.injected(0, 1.0, damage);
    judge.on_health(h, 1.1);
    judge.on_sample(sample(0, ss::VALID), 1.2, 1.23, {});
    damage[0].corrupted += flipped;
    damage[1].corrupted += 9;
    judge.lifted(0, 2.0, damage);
    const auto r = judge.report(1);
    const auto& f = r.faults[0];
    EXPECT_EQ(f.frames_damaged, flipped);
    EXPECT_EQ(f.verdict, flipped == 0 ? rsms::campaign::kNothingDamaged : rsms::campaign::kDetected);
    EXPECT_EQ(f.detected, flipped == 0 ? 0U : 1U);
    EXPECT_EQ(f.nothing_damaged, flipped == 0 ? 1U : 0U);
    EXPECT_EQ(f.time_to_detect_ms.has_value(), flipped != 0) << "no time to detect for what damaged nothing";
    EXPECT_TRUE(rsms::campaign::passed(r, rsms::campaign::RunFacts{})) << "damaging nothing fails nothing";
    const nlohmann::json json = rsms::test::parse_json(rsms::campaign::to_json(r, rsms::campaign::RunFacts{}));
    EXPECT_EQ(json.at("faults").at(0).at("verdict").get<std::string>(), flipped == 0 ? "NOTHING DAMAGED" : "DETECTED")
        << json;
  }
}
