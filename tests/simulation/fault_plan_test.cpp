// The fault plan file of the fault campaign: the default plan names every fault of issue 7, a bad file is
// refused with its file, key, value and bound, the plan repeats with its period and its speed faults become
// the rotor's speed profile.
#include "simulation/fault_plan.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <set>

#include "platform/config/config_error.hpp"
#include "tests/support/requirement_tag.hpp"
#include "tests/support/text_files.hpp"

namespace {

using rsms::config::ConfigError;
using rsms::simulation::FaultKind;
using rsms::simulation::load_fault_plan;

std::string plan_file(const std::string& body) {
  static int n = 0;
  const std::string path = "/tmp/rsms-fault-plan-" + std::to_string(getpid()) + "-" + std::to_string(n++) + ".yaml";
  rsms::test::write_text_file(path, "%YAML:1.0\n" + body);
  return path;
}

// The ConfigError of loading `body`, or a failure when it loads.
ConfigError error_of(const std::string& body) {
  const std::string path = plan_file(body);
  try {
    load_fault_plan(path);
  } catch (const ConfigError& e) {
    std::remove(path.c_str());
    return e;
  }
  std::remove(path.c_str());
  ADD_FAILURE() << "loaded: " << body;
  return ConfigError("", "", "", "", "");
}

}  // namespace

TEST(FaultPlan, TheDefaultPlanHasEveryFaultOfTheIssueOneAfterTheOther) {
  RSMS_VERIFIES("LLR-CMP-001", "HLR-FLT-001");
  const auto plan = load_fault_plan(RSMS_DEFAULT_FAULTS);
  std::set<FaultKind> kinds;
  std::set<rsms::simulation::SunPosition> suns;
  for (const auto& f : plan.faults) {
    kinds.insert(f.kind);
    if (f.kind == FaultKind::kSun) suns.insert(f.sun);
  }
  EXPECT_EQ(kinds.size(), 12U) << "every kind, including the process-level ones";
  EXPECT_EQ(suns.size(), 3U) << "the paper's three sun positions";
  // One after the other: each fault's effects are its own.
  for (std::size_t i = 1; i < plan.faults.size(); ++i)
    EXPECT_GE(plan.faults[i].start_s, plan.faults[i - 1].end_s()) << plan.faults[i].name;
  EXPECT_GE(plan.period_s, plan.faults.back().end_s());
}

TEST(FaultPlan, ABadFileIsRefusedNamingTheKeyTheValueAndTheBound) {
  RSMS_VERIFIES("LLR-CMP-001", "HLR-CFG-001");
  auto e = error_of("faults:\n  - kind: camera_stall\n    camera: middle\n");
  EXPECT_EQ(e.key(), "faults[0].camera");
  EXPECT_EQ(e.value(), "middle");
  EXPECT_EQ(e.bound(), "left or right");
  e = error_of("faults:\n  - kind: rpm_step\n    rpm_percent: 170\n");
  EXPECT_EQ(e.key(), "faults[0].rpm_percent");
  EXPECT_EQ(e.value(), "170");
  EXPECT_EQ(e.bound(), "[50, 150]");
  e = error_of("faults:\n  - kind: sunshine\n");
  EXPECT_EQ(e.key(), "faults[0].kind");
  EXPECT_NE(e.bound().find("camera_stall"), std::string::npos);
  e = error_of("faults:\n  - kind: camera_stall\n    rate: 0.5\n");  // a stall has no rate
  EXPECT_EQ(e.key(), "faults[0].rate");
  e = error_of("faults:\n  - kind: frame_drops\n    rate: 1.5\n");
  EXPECT_EQ(e.bound(), "[0, 1]");
  e = error_of("faults:\n  - kind: sun\n");
  EXPECT_EQ(e.key(), "faults[0].position");
  e = error_of(
      "faults:\n  - kind: rpm_step\n    rpm_percent: 120\n    start_s: 1\n    duration_s: 2\n"
      "  - kind: rpm_ramp\n    rpm_percent: 80\n    start_s: 2\n");
  EXPECT_EQ(e.key(), "faults[1].start_s");
  e = error_of("period_s: 1\nfaults:\n  - kind: lost_pulses\n    start_s: 3\n");
  EXPECT_EQ(e.key(), "period_s");
  e = error_of("faults:\n  - name: a\n    kind: lost_pulses\n  - name: a\n    kind: lost_pulses\n");
  EXPECT_EQ(e.key(), "faults[1].name");
  e = error_of("fault:\n  - kind: lost_pulses\n");
  EXPECT_EQ(e.key(), "fault");
  e = error_of("faults:\n  - kind: network_partition\n    optional: maybe\n");
  EXPECT_EQ(e.key(), "faults[0].optional");
  EXPECT_EQ(e.value(), "maybe");
  EXPECT_EQ(e.bound(), "true or false");
}

