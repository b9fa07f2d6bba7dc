// `rsms campaign` as a real process: the chain of `rsms run` on the virtual rig with a plan of rig faults
// injected at their times, judged from what the system reported; the JSON report has every field the issue
// names, nothing wrong was marked usable, the counters add up and every fault was detected.
#include <gtest/gtest.h>
#include <unistd.h>

#include <regex>
#include <sstream>
#include <vector>

#include "tests/support/json_files.hpp"
#include "tests/support/requirement_tag.hpp"
#include "tests/support/subprocess.hpp"
#include "tests/support/text_files.hpp"

namespace {

using rsms::test::read_text_file;

// The fault named `name` in the report's "faults" (null, and a test failure, when there is none).
nlohmann::json fault(const nlohmann::json& report, const std::string& name) {
  for (const nlohmann::json& f : report.at("faults")) {
    if (f.at("name").get<std::string>() == name) return f;
  }
  ADD_FAILURE() << "no fault '" << name << "' in the report";
  return nullptr;
}

// A fault's field that is a number or null ("time_to_detect_ms", "resumed_after_ms"): a test failure when null.
double milliseconds(const nlohmann::json& fault, const std::string& key) {
  const nlohmann::json& v = fault.at(key);
  if (v.is_number()) return v.get<double>();
  ADD_FAILURE() << key << " is " << v.dump() << ", not a number: " << fault.dump();
  return -1.0;
}

struct CampaignRun {
  rsms::test::ProcessResult run;
  std::string report;   // the JSON report
  nlohmann::json json;  // the same, parsed (null when it is not JSON)
};

// `rsms campaign` on the plan `plan_yaml` for `duration_s`, with `extra` arguments; the plan and report files
// are this test process's own, and removed afterwards.
CampaignRun run_campaign(const std::string& tag, const std::string& plan_yaml, const std::string& duration_s,
                         const std::vector<std::string>& extra) {
  const std::string id = std::to_string(getpid());
  const std::string plan = "/tmp/rsms-campaign-" + tag + "-" + id + ".yaml";
  const std::string report_path = "/tmp/rsms-campaign-" + tag + "-" + id + ".json";
  rsms::test::write_text_file(plan, plan_yaml);
  std::vector<std::string> args{"campaign", "--faults", plan, "--duration", duration_s, "--json", report_path};
  args.insert(args.end(), extra.begin(), extra.end());
  CampaignRun r{rsms::test::run_process(RSMS_CLI_PATH, args), "", nullptr};
  std::remove(plan.c_str());
  r.report = read_text_file(report_path);
  std::remove(report_path.c_str());
  r.json = rsms::test::parse_json(r.report, report_path);
  return r;
}

constexpr double kTriggerPeriodMs = 60000.0 / 293.0 / 7.0;  // 29.3 ms at the nominal 293 rpm, N = 7
// The detection budgets are the issue's, verified by the normal build. Under ASan+UBSan (CI's second phase, two
// test processes per core) the health loop runs late by itself, so the bound is half as large again there.
#if defined(__SANITIZE_ADDRESS__)
constexpr double kBudgetScale = 1.5;
#else
constexpr double kBudgetScale = 1.0;
#endif

}  // namespace

