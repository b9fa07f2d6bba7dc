// A camera stall across processes (issue 7): `rsms acquisition --simulate --publish` stalls its left camera (frames
// made, not written) while `rsms health` runs in another process, both real processes with their own Fast DDS
// participants on one unique domain and partition (loopback). This test's own participant, a third process,
// hears the records and every HealthStatus: the acquisition's own report of camera-L ("acquisition-self") and the
// one `rsms health` publishes ("acquisition"), which follows it. Each FAILED is timed from the camera's last
// frame (the last record with the left frame: when its bytes were read, host steady clock) and must come within
// two trigger periods (57 ms at 35 Hz).
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "platform/dds/participant.hpp"
#include "platform/dds/typed_reader.hpp"
#include "platform/dds/wire_names.hpp"
#include "rsms_idl/HealthStatusPubSubTypes.h"
#include "rsms_idl/StereoCentroidsPubSubTypes.h"
#include "tests/support/requirement_tag.hpp"
#include "tests/support/subprocess.hpp"

namespace {

std::int64_t now_ns() { return std::chrono::steady_clock::now().time_since_epoch().count(); }

// The budget is the issue's, verified by the normal build. Under ASan+UBSan (CI's second phase, two test processes
// per core) the three processes run late by themselves, so the bound is half as large again there.
#if defined(__SANITIZE_ADDRESS__)
constexpr double kBudgetScale = 1.5;
#else
constexpr double kBudgetScale = 1.0;
#endif

struct Status {
  std::int64_t at;  // heard here, host steady clock
  std::string source;
  rsms::health_state::HealthState state;
  std::string reason;
  std::uint64_t from_acquisition;
};

struct Frame {
  std::int64_t left_frame_ns;  // the record's frame_bytes_time_ns, for a record with the left frame
};

std::uint64_t counter(const rsms::HealthStatus& h, const std::string& name) {
  for (const auto& c : h.counters()) {
    if (c.name() == name) return c.value();
  }
  return 0;
}

double ms(std::int64_t ns) { return static_cast<double>(ns) / 1.0e6; }

}  // namespace

