// Primary/backup estimation with real processes on a real bus: both `rsms estimation` processes take the
// same StereoCentroids; a subscriber sees one BladeState stream (exclusive ownership). Killing the primary
// with SIGKILL hands the stream to the backup with no gap longer than the liveliness lease plus one trigger
// period (plus the scheduling slack of a loaded 2-core machine, stated below), and `rsms health`, in a process
// of its own, reports the loss at once with the lost writer named.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <mutex>
#include <thread>

#include "platform/dds/participant.hpp"
#include "platform/dds/typed_reader.hpp"
#include "platform/dds/typed_writer.hpp"
#include "rsms_idl/BladeStatePubSubTypes.h"
#include "rsms_idl/HealthStatusPubSubTypes.h"
#include "rsms_idl/StereoCentroidsPubSubTypes.h"
#include "simulation/centroid_projector.hpp"
#include "simulation/rotor_model.hpp"
#include "simulation/virtual_installation.hpp"
#include "tests/support/json_files.hpp"
#include "tests/support/requirement_tag.hpp"
#include "tests/support/subprocess.hpp"
#include "tests/support/text_files.hpp"
#include "tests/support/wire_centroids.hpp"

using namespace std::chrono_literals;
namespace sim = rsms::simulation;
using Clock = std::chrono::steady_clock;

namespace {

// One revolution of projected trimmed-flight samples, reused: the content does not matter here, the stream does.
std::vector<rsms::StereoCentroids> one_revolution() {
  const auto rig = sim::default_virtual_installation();
  const sim::CentroidProjector projector(rig.stereo, sim::target_for(rig, rsms::estimation::Pattern::C));
  const sim::BladeMotion motion;
  std::vector<rsms::StereoCentroids> rev;
  for (int k = 0; k < 7; ++k) {
    const auto pose = sim::blade_pose_at(motion, 2 * 3.14159265358979323846 * k / 7);
    const auto sample = projector.project(sim::blade_rotation(pose.lag_deg, pose.flap_deg, pose.pitch_deg), pose.t_mm,
                                          sim::ProjectionOptions{0.02, sim::BlobFault::kNone, 1u + k});
    rsms::StereoCentroids c = rsms::test::to_wire_centroids(sample);
    c.k(static_cast<std::uint16_t>(k));
    c.azimuth_deg(360.0 * k / 7);
    rev.push_back(c);
  }
  return rev;
}

}  // namespace