TEST(CampaignProcess, EveryRigFaultIsInjectedAndDetectedAndNothingWrongIsMarkedUsable) {
  RSMS_VERIFIES("LLR-CMP-002", "LLR-CMP-005", "LLR-CMP-008", "HLR-FLT-001", "HLR-REC-002", "HLR-ACT-001");
  const std::string id = std::to_string(getpid());
  const std::string domain = std::to_string(60 + getpid() % 150);
  const auto [run, report, json] =
      run_campaign("rig", R"(%YAML:1.0
period_s: 30
faults:
  - {name: stall, kind: camera_stall, camera: left, start_s: 1.0, duration_s: 1.0}
  - {name: unplug, kind: camera_unplug, camera: right, start_s: 3.0, duration_s: 1.0}
  - {name: corruption, kind: byte_corruption, camera: left, start_s: 5.5, duration_s: 1.5, rate: 0.003}
  - {name: drops, kind: frame_drops, camera: right, start_s: 8.0, duration_s: 1.5, rate: 0.3}
  - {name: sun, kind: sun, position: lower, start_s: 10.5, duration_s: 2.0}
  - {name: spurious, kind: spurious_blobs, start_s: 13.5, duration_s: 1.0}
  - {name: missing, kind: missing_disk, start_s: 15.5, duration_s: 1.0}
  - {name: step, kind: rpm_step, rpm_percent: 150, start_s: 17.5, duration_s: 2.0}
  - {name: ramp, kind: rpm_ramp, rpm_percent: 50, start_s: 20.5, duration_s: 3.0}
  - {name: pulses, kind: lost_pulses, start_s: 24.5, duration_s: 0.6}
)",
                   "27", {"--domain", domain, "--partition", "rsms-campaign-test-" + id, "--quiet"});
  EXPECT_EQ(run.exit_code, 0) << run.output << report;
  EXPECT_TRUE(json.at("counters_add_up").get<bool>()) << report;
  EXPECT_EQ(json.at("wrong").get<long long>(), 0) << report;
  EXPECT_EQ(json.at("corrupted_frames_accepted").get<long long>(), 0) << report;
  const long long samples = json.at("samples").get<long long>();
  EXPECT_GT(samples, 700) << "27 s at 35 Hz, slower and faster in the speed faults";
  EXPECT_EQ(samples, json.at("triggers").get<long long>());
  for (const char* name :
       {"stall", "unplug", "corruption", "drops", "sun", "spurious", "missing", "step", "ramp", "pulses"}) {
    const nlohmann::json f = fault(json, name);
    ASSERT_TRUE(f.is_object()) << name << "\n" << report;
    EXPECT_TRUE(f.at("injected").get<bool>()) << f;
    EXPECT_TRUE(f.at("detected").get<bool>()) << f;
    EXPECT_EQ(f.at("verdict").get<std::string>(), "DETECTED") << f;
    EXPECT_TRUE(f.at("time_to_detect_ms").is_number()) << f;
    EXPECT_FALSE(f.at("outcome").get<std::string>().empty()) << f;
    EXPECT_GE(f.at("samples_affected").get<long long>(), 0) << f;
  }
  // A blob-level fault is detected by the record of a frame it damaged (the rig's ground truth), nothing else.
  for (const char* name : {"sun", "spurious", "missing"}) {
    const nlohmann::json f = fault(json, name);
    EXPECT_NE(f.at("detected_by").get<std::string>().find("damaged by the fault"), std::string::npos) << f;
    EXPECT_GT(f.at("frames_damaged").get<long long>(), 0) << f;
  }
  EXPECT_TRUE(json.at("complete").get<bool>()) << report;
  // The sunlight of the lower position loses at most one sample per revolution (paper §5.1.4): 2 s at 293 rpm
  // is 9.8 revolutions, and each lost sample is a record with its reason.
  // (MISSING records are frames late on a loaded host, not the sun's: the sun's losses are its INVALID samples.)
  const nlohmann::json sun = fault(json, "sun");
  EXPECT_LE(sun.at("samples_during").at("invalid").get<long long>(), 11) << sun;
  // Issue 7: a camera stall detected within two trigger periods.
  const double stall_ms = milliseconds(fault(json, "stall"), "time_to_detect_ms");
  EXPECT_GE(stall_ms, 0.0);
  EXPECT_LE(stall_ms, 2.0 * kTriggerPeriodMs * kBudgetScale) << fault(json, "stall");
}

TEST(CampaignProcess, ABadFaultPlanStopsTheCampaignBeforeItStarts) {
  RSMS_VERIFIES("LLR-CMP-001", "LLR-CMP-005", "HLR-CFG-001");
  const std::string plan = "/tmp/rsms-campaign-bad-" + std::to_string(getpid()) + ".yaml";
  rsms::test::write_text_file(plan, "%YAML:1.0\nfaults:\n  - {kind: frame_drops, rate: 2}\n");
  const auto run = rsms::test::run_process(RSMS_CLI_PATH, {"campaign", "--faults", plan, "--duration", "5"});
  std::remove(plan.c_str());
  EXPECT_EQ(run.exit_code, 1) << run.output;
  EXPECT_NE(run.output.find(plan), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("faults[0].rate"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("[0, 1]"), std::string::npos) << run.output;
  EXPECT_EQ(run.output.find("inject"), std::string::npos) << "nothing ran";
}

TEST(CampaignProcess, KillingTheEstimationProcessIsDetectedWithinTheLeaseAndEveryLostTriggerIsCounted) {
  RSMS_VERIFIES("LLR-CMP-002", "LLR-CMP-004", "HLR-FLT-001", "HLR-ACT-001");
  const std::string id = std::to_string(getpid());
  const std::string domain = std::to_string(60 + (getpid() + 11) % 150);
  const auto [run, report, json] = run_campaign("kill", R"(%YAML:1.0
period_s: 12
faults:
  - {name: with backup, kind: estimation_killed, backup: "yes", start_s: 2.0, duration_s: 2.0}
  - {name: alone, kind: estimation_killed, backup: "no", start_s: 7.0, duration_s: 1.0}
)",
                                                "12", {"--domain", domain, "--partition", "rsms-campaign-kill-" + id});
  EXPECT_EQ(run.exit_code, 0) << run.output << report;
  EXPECT_NE(run.output.find("estimation in processes of its own (primary and backup)"), std::string::npos)
      << run.output;
  EXPECT_TRUE(json.at("counters_add_up").get<bool>()) << report;
  EXPECT_EQ(json.at("unaccounted").get<long long>(), 0) << report;
  EXPECT_EQ(json.at("wrong").get<long long>(), 0) << report;
  constexpr double kReaderLeaseMs = 150.0;  // rsms.BladeState.reader (the writer offers 100 ms)
  const nlohmann::json backup = fault(json, "with backup");
  const nlohmann::json alone = fault(json, "alone");
  for (const nlohmann::json& f : {backup, alone}) {
    EXPECT_TRUE(f.at("injected").get<bool>()) << f;
    EXPECT_TRUE(f.at("detected").get<bool>()) << f;
    const double ms = milliseconds(f, "time_to_detect_ms");
    EXPECT_GT(ms, 0.0) << f;
    EXPECT_LE(ms, kReaderLeaseMs * kBudgetScale) << f;
    EXPECT_NE(f.at("detected_by").get<std::string>().find("BladeState writers alive"), std::string::npos)
        << "health named the writers: " << f;
  }
  // With a backup the stream goes on: at most the lease plus one trigger period without a sample.
  EXPECT_LE(backup.at("lost_with_process").get<long long>(),
            static_cast<long long>(kReaderLeaseMs / kTriggerPeriodMs) + 1)
      << backup;
  // Alone, every trigger until the restarted process answers is lost, and counted (1 s down and its restart).
  EXPECT_GE(alone.at("lost_with_process").get<long long>(), 30) << alone;
}

