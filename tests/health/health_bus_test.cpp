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
#include "tests/support/wait_until.hpp"

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
using rsms::test::wait_until;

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
  // For the HealthStatus reader (its callback on a DDS thread): every status, with the time it was heard.
  rsms::dds::TypedReader<rsms::HealthStatusPubSubType>::Handlers handlers() {
    return {[this](rsms::HealthStatus&& h) {
              const std::lock_guard lock(mutex);
              entries.push_back({now_ns(), std::move(h)});
            },
            {}};
  }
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

// The record of trigger `k` at `trigger` (ns), the right camera's frame in, the left's as `left` says.
rsms::StereoCentroids record(std::uint64_t k, std::int64_t trigger, bool left) {
  rsms::StereoCentroids r;
  r.seq_no(k);
  r.trigger_time_ns(trigger);
  r.left().received(left);
  r.right().received(true);
  r.complete(left);
  r.frame_bytes_time_ns(trigger + 21000000);
  return r;
}

rsms::health::HealthComponentOptions with_window(std::chrono::milliseconds window) {
  rsms::health::HealthComponentOptions o;
  o.window = window;
  return o;
}

// Each test's bus: the health component subscribed on a participant of its own, the acquisition's participant,
// and a display's that hears every HealthStatus.
struct BusUnderTest {
  rsms::platform::Runtime runtime{1};
  rsms::dds::DdsParticipant health_side{bus("rsms-health-test")};
  rsms::dds::DdsParticipant acquisition_side{bus("rsms-acquisition-test")};
  rsms::dds::DdsParticipant display_side{bus("rsms-display-test")};
  Heard heard;
  rsms::dds::TypedReader<rsms::HealthStatusPubSubType> statuses{display_side, rsms::dds::kHealthStatusTopic,
                                                                heard.handlers()};
  rsms::health::HealthComponent health{runtime.make_strand(), health_side, with_window(500ms)};
  BusUnderTest() { health.subscribe(health_side); }
};

// An acquisition process that publishes its own health: its StereoCentroids writer and its HealthStatus writer.
struct SelfReportingAcquisition {
  explicit SelfReportingAcquisition(rsms::dds::DdsParticipant& side)
      : centroids(side, rsms::dds::kStereoCentroidsTopic), own_reports(side, rsms::dds::kHealthStatusTopic) {}
  // The health component's readers (and the display's) have matched both writers.
  bool matched() const { return own_reports.matched_readers() >= 2 && centroids.matched_readers() >= 1; }
  rsms::dds::TypedWriter<rsms::StereoCentroidsPubSubType> centroids;
  rsms::dds::TypedWriter<rsms::HealthStatusPubSubType> own_reports;
};

// The acquisition's own report that camera-L stalled, from its window of `window_ms`.
rsms::HealthStatus camera_l_failed(std::uint64_t seq, std::uint64_t window_ms) {
  rsms::HealthStatus h;
  h.component_name(rsms::health::kAcquisitionSelf);
  h.unit_name("camera-L");
  h.seq_no(seq);
  h.state(rsms::health_state::FAILED);
  h.reason("no frame for 45 ms (timeout 43 ms)");
  rsms::Counter window;
  window.name("window_ms");
  window.value(window_ms);
  h.counters().push_back(window);
  return h;
}

}  // namespace