TEST(FaultPlan, AFaultMayBeMarkedOptionalAndIsNotByDefault) {
  RSMS_VERIFIES("LLR-CMP-007", "LLR-CMP-001", "HLR-CFG-001");
  const std::string path = plan_file(
      "faults:\n  - {name: partition, kind: network_partition, optional: true}\n"
      "  - {name: stall, kind: camera_stall, start_s: 2, optional: false}\n  - {name: pulses, kind: lost_pulses}\n");
  const auto plan = load_fault_plan(path);
  std::remove(path.c_str());
  ASSERT_EQ(plan.faults.size(), 3U);
  EXPECT_TRUE(plan.faults[0].optional);
  EXPECT_FALSE(plan.faults[1].optional);
  EXPECT_FALSE(plan.faults[2].optional) << "not optional unless the plan says so";
  // The shipped qualification campaign skips nothing silently: not even the partition, which needs root.
  for (const auto& f : load_fault_plan(RSMS_DEFAULT_FAULTS).faults) EXPECT_FALSE(f.optional) << f.name;
}

TEST(FaultPlan, ThePlanRepeatsWithItsPeriod) {
  RSMS_VERIFIES("LLR-CMP-001");
  const std::string path = plan_file(
      "period_s: 10\nfaults:\n  - name: stall\n    kind: camera_stall\n    start_s: 2\n    duration_s: 1\n"
      "  - name: spurious\n    kind: spurious_blobs\n    start_s: 5\n    duration_s: 2\n");
  const auto plan = load_fault_plan(path);
  std::remove(path.c_str());
  const auto occ = rsms::simulation::occurrences_until(plan, 25.0);
  ASSERT_EQ(occ.size(), 5U);  // starts 2, 5, 12, 15 and 22; the next spurious one, at 25, is not before 25
  EXPECT_DOUBLE_EQ(occ[2].start_s, 12.0);
  EXPECT_EQ(occ[2].repetition, 1U);
  EXPECT_DOUBLE_EQ(occ[4].start_s, 22.0);  // the third stall
  EXPECT_EQ(occ[4].repetition, 2U);
  EXPECT_EQ(rsms::simulation::blob_faults_at(plan, 15.5).spurious, &plan.faults[1]);
  EXPECT_EQ(rsms::simulation::blob_faults_at(plan, 17.5).spurious, nullptr);
}

TEST(FaultPlan, SpeedFaultsBecomeTheRotorSpeedProfile) {
  RSMS_VERIFIES("LLR-CMP-001", "HLR-TRG-001");
  const std::string path = plan_file(
      "faults:\n  - kind: rpm_step\n    rpm_percent: 150\n    start_s: 2\n    duration_s: 2\n"
      "  - kind: rpm_ramp\n    rpm_percent: 50\n    start_s: 6\n    duration_s: 4\n");
  const auto plan = load_fault_plan(path);
  std::remove(path.c_str());
  const auto profile = rsms::simulation::speed_profile(plan, 300.0, 20.0);
  using std::chrono::milliseconds;
  EXPECT_DOUBLE_EQ(profile.rpm_at(milliseconds(1000)), 300.0);
  EXPECT_NEAR(profile.rpm_at(milliseconds(3000)), 450.0, 1e-6);
  EXPECT_NEAR(profile.rpm_at(milliseconds(5000)), 300.0, 1e-6);
  EXPECT_NEAR(profile.rpm_at(milliseconds(7000)), 225.0, 1e-6);  // halfway down the ramp
  EXPECT_NEAR(profile.rpm_at(milliseconds(8000)), 150.0, 1e-6);
  EXPECT_NEAR(profile.rpm_at(milliseconds(10000)), 300.0, 1e-6);
}

TEST(FaultPlan, AFileWhoseTopLevelIsNotAMapIsRefusedNotThrownOutOfOpenCv) {
  RSMS_VERIFIES("LLR-CMP-001", "HLR-CFG-001");
  const auto e = error_of("---\n- 1\n");  // the run configuration's fuzzer found this shape
  EXPECT_EQ(e.key(), "");
  EXPECT_NE(std::string(e.what()).find("is not a map"), std::string::npos) << e.what();
}
