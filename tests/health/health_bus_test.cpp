// The health component in its own process's place, on a real bus (own domain and partition): a participant
// named like the acquisition writes StereoCentroids as a real acquisition would (a record per trigger, at 35 Hz,
// a camera's lost frame closing its record at the assembler timeout), another writes BladeState; the health
// component subscribed to both publishes HealthStatus per camera on the bus, reports a camera stall from the
// records, and turns the deadline missed on BladeState into an event naming the writer.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "health/health_component.hpp"
#include "tests/support/requirement_tag.hpp"

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

namespace {

rsms::dds::ParticipantOptions bus(const char* name) {
  rsms::dds::ParticipantOptions o;
  o.domain_id = 60 + static_cast<int>((getpid() + 71) % 150);
  o.partition = "rsms-health-bus-" + std::to_string(getpid());
  o.name = name;
  return o;
}

std::int64_t now_ns() { return Clock::now().time_since_epoch().count(); }

struct Heard {
  std::mutex mutex;
  struct Entry {
    std::int64_t at;
    rsms::HealthStatus status;
  };
  std::vector<Entry> entries;
  std::vector<std::string> events;
  std::optional<Entry> first(const std::string& component, const std::string& unit,
                             rsms::health_state::HealthState state, std::int64_t from) {
    const std::lock_guard lock(mutex);
    for (const auto& e : entries) {
      if (e.status.component_name() == component && e.status.unit_name() == unit && e.status.state() == state &&
          e.at >= from) {
        return e;
      }
    }
    return std::nullopt;
  }
};

bool wait_until(const std::function<bool()>& done, std::chrono::milliseconds limit) {
  const auto end = Clock::now() + limit;
  while (Clock::now() < end) {
    if (done()) return true;
    std::this_thread::sleep_for(5ms);
  }
  return done();
}

}  // namespace