TEST(Failover, KillingThePrimaryHandsTheStreamToTheBackupWithinTheLease) {
  RSMS_VERIFIES("LLR-DDS-004", "HLR-FLT-001", "LLR-HLT-003");
  const int domain = 60 + static_cast<int>((getpid() + 37) % 150);
  const std::string partition = "rsms-failover-" + std::to_string(getpid());
  const std::vector<std::string> common{"--domain", std::to_string(domain), "--partition", partition};
  auto args = [&](const char* role) {
    auto a = std::vector<std::string>{"estimation", "--role", role};
    a.insert(a.end(), common.begin(), common.end());
    return a;
  };
  rsms::test::ChildProcess primary(RSMS_CLI_PATH, args("primary"));
  rsms::test::ChildProcess backup(RSMS_CLI_PATH, args("backup"));
  const std::string health_json = testing::TempDir() + "failover-health-" + std::to_string(getpid()) + ".json";
  auto health_args = std::vector<std::string>{"health", "--window", "0.5", "--quiet", "--json", health_json};
  health_args.insert(health_args.end(), common.begin(), common.end());
  rsms::test::ChildProcess health(RSMS_CLI_PATH, health_args);

  rsms::dds::ParticipantOptions options;
  options.domain_id = domain;
  options.partition = partition;
  options.name = "failover-test";
  rsms::dds::DdsParticipant participant(options);
  std::mutex mutex;
  std::vector<std::pair<Clock::time_point, std::uint64_t>> arrivals;
  rsms::dds::TypedReader<rsms::BladeStatePubSubType> states(participant, rsms::dds::kBladeStateTopic,
                                                            {[&](rsms::BladeState&& s) {
                                                               const std::lock_guard lock(mutex);
                                                               arrivals.emplace_back(Clock::now(), s.seq_no());
                                                             },
                                                             {}});
  struct Reported {
    Clock::time_point at;
    rsms::HealthStatus status;
  };
  std::vector<Reported> reports;
  rsms::dds::TypedReader<rsms::HealthStatusPubSubType> health_reader(participant, rsms::dds::kHealthStatusTopic,
                                                                     {[&](rsms::HealthStatus&& h) {
                                                                        const std::lock_guard lock(mutex);
                                                                        reports.push_back({Clock::now(), std::move(h)});
                                                                      },
                                                                      {}});
  rsms::dds::TypedWriter<rsms::StereoCentroidsPubSubType> centroids(participant, rsms::dds::kStereoCentroidsTopic);
  for (int i = 0; i < 1000 && (centroids.matched_readers() < 3 || states.matched_writers() < 2 ||
                               health_reader.matched_writers() < 1);
       ++i) {
    std::this_thread::sleep_for(10ms);
  }
  ASSERT_EQ(centroids.matched_readers(), 3)
      << primary.output_so_far() << backup.output_so_far() << health.output_so_far();
  ASSERT_EQ(states.matched_writers(), 2);

  // Warm-up: one revolution, then a pause, so both processes run before the measured stream starts (at first
  // the stronger primary may take the instance over from a backup that answered sooner: that is ownership at
  // work, not the failover under test).
  const auto revolution = one_revolution();
  for (std::uint64_t seq = 0; seq < 14; ++seq) {
    auto c = revolution[seq % 7];
    c.seq_no(seq);
    centroids.write(c);
    std::this_thread::sleep_for(28ms);
  }
  std::this_thread::sleep_for(500ms);
  {
    const std::lock_guard lock(mutex);
    ASSERT_FALSE(arrivals.empty()) << "no BladeState during the warm-up";
    arrivals.clear();
  }

  // 35 Hz: 3 s with both alive, SIGKILL the primary, 3 s more.
  constexpr auto kPeriod = std::chrono::microseconds(28571);
  Clock::time_point killed_at{};
  const auto start = Clock::now();
  for (std::uint64_t seq = 14; seq < 224; ++seq) {
    auto c = revolution[seq % 7];
    c.seq_no(seq);
    c.revolution(static_cast<std::uint32_t>(seq / 7));
    centroids.write(c);
    if (seq == 119) {
      killed_at = Clock::now();
      primary.signal(SIGKILL);
    }
    std::this_thread::sleep_until(start + kPeriod * static_cast<int>(seq - 13));
  }
  const auto stream_ended = Clock::now();
  std::this_thread::sleep_for(300ms);
  health.signal(SIGTERM);
  const auto health_result = health.wait(10);
  EXPECT_EQ(health_result.exit_code, 0) << health_result.output;
  backup.signal(SIGTERM);
  const auto backup_result = backup.wait(10);
  EXPECT_EQ(backup_result.exit_code, 0) << backup_result.output;
  primary.wait(5);

  // Health reported the loss at once (not at the end of its 0.5 s window), naming the primary, and the stream
  // as DEGRADED (the backup still writes), never FAILED while the stream went on (after it ends, the backup's
  // liveliness lapses too and FAILED is right).
  {
    const std::lock_guard lock(mutex);
    const Reported* loss = nullptr;
    bool failed = false;
    for (const auto& r : reports) {
      if (r.status.component_name() != "estimation" || r.at < killed_at) continue;
      failed = failed || (r.status.state() == rsms::health_state::FAILED && r.at < stream_ended);
      if (loss == nullptr && r.status.state() == rsms::health_state::DEGRADED &&
          r.status.reason().to_string().find("rsms-estimation-primary") != std::string::npos) {
        loss = &r;
      }
    }
    ASSERT_NE(loss, nullptr) << health_result.output;
    const double report_ms = std::chrono::duration<double, std::milli>(loss->at - killed_at).count();
    std::printf("failover: health reported the loss %.1f ms after the kill: %s\n", report_ms,
                loss->status.reason().to_string().c_str());
    RecordProperty("health_report_ms", std::to_string(report_ms));
    EXPECT_LE(report_ms, 150.0 + 100.0 + 100.0);  // lease + liveliness timer granularity + slack
    EXPECT_FALSE(failed);
    EXPECT_NE(health_result.output.find("bus: BladeState writer rsms-estimation-primary"), std::string::npos)
        << health_result.output;
    const std::string summary = rsms::test::read_text_file(health_json);
    const nlohmann::json writers = rsms::test::parse_json(summary, health_json).at("blade_state_writers");
    EXPECT_GE(writers.at("losses").get<long long>(), 1) << summary;
    EXPECT_EQ(writers.at("expected").get<long long>(), 2) << summary;
  }

  const std::lock_guard lock(mutex);
  ASSERT_GT(arrivals.size(), 150u);
  // The longest silence the subscriber saw from just before the kill to the end.
  double longest_gap_ms = 0;
  std::uint64_t last_seq_before = 0, first_seq_after = 0;
  for (std::size_t i = 1; i < arrivals.size(); ++i) {
    if (arrivals[i].first < killed_at - 100ms) continue;
    const double gap = std::chrono::duration<double, std::milli>(arrivals[i].first - arrivals[i - 1].first).count();
    if (gap > longest_gap_ms) {
      longest_gap_ms = gap;
      last_seq_before = arrivals[i - 1].second;
      first_seq_after = arrivals[i].second;
    }
  }
  // The stream went on after the kill, from the backup.
  EXPECT_GE(arrivals.back().second, 214u);
  // Reader lease 150 ms + one trigger period 28.6 ms, plus 100 ms of slack for a loaded shared machine.
  constexpr double kLeaseMs = 150.0, kPeriodMs = 28.6, kSlackMs = 100.0;
  std::printf("failover: longest gap %.1f ms (seq %llu -> %llu); bound %.1f ms + %.0f ms slack\n", longest_gap_ms,
              static_cast<unsigned long long>(last_seq_before), static_cast<unsigned long long>(first_seq_after),
              kLeaseMs + kPeriodMs, kSlackMs);
  RecordProperty("failover_gap_ms", std::to_string(longest_gap_ms));
  EXPECT_LE(longest_gap_ms, kLeaseMs + kPeriodMs + kSlackMs);
  // While both lived, every sample reached the subscriber. A primary that stalls past its lease on a loaded
  // machine hands the instance to the backup and takes it back when it writes again: ownership at work, and
  // the subscriber then sees a few seq_no again (consumers de-duplicate by seq_no); they are counted here.
  std::vector<bool> seen(224, false);
  int regressions = 0;
  for (std::size_t i = 0; i < arrivals.size(); ++i) {
    if (arrivals[i].second < seen.size()) seen[arrivals[i].second] = true;
    if (i > 0 && arrivals[i].second <= arrivals[i - 1].second) ++regressions;
  }
  int lost_while_both_alive = 0;
  for (std::uint64_t seq = 14; seq < 119; ++seq) lost_while_both_alive += seen[seq] ? 0 : 1;
  std::printf("failover: %d ownership hand-backs (seq_no seen again) while both were alive\n", regressions);
  EXPECT_EQ(lost_while_both_alive, 0);
}