TEST(HealthProcesses, AStalledCameraOfAnAcquisitionProcessIsFailedOnTheBusWithinTwoTriggerPeriods) {
  RSMS_VERIFIES("LLR-HLT-012", "HLR-FLT-001");
  RSMS_VERIFIES("LLR-HLT-007");
  const std::string id = std::to_string(getpid());
  const std::string domain = std::to_string(60 + (getpid() + 89) % 150);
  const std::string partition = "rsms-health-processes-" + id;
  const std::vector<std::string> bus{"--domain", domain, "--partition", partition};
  auto with_bus = [&](std::vector<std::string> a) {
    a.insert(a.end(), bus.begin(), bus.end());
    return a;
  };

  rsms::dds::ParticipantOptions here;
  here.domain_id = std::stoi(domain);
  here.partition = partition;
  here.name = "health-processes-test";
  rsms::dds::DdsParticipant participant(here);
  std::mutex mutex;
  std::vector<Status> statuses;
  std::vector<std::int64_t> left_frames;
  rsms::dds::TypedReader<rsms::HealthStatusPubSubType> health_reader(
      participant, rsms::dds::kHealthStatusTopic,
      {[&](rsms::HealthStatus&& h) {
         const std::int64_t at = now_ns();
         const std::lock_guard lock(mutex);
         statuses.push_back({at, h.component_name().to_string() + "/" + h.unit_name().to_string(), h.state(),
                             h.reason().to_string(), counter(h, "from_acquisition")});
       },
       {}});
  rsms::dds::TypedReader<rsms::StereoCentroidsPubSubType> records(participant, rsms::dds::kStereoCentroidsTopic,
                                                                  {[&](rsms::StereoCentroids&& s) {
                                                                     if (!s.left().received()) return;
                                                                     const std::lock_guard lock(mutex);
                                                                     left_frames.push_back(s.frame_bytes_time_ns());
                                                                   },
                                                                   {}});

  // rsms health first; the acquisition starts triggering once both StereoCentroids readers (rsms health's and
  // this test's) have matched. Its left camera stalls 2 s after the first trigger, for 1.5 s.
  rsms::test::ChildProcess health(RSMS_CLI_PATH, with_bus({"health", "--duration", "40", "--quiet"}));
  ASSERT_TRUE(health.wait_for_output("rsms health: on DDS domain", 10)) << health.output_so_far();
  rsms::test::ChildProcess acquisition(
      RSMS_CLI_PATH, with_bus({"acquisition", "--simulate", "--publish", "--wait-for-readers", "2", "--duration", "6",
                               "--stall-camera", "left", "--stall-at", "2", "--stall-for", "1.5"}));
  const auto acq = acquisition.wait(40);
  health.signal(SIGTERM);
  const auto hlt = health.wait(15);
  ASSERT_EQ(acq.exit_code, 0) << acq.output;
  ASSERT_EQ(hlt.exit_code, 0) << hlt.output;
  EXPECT_NE(acq.output.find("rsms acquisition: camera left stalled at"), std::string::npos) << acq.output;

  const std::lock_guard lock(mutex);
  auto first = [&](const std::string& source, rsms::health_state::HealthState state) -> const Status* {
    for (const auto& s : statuses) {
      if (s.source == source && s.state == state) return &s;
    }
    return nullptr;
  };
  const Status* own = first("acquisition-self/camera-L", rsms::health_state::FAILED);
  const Status* followed = first("acquisition/camera-L", rsms::health_state::FAILED);
  ASSERT_NE(own, nullptr) << acq.output;
  ASSERT_NE(followed, nullptr) << hlt.output;
  std::int64_t last_frame = 0;  // the camera's last frame before the stall
  for (const std::int64_t t : left_frames) {
    if (t < own->at && t > last_frame) last_frame = t;
  }
  ASSERT_GT(last_frame, 0);
  const double own_ms = ms(own->at - last_frame);
  const double followed_ms = ms(followed->at - last_frame);
  std::printf(
      "camera L stalled in the acquisition process: acquisition-self/camera-L FAILED heard %.1f ms after its "
      "last frame (%s); rsms health's acquisition/camera-L FAILED %.1f ms after it (%s); budget 57 ms\n",
      own_ms, own->reason.c_str(), followed_ms, followed->reason.c_str());
  RecordProperty("acquisition_self_stall_detect_ms", std::to_string(own_ms));
  RecordProperty("rsms_health_stall_detect_ms", std::to_string(followed_ms));
  EXPECT_GE(own_ms, 43.0);  // not before the frame timeout
  EXPECT_LE(own_ms, 57.0 * kBudgetScale);
  EXPECT_LE(followed_ms, 57.0 * kBudgetScale);
  EXPECT_EQ(followed->from_acquisition, 1u);
  EXPECT_EQ(followed->reason.rfind("acquisition-self: no frame for", 0), 0u) << followed->reason;

  // rsms health does not contradict the acquisition: while it follows, its camera-L state is one of the last two
  // the acquisition reported (a periodic publication may cross a change on the way); from the stall to the end it
  // follows; the other camera is not FAILED on its own (both silent for twice the frame timeout, "nor from the
  // other camera", is the host not reading: seen at load 5 on the shared 2-core machine, whose simulated cameras
  // run in the acquisition process).
  std::vector<rsms::health_state::HealthState> reported;  // acquisition-self/camera-L, in the order heard
  std::size_t followed_statuses = 0;
  for (const auto& s : statuses) {
    if (s.source.find("camera-R") != std::string::npos && s.state == rsms::health_state::FAILED) {
      EXPECT_NE(s.reason.find("nor from the other camera"), std::string::npos) << s.source << ": " << s.reason << "\n"
                                                                               << acq.output;
      std::printf("host starved: %s FAILED: %s\n", s.source.c_str(), s.reason.c_str());
    }
    if (s.source == "acquisition-self/camera-L") reported.push_back(s.state);
    if (s.source != "acquisition/camera-L" || s.at < own->at) continue;
    if (s.state == rsms::health_state::STALE && s.from_acquisition == 0) break;  // the acquisition has ended
    EXPECT_EQ(s.from_acquisition, 1u) << "rsms health's own verdict while the acquisition reports: " << s.reason;
    if (s.from_acquisition == 0) continue;
    ++followed_statuses;
    ASSERT_FALSE(reported.empty());
    const bool agrees = s.state == reported.back() || (reported.size() > 1 && s.state == reported[reported.size() - 2]);
    EXPECT_TRUE(agrees) << "rsms health " << rsms::dds::to_string(s.state) << " (" << s.reason
                        << ") after the acquisition's " << rsms::dds::to_string(reported.back());
  }
  EXPECT_GE(followed_statuses, 2u);                        // the FAILED and what came after the camera resumed
  EXPECT_NE(reported.back(), rsms::health_state::FAILED);  // resumed
}