TEST(HealthBus, PerCameraHealthOnTheBusAStallFromTheRecordsAndADeadlineMissedNamingItsWriter) {
  RSMS_VERIFIES("LLR-HLT-010", "HLR-FLT-001");
  RSMS_VERIFIES("LLR-HLT-011");
  RSMS_VERIFIES("LLR-HLT-007");
  BusUnderTest b;
  auto& runtime = b.runtime;
  auto& health = b.health;
  auto& heard = b.heard;
  auto& statuses = b.statuses;
  auto& acquisition_side = b.acquisition_side;
  rsms::dds::DdsParticipant estimation_side(bus("rsms-estimation-test"));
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
    pending.emplace_back(left ? trigger + 22000000 : trigger + 60000000, record(k, trigger, left));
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

// The rule of a health process on the bus: its camera and trigger units are the acquisition's own report
// (acquisition-self) while the last one was heard within two of the acquisition's windows and records still come;
// else its own verdict from the records. Here the acquisition's "process" reports camera-L FAILED twice (window
// 200 ms) while its records say both cameras are fine.
TEST(HealthBus, UnitsFollowTheAcquisitionsOwnReportWhileItHoldsAndRecordsComeElseTheRecords) {
  RSMS_VERIFIES("LLR-HLT-012", "HLR-FLT-001");
  BusUnderTest b;
  auto& runtime = b.runtime;
  auto& health = b.health;
  auto& heard = b.heard;
  SelfReportingAcquisition acquisition(b.acquisition_side);
  auto& centroids = acquisition.centroids;
  std::thread loop([&] { runtime.run(20s); });
  health.start();
  ASSERT_TRUE(wait_until([&] { return acquisition.matched(); }, 5s));
  std::this_thread::sleep_for(300ms);

  auto report = [&](std::uint64_t seq) {
    EXPECT_TRUE(acquisition.own_reports.write(camera_l_failed(seq, 200)));
    return now_ns();
  };
  // Records at 35 Hz, both cameras in, for 1.1 s; the acquisition's reports at 0.3 s and 1.0 s.
  const std::int64_t period = 28571429;
  const std::int64_t start = now_ns();
  std::int64_t first_report = 0, second_report = 0, records_stopped = 0;
  for (std::uint64_t k = 0; k < 39; ++k) {
    const std::int64_t trigger = start + static_cast<std::int64_t>(k) * period;
    while (now_ns() < trigger + 22000000) std::this_thread::sleep_for(500us);
    ASSERT_TRUE(centroids.write(record(k, trigger, true)));
    if (first_report == 0 && now_ns() >= start + 300000000) first_report = report(0);
    if (second_report == 0 && now_ns() >= start + 1000000000) second_report = report(1);
  }
  records_stopped = now_ns();
  std::this_thread::sleep_for(400ms);
  health.stop([&] { runtime.stop(); });
  loop.join();

  auto from_acquisition = [](const rsms::HealthStatus& h) {
    for (const auto& c : h.counters()) {
      if (c.name() == "from_acquisition") return c.value();
    }
    return std::uint64_t{99};
  };
  const auto followed = heard.first("acquisition", "camera-L", rsms::health_state::FAILED, first_report);
  ASSERT_TRUE(followed.has_value());
  EXPECT_EQ(from_acquisition(followed->status), 1u);
  EXPECT_EQ(followed->status.reason().to_string(), "acquisition-self: no frame for 45 ms (timeout 43 ms)");
  std::printf("the acquisition's own camera-L FAILED passed on by the health component %.1f ms after it was written\n",
              static_cast<double>(followed->at - first_report) / 1.0e6);
  EXPECT_LE(followed->at - first_report, 20000000);  // at once, not at the next window
  // Two of its windows (400 ms) without a report: back to the records' verdict (OK).
  const auto fell_back = heard.first("acquisition", "camera-L", rsms::health_state::OK, followed->at);
  ASSERT_TRUE(fell_back.has_value());
  EXPECT_EQ(from_acquisition(fell_back->status), 0u);
  const double held_ms = static_cast<double>(fell_back->at - first_report) / 1.0e6;
  EXPECT_GE(held_ms, 400.0 - 10.0);
  EXPECT_LE(held_ms, 400.0 + 100.0);
  // The second report is followed until the records stop: then the records' trigger is STALE, and so is camera-L.
  const auto again = heard.first("acquisition", "camera-L", rsms::health_state::FAILED, second_report);
  ASSERT_TRUE(again.has_value());
  const auto stale = heard.first("acquisition", "camera-L", rsms::health_state::STALE, records_stopped);
  ASSERT_TRUE(stale.has_value());
  EXPECT_EQ(from_acquisition(stale->status), 0u);
  EXPECT_LT(stale->at, second_report + 400000000) << "fell back because the records stopped, not the report aged";
  // camera-R was never reported by the acquisition: its own verdict throughout, never FAILED.
  EXPECT_FALSE(heard.first("acquisition", "camera-R", rsms::health_state::FAILED, start).has_value());
  const std::lock_guard lock(heard.mutex);
  for (const auto& e : heard.entries) {
    if (e.status.component_name() == "acquisition" && e.status.unit_name() == "camera-R") {
      EXPECT_EQ(from_acquisition(e.status), 0u);
    }
  }
}

TEST(HealthBus, AReportHeldWhileRecordsStoppedIsFollowedAtTheFirstRecordAgainNotAtTheNextWindow) {
  RSMS_VERIFIES("LLR-HLT-012");
  BusUnderTest b;
  auto& runtime = b.runtime;
  auto& health = b.health;
  auto& heard = b.heard;
  SelfReportingAcquisition acquisition(b.acquisition_side);
  std::thread loop([&] { runtime.run(20s); });
  health.start();
  ASSERT_TRUE(wait_until([&] { return acquisition.matched(); }, 5s));
  std::this_thread::sleep_for(300ms);

  // Records at 35 Hz for 0.3 s, none for 0.4 s (four trigger timeouts), then again for 0.3 s. The acquisition
  // reports camera-L FAILED 0.15 s into the gap, to hold for 2 s (window 1 s): not followed while no records
  // come, followed from the first record after the gap.
  const std::int64_t period = 28571429;
  std::uint64_t k = 0;
  auto records_for = [&](std::int64_t duration) {
    const std::int64_t first = now_ns();
    for (std::int64_t trigger = first; trigger < first + duration; trigger += period, ++k) {
      while (now_ns() < trigger) std::this_thread::sleep_for(500us);
      EXPECT_TRUE(acquisition.centroids.write(record(k, trigger, true)));
    }
    return first;
  };
  records_for(300000000);
  std::this_thread::sleep_for(150ms);
  const std::int64_t reported = now_ns();
  ASSERT_TRUE(acquisition.own_reports.write(camera_l_failed(0, 1000)));
  std::this_thread::sleep_for(250ms);
  const std::int64_t resumed = records_for(300000000);
  std::this_thread::sleep_for(100ms);
  health.stop([&] { runtime.stop(); });
  loop.join();

  const auto followed = heard.first("acquisition", "camera-L", rsms::health_state::FAILED, reported);
  ASSERT_TRUE(followed.has_value());
  EXPECT_GE(followed->at, resumed) << "followed while no records came";
  std::printf("camera-L FAILED from the held report %.1f ms after records came again\n",
              static_cast<double>(followed->at - resumed) / 1.0e6);
  // Within a watchdog tick (5 ms) of the first record again, plus delivery; not at the next window (500 ms).
  EXPECT_LE(followed->at - resumed, 20000000);
}