TEST(CampaignProcess, ANetworkPartitionIsDetectedWithinTheLeaseCountedAndTheStreamResumesByItself) {
  RSMS_VERIFIES("LLR-CMP-006", "LLR-CMP-002", "LLR-DDS-008", "HLR-FLT-001", "HLR-ACT-001");
  if (geteuid() != 0) GTEST_SKIP() << "the campaign's network lab needs root (network namespaces)";
  const auto [run, report, json] = run_campaign("partition", R"(%YAML:1.0
period_s: 12
faults:
  - {name: partition, kind: network_partition, start_s: 3.0, duration_s: 1.5}
  - {name: restart, kind: estimation_killed, backup: "no", start_s: 6.5, duration_s: 0.5}
  - {name: partition at the restart, kind: network_partition, start_s: 7.0, duration_s: 1.0}
)",
                                                "11", {"--domain", "9", "--quiet"});
  EXPECT_EQ(run.exit_code, 0) << run.output << report;
  EXPECT_NE(run.output.find("the estimation on its own computer (10.61.0.1)"), std::string::npos) << run.output;
  EXPECT_TRUE(json.at("counters_add_up").get<bool>()) << report;
  EXPECT_EQ(json.at("unaccounted").get<long long>(), 0) << report;
  EXPECT_EQ(json.at("wrong").get<long long>(), 0) << report;
  const nlohmann::json line = fault(json, "partition");
  EXPECT_TRUE(line.at("injected").get<bool>()) << line;
  EXPECT_TRUE(line.at("detected").get<bool>()) << line;
  constexpr double kReaderLeaseMs = 150.0;
  const double ms = milliseconds(line, "time_to_detect_ms");
  EXPECT_GT(ms, 0.0) << line;
  EXPECT_LE(ms, kReaderLeaseMs * kBudgetScale) << line;
  EXPECT_NE(line.at("detected_by").get<std::string>().find("rsms-estimation-primary"), std::string::npos)
      << "health named the writer: " << line;
  // 1.5 s without a link at 34 Hz: about 51 triggers, each either lost (counted) or answered late, when the
  // reliable writers repair what the partition held back once the link is up. How many are repaired depends on
  // timing (the CI's ASan run repaired 31 of them, a normal build usually none), but never more than the
  // histories hold: 32 StereoCentroids queued for the estimation plus 8 BladeStates it kept (rsms_dds_profiles.xml),
  // so at least ~51 - 40 are lost. Lost plus answered is every trigger from the injection to a second after the
  // end (kSettleAfterFaultS): 2.5 s, about 85.
  const long long lost = line.at("lost_in_partition").get<long long>();
  const double partition_triggers = 1500.0 / kTriggerPeriodMs;
  constexpr long long kRepairableAtMost = 32 + 8;
  EXPECT_GE(lost, static_cast<long long>(partition_triggers) - kRepairableAtMost - 2) << line;
  EXPECT_LE(lost, static_cast<long long>(partition_triggers) + 8) << line;
  const nlohmann::json& during = line.at("samples_during");
  long long answered = 0;
  for (const char* status : {"valid", "recovered", "degraded", "invalid", "missing"})
    answered += during.at(status).get<long long>();
  const double window_triggers = 2500.0 / kTriggerPeriodMs;
  EXPECT_NEAR(static_cast<double>(lost + answered), window_triggers, 5.0) << line;
  // Then the stream is back by itself. How soon depends on the reliable writers' heartbeats (in-order delivery
  // waits for the repair; 80 to 970 ms measured): within the judge's 5 s (kResumeWithinS), else the run fails.
  const double resumed = milliseconds(line, "resumed_after_ms");
  EXPECT_GE(resumed, 0.0) << line;
  EXPECT_LE(resumed, 5000.0) << line;
  // The estimation restarted as its link goes down: its participants wait for the link (LLR-DDS-008), and the
  // stream is back by itself once it is up, every trigger meanwhile counted.
  const nlohmann::json at_restart = fault(json, "partition at the restart");
  EXPECT_TRUE(at_restart.at("injected").get<bool>()) << at_restart;
  const double resumed_at_restart = milliseconds(at_restart, "resumed_after_ms");
  EXPECT_GE(resumed_at_restart, 0.0) << at_restart;
  EXPECT_LE(resumed_at_restart, 5000.0) << at_restart;
  EXPECT_EQ(json.at("samples").get<long long>() + json.at("lost_in_partition").get<long long>() +
                json.at("lost_with_process").get<long long>(),
            json.at("triggers").get<long long>());
  // Nothing of the lab is left behind: a campaign's namespaces (rsms-cmpPID-...) exist only while it runs.
  const auto netns = rsms::test::run_process("/usr/sbin/ip", {"netns", "list"});
  const std::regex lab_ns("rsms-cmp([0-9]+)-");
  for (auto it = std::sregex_iterator(netns.output.begin(), netns.output.end(), lab_ns); it != std::sregex_iterator();
       ++it) {
    EXPECT_EQ(access(("/proc/" + (*it)[1].str()).c_str(), F_OK), 0) << "left behind: " << netns.output;
  }
}