TEST(HealthBus, PerCameraHealthOnTheBusAStallFromTheRecordsAndADeadlineMissedNamingItsWriter) {
  RSMS_VERIFIES("LLR-HLT-010", "HLR-FLT-001");
  RSMS_VERIFIES("LLR-HLT-011");
  RSMS_VERIFIES("LLR-HLT-007");
  rsms::platform::Runtime runtime(1);
  rsms::dds::DdsParticipant health_side(bus("rsms-health-test"));
  rsms::dds::DdsParticipant acquisition_side(bus("rsms-acquisition-test"));
  rsms::dds::DdsParticipant estimation_side(bus("rsms-estimation-test"));
  rsms::dds::DdsParticipant display_side(bus("rsms-display-test"));
  Heard heard;
  rsms::dds::TypedReader<rsms::HealthStatusPubSubType> statuses(display_side, rsms::dds::kHealthStatusTopic,
                                                                {[&](rsms::HealthStatus&& h) {
                                                                   const std::lock_guard lock(heard.mutex);
                                                                   heard.entries.push_back({now_ns(), std::move(h)});
                                                                 },
                                                                 {}});
  rsms::health::HealthComponentOptions options;
  options.window = 500ms;
  rsms::health::HealthComponent health(runtime.make_strand(), health_side, options);
  health.subscribe(health_side);
  health.set_event_log([&](const std::string& line) {
    const std::lock_guard lock(heard.mutex);
    heard.events.push_back(line);
  });
  rsms::dds::TypedWriter<rsms::StereoCentroidsPubSubType> centroids(acquisition_side, rsms::dds::kStereoCentroidsTopic);
  rsms::dds::TypedWriter<rsms::BladeStatePubSubType> states(estimation_side, rsms::dds::kBladeStateTopic, 20);
  std::thread loop([&] { runtime.run(20s); });
  health.start();
  ASSERT_TRUE(wait_until([&] { return statuses.matched_writers() >= 1; }, 5s));
  std::this_thread::sleep_for(300ms);  // discovery settles both ways (VOLATILE readers match the writers)

  // 35 Hz for 1.5 s; camera L stalls at 0.7 s: its records close at the assembler timeout (60 ms after the
  // trigger) without it. BladeState stops at 1.2 s.
  const std::int64_t period = 28571429;
  const std::int64_t start = now_ns();
  std::int64_t stall_at = 0, last_left_frame = 0, states_stopped = 0, last_state_write = 0;
  std::vector<std::pair<std::int64_t, rsms::StereoCentroids>> pending;  // records to write at their close time
  for (std::uint64_t k = 0; k < 53; ++k) {
    const std::int64_t trigger = start + static_cast<std::int64_t>(k) * period;
    const bool left = trigger + 20000000 < start + 700000000;
    if (!left && stall_at == 0) stall_at = last_left_frame + 1;
    if (left) last_left_frame = trigger + 20000000;
    rsms::StereoCentroids r;
    r.seq_no(k);
    r.trigger_time_ns(trigger);
    r.left().received(left);
    r.right().received(true);
    r.complete(left);
    r.frame_bytes_time_ns(trigger + 21000000);
    pending.emplace_back(left ? trigger + 22000000 : trigger + 60000000, r);
  }
  std::size_t next = 0;
  std::uint64_t written_states = 0;
  while (next < pending.size()) {
    const std::int64_t t = now_ns();
    while (next < pending.size() && pending[next].first <= t) {
      ASSERT_TRUE(centroids.write(pending[next].second));
      if (t < start + 1200000000) {
        rsms::BladeState s;
        s.seq_no(pending[next].second.seq_no());
        s.status(rsms::sample_status::VALID);
        s.host_latency_ns(300000);
        ASSERT_TRUE(states.write(s));
        ++written_states;
        last_state_write = now_ns();
      } else if (states_stopped == 0) {
        states_stopped = t;
      }
      ++next;
    }
    std::this_thread::sleep_for(500us);
  }
  ASSERT_TRUE(wait_until([&] { return health.blade_state_bus().deadlines_missed() >= 1; }, 3s));
  std::this_thread::sleep_for(600ms);  // one more window
  health.stop([&] { runtime.stop(); });
  loop.join();

  const auto failed = heard.first("acquisition", "camera-L", rsms::health_state::FAILED, start);
  ASSERT_TRUE(failed.has_value());
  const double detect_ms = static_cast<double>(failed->at - stall_at) / 1.0e6;
  std::printf("camera L stall from the records on the bus: FAILED %.1f ms after its last frame: %s\n", detect_ms,
              failed->status.reason().c_str());
  // The first record without it closes 60 ms after a trigger that came up to one period after the last frame.
  EXPECT_GE(detect_ms, 40.0);
  EXPECT_LE(detect_ms, 100.0);
  EXPECT_FALSE(heard.first("acquisition", "camera-R", rsms::health_state::FAILED, start).has_value());
  const auto deadline = heard.first("estimation", "", rsms::health_state::DEGRADED, states_stopped);
  ASSERT_TRUE(deadline.has_value());
  const std::string reason = deadline->status.reason().to_string();
  EXPECT_NE(reason.find("deadline missed on rsms/BladeState (writer rsms-estimation-test ("), std::string::npos)
      << reason;
  std::printf("BladeState stopped: estimation DEGRADED %.1f ms after the last sample (deadline 57 ms): %s\n",
              static_cast<double>(deadline->at - last_state_write) / 1.0e6, reason.c_str());
  EXPECT_GE(deadline->at - last_state_write, 50000000);  // the deadline timer, less the write's own time
  EXPECT_LE(deadline->at - last_state_write, 57000000 + 50000000);
  // Per-camera HealthStatus on the bus with counts that add up.
  const std::lock_guard lock(heard.mutex);
  std::uint64_t camera_l = 0;
  for (const auto& e : heard.entries) {
    const auto& h = e.status;
    EXPECT_EQ(h.triggers(), h.valid() + h.recovered() + h.degraded() + h.invalid() + h.missing())
        << h.component_name() << "/" << h.unit_name();
    if (h.unit_name() == "camera-L") {
      ++camera_l;
      EXPECT_LE(h.valid(), 25u);
    }
  }
  EXPECT_GE(camera_l, 3u);  // periodic and on change
  EXPECT_EQ(health.acquisition().records, 53u);
  EXPECT_EQ(health.estimation().records, written_states);
  // The repeated deadline misses were counted, not each logged: fewer lines than reports, and a count line.
  std::size_t deadline_lines = 0;
  bool counted = false;
  std::string all;
  for (const auto& line : heard.events) {
    all += line + "\n";
    if (line.rfind("bus rsms/BladeState DEGRADED: deadline missed", 0) != 0) continue;
    ++deadline_lines;
    counted = counted || line.find(") (x") != std::string::npos;
  }
  EXPECT_GE(health.blade_state_bus().deadlines_missed(), 3u);
  EXPECT_LT(deadline_lines, health.blade_state_bus().deadlines_missed()) << all;
  EXPECT_TRUE(counted) << all;
  EXPECT_EQ(all.find("OK (x"), std::string::npos) << all;       // a run of OK is not an event worth a count
  EXPECT_EQ(all.find("frame rate"), std::string::npos) << all;  // no rate judged on a window not yet full
}