TEST(CampaignProcess, ANetworkPartitionThatCouldNotBeInjectedFailsTheCampaignUnlessOptional) {
  RSMS_VERIFIES("LLR-CMP-007", "LLR-CMP-005", "LLR-CMP-006", "HLR-FLT-001");
  // Without root there is no network lab: the partition is not injected. As root, the campaign runs as nobody.
  std::vector<std::string> as_user;
  if (geteuid() == 0) as_user = {"/usr/bin/setpriv", "--reuid=65534", "--regid=65534", "--clear-groups"};
  const std::string id = std::to_string(getpid());
  for (const bool optional : {false, true}) {
    const std::string tag = optional ? "partition-optional" : "partition-required";
    const std::string plan = "/tmp/rsms-campaign-" + tag + "-" + id + ".yaml";
    const std::string report_path = "/tmp/rsms-campaign-" + tag + "-" + id + ".json";
    rsms::test::write_text_file(plan, std::string(R"(%YAML:1.0
period_s: 5
faults:
  - {name: stall, kind: camera_stall, camera: left, start_s: 1.0, duration_s: 1.0}
  - {name: partition, kind: network_partition, start_s: 3.0, duration_s: 0.5, optional: )") +
                                          (optional ? "true" : "false") + "}\n");
    std::remove(report_path.c_str());
    std::vector<std::string> args = as_user;
    args.insert(args.end(), {RSMS_CLI_PATH, "campaign", "--faults", plan, "--duration", "4.5", "--json", report_path,
                             "--quiet", "--domain", std::to_string(60 + (getpid() + (optional ? 23 : 37)) % 150),
                             "--partition", "rsms-campaign-" + tag + "-" + id});
    const std::string program = args.front();
    args.erase(args.begin());
    const auto run = rsms::test::run_process(program, args);
    std::remove(plan.c_str());
    const std::string report = read_text_file(report_path);
    std::remove(report_path.c_str());
    const nlohmann::json json = rsms::test::parse_json(report, report_path);
    EXPECT_EQ(run.exit_code, optional ? 0 : 1) << run.output << report;
    EXPECT_NE(run.output.find(optional ? ": PASSED" : ": FAILED"), std::string::npos) << run.output;
    EXPECT_NE(run.output.find("NOT complete (not injected: 'partition')"), std::string::npos) << run.output;
    EXPECT_FALSE(json.at("complete").get<bool>()) << report;
    EXPECT_EQ(json.at("not_injected"), nlohmann::json::array({"partition"})) << report;
    EXPECT_EQ(json.at("passed").get<bool>(), optional) << report;
    const nlohmann::json line = fault(json, "partition");
    EXPECT_EQ(line.at("verdict").get<std::string>(), "NOT INJECTED") << line;
    EXPECT_NE(line.at("not_injected_reason").get<std::string>().find("needs root"), std::string::npos)
        << "the reason: " << line;
    EXPECT_EQ(fault(json, "stall").at("verdict").get<std::string>(), "DETECTED") << report;
  }
}
