// The health component's watchdogs on real strands and a real DDS participant: a hung strand is FAILED within
// its fatal threshold and stops the external watchdog's strokes; a camera whose frames stop is FAILED within
// two trigger periods and OK again when they come back; every unit's counters add up.
#include <gtest/gtest.h>
#include <unistd.h>

#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "health/health_component.hpp"
#include "tests/support/requirement_tag.hpp"

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

namespace {

rsms::dds::ParticipantOptions unique_bus(const char* name) {
  rsms::dds::ParticipantOptions o;
  o.domain_id = 60 + static_cast<int>((getpid() + 29) % 150);
  o.partition = "rsms-health-watchdogs-" + std::to_string(getpid());
  o.name = name;
  return o;
}

std::chrono::nanoseconds now_ns() { return Clock::now().time_since_epoch(); }

// Every HealthStatus the observer saw, with the time it saw it.
struct Seen {
  std::mutex mutex;
  struct Entry {
    std::chrono::nanoseconds at;
    std::string source;
    rsms::health_state::HealthState state;
    std::string reason;
    rsms::HealthStatus status;
  };
  std::vector<Entry> entries;
  void add(const rsms::HealthStatus& h) {
    const std::lock_guard lock(mutex);
    const std::string unit = h.unit_name().to_string();
    entries.push_back({now_ns(), h.component_name().to_string() + (unit.empty() ? "" : "/" + unit), h.state(),
                       h.reason().to_string(), h});
  }
  // The first status of `source` in `state` at or after `from`.
  std::optional<Entry> first(const std::string& source, rsms::health_state::HealthState state,
                             std::chrono::nanoseconds from) {
    const std::lock_guard lock(mutex);
    for (const auto& e : entries) {
      if (e.source == source && e.state == state && e.at >= from) return e;
    }
    return std::nullopt;
  }
  std::optional<Entry> first_without(const std::string& source, const std::string& text,
                                     std::chrono::nanoseconds from) {
    const std::lock_guard lock(mutex);
    for (const auto& e : entries) {
      if (e.source == source && e.at >= from && e.reason.find(text) == std::string::npos) return e;
    }
    return std::nullopt;
  }
  bool any(const std::string& source, rsms::health_state::HealthState state) {
    const std::lock_guard lock(mutex);
    for (const auto& e : entries) {
      if (e.source == source && e.state == state) return true;
    }
    return false;
  }
};

double ms(std::chrono::nanoseconds d) { return std::chrono::duration<double, std::milli>(d).count(); }

}  // namespace

TEST(HealthWatchdogs, AHungStrandIsFailedWithinItsFatalThresholdAndStopsTheExternalWatchdog) {
  RSMS_VERIFIES("LLR-HLT-006", "HLR-FLT-001");
  RSMS_VERIFIES("LLR-HLT-009");
  rsms::platform::Runtime runtime(2);  // one thread hangs in the component, the other runs the health loop
  rsms::dds::DdsParticipant participant(unique_bus("health-watchdogs-test"));
  Seen seen;
  rsms::health::HealthComponentOptions options;
  options.window = 500ms;
  options.watchdogs.acquisition_ping = {20ms, 100ms};
  options.watchdogs.stroke_period = 20ms;
  rsms::health::HealthComponent health(runtime.make_strand(), participant, options,
                                       [&](const rsms::HealthStatus& h) { seen.add(h); });
  rsms::platform::Strand acquisition = runtime.make_strand();
  health.watch_strand("acquisition", acquisition);
  const std::filesystem::path strokes =
      std::filesystem::temp_directory_path() / ("rsms-watchdog-strokes-" + std::to_string(getpid()));
  std::filesystem::remove(strokes);
  health.set_external_watchdog(std::make_unique<rsms::health::DeviceWatchdog>(strokes.string()));
  health.start();
  std::thread run([&] { runtime.run(10s); });

  std::this_thread::sleep_for(300ms);
  const auto strokes_before = std::filesystem::file_size(strokes);
  EXPECT_GT(strokes_before, 5u);  // stroked every 20 ms while every ping is answered
  std::atomic<bool> release{false};
  std::atomic<std::int64_t> hang_start{0};
  boost::asio::post(acquisition, [&] {  // the component hangs on its strand
    hang_start = now_ns().count();
    while (!release) std::this_thread::sleep_for(1ms);
  });
  std::this_thread::sleep_for(140ms);
  const auto strokes_at_fatal = std::filesystem::file_size(strokes);
  std::this_thread::sleep_for(360ms);
  const auto strokes_hung = std::filesystem::file_size(strokes);
  const auto released_at = now_ns();
  release = true;
  std::this_thread::sleep_for(200ms);
  const auto strokes_after = std::filesystem::file_size(strokes);
  health.stop([&] { runtime.stop(); });
  run.join();
  std::filesystem::remove(strokes);

  const std::chrono::nanoseconds hung{hang_start.load()};
  const auto failed = seen.first("acquisition", rsms::health_state::FAILED, hung);
  ASSERT_TRUE(failed.has_value());
  const double detect_ms = ms(failed->at - hung);
  std::printf(
      "hung acquisition strand: FAILED %.1f ms after the hang (fatal 100 ms, ping period 10 ms, tick 5 ms): %s\n",
      detect_ms, failed->reason.c_str());
  EXPECT_NE(failed->reason.find("acquisition strand: ping"), std::string::npos) << failed->reason;
  EXPECT_NE(failed->reason.find("unanswered"), std::string::npos) << failed->reason;
  // Unanswered beyond the fatal threshold: reported within it plus one ping period and one tick (and a little
  // for a busy machine), never before it.
  EXPECT_GE(detect_ms, 100.0);
  EXPECT_LE(detect_ms, 100.0 + 10.0 + 5.0 + 25.0);
  const auto degraded = seen.first("acquisition", rsms::health_state::DEGRADED, hung);
  ASSERT_TRUE(degraded.has_value());
  EXPECT_LT(degraded->at, failed->at);  // past warn first
  // No stroke while a ping is unanswered beyond its fatal threshold; strokes again after the hang.
  EXPECT_LE(strokes_hung - strokes_at_fatal, 0u);
  EXPECT_GT(strokes_after, strokes_hung);
  // Released, the ping is answered again: the acquisition's status no longer names its strand (without records
  // the window assessment says STALE).
  EXPECT_TRUE(seen.first_without("acquisition", "strand", released_at).has_value());
  // The health loop's own ping stayed answered.
  EXPECT_FALSE(seen.any("health", rsms::health_state::FAILED));
}

// Health on an io_context (and thread) of its own: a component that hangs the only thread of the process's main
// io_context is still reported (the way to run it when the main context has one thread).
TEST(HealthWatchdogs, HealthOnItsOwnContextReportsAComponentThatHangsTheMainContext) {
  RSMS_VERIFIES("LLR-HLT-006");
  rsms::platform::Runtime main_runtime(1);
  rsms::platform::Runtime health_runtime(1);
  rsms::dds::DdsParticipant participant(unique_bus("health-watchdogs-test"));
  Seen seen;
  rsms::health::HealthComponentOptions options;
  options.watchdogs.estimation_ping = {50ms, 200ms};
  rsms::health::HealthComponent health(health_runtime.make_strand(), participant, options,
                                       [&](const rsms::HealthStatus& h) { seen.add(h); });
  rsms::platform::Strand estimation = main_runtime.make_strand();
  health.watch_strand("estimation", estimation);
  health.start();
  std::atomic<bool> release{false};
  std::atomic<std::int64_t> hang_start{0};
  boost::asio::steady_timer hang(main_runtime.context());
  hang.expires_after(200ms);
  hang.async_wait([&](const boost::system::error_code&) {
    boost::asio::post(estimation, [&] {
      hang_start = now_ns().count();
      while (!release) std::this_thread::sleep_for(1ms);
    });
  });
  std::thread main_thread([&] { main_runtime.run(5s); });
  std::thread health_thread([&] { health_runtime.run(5s); });
  std::this_thread::sleep_for(700ms);
  release = true;
  main_runtime.stop();
  main_thread.join();
  health.stop([&] { health_runtime.stop(); });
  health_thread.join();
  const auto failed = seen.first("estimation", rsms::health_state::FAILED, std::chrono::nanoseconds(hang_start.load()));
  ASSERT_TRUE(failed.has_value());
  const double detect_ms = ms(failed->at - std::chrono::nanoseconds(hang_start.load()));
  std::printf("hung estimation strand (main context, 1 thread; health on its own): FAILED %.1f ms after the hang: %s\n",
              detect_ms, failed->reason.c_str());
  EXPECT_GE(detect_ms, 200.0);
  EXPECT_LE(detect_ms, 200.0 + 10.0 + 5.0 + 25.0);
}

TEST(HealthWatchdogs, WarnAboveFatalIsRefusedNamingTheKeys) {
  RSMS_VERIFIES("LLR-HLT-006");
  rsms::platform::Runtime runtime(1);
  rsms::dds::DdsParticipant participant(unique_bus("health-watchdogs-test"));
  rsms::health::HealthComponentOptions options;
  options.watchdogs.estimation_ping = {300ms, 200ms};
  try {
    rsms::health::HealthComponent health(runtime.make_strand(), participant, options);
    FAIL() << "crossed ping thresholds accepted";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("ping_estimation_warn_s = 0.3 s"), std::string::npos) << what;
    EXPECT_NE(what.find("ping_estimation_fatal_s = 0.2 s"), std::string::npos) << what;
  }
}

// A simulated acquisition's counters, as the acquisition reader would take them: a trigger every 28.6 ms
// (35 Hz), each camera's frame 20 ms later, camera L stalled between two instants.
struct SimulatedCounters {
  std::chrono::nanoseconds start;
  std::chrono::nanoseconds period{28571429};
  std::chrono::nanoseconds delay{20ms};
  std::atomic<std::int64_t> stall_from{std::numeric_limits<std::int64_t>::max()};
  std::atomic<std::int64_t> stall_until{std::numeric_limits<std::int64_t>::max()};
  bool both = false;           // camera R stalls with L
  std::uint64_t frames_l = 0;  // on the health strand (the reader runs there)
  std::uint64_t last_counted_trigger = 0;

  // The counters at `now`, with no trigger issued after `triggers_end` (the rotor stopped).
  rsms::health::AcquisitionSnapshot at(std::chrono::nanoseconds now,
                                       std::chrono::nanoseconds triggers_end = std::chrono::nanoseconds::max()) {
    rsms::health::AcquisitionSnapshot s;
    s.time = now;
    const auto triggered = std::min(now, triggers_end);
    s.triggers = static_cast<std::uint64_t>((triggered - start) / period) + 1;
    const auto framed =
        std::min(now < start + delay ? 0 : static_cast<std::uint64_t>((now - start - delay) / period) + 1, s.triggers);
    s.cameras[1].frames = framed;
    for (; last_counted_trigger < framed; ++last_counted_trigger) {
      const std::int64_t frame_time = (start + delay + period * static_cast<long>(last_counted_trigger)).count();
      if (frame_time < stall_from || frame_time >= stall_until) ++frames_l;
    }
    s.cameras[0].frames = frames_l;
    if (both) s.cameras[1].frames = frames_l;
    return s;
  }
};

// Runs a health component for `run_for` on the counters of `counters` (no trigger after `triggers_end`).
void run_on_counters(SimulatedCounters& counters, Seen& seen, std::chrono::milliseconds run_for,
                     std::chrono::nanoseconds triggers_end = std::chrono::nanoseconds::max()) {
  rsms::platform::Runtime runtime(1);
  rsms::dds::DdsParticipant participant(unique_bus("health-watchdogs-test"));
  rsms::health::HealthComponentOptions options;
  options.window = 500ms;
  rsms::health::HealthComponent health(runtime.make_strand(), participant, options,
                                       [&](const rsms::HealthStatus& h) { seen.add(h); });
  health.watch_acquisition([&](std::function<void(const rsms::health::AcquisitionSnapshot&)> hand_on) {
    hand_on(counters.at(now_ns(), triggers_end));
  });
  health.start();
  EXPECT_EQ(runtime.run(run_for), rsms::platform::Runtime::Ended::kTimeLimit);
  health.stop();
  runtime.run(100ms);
}

TEST(HealthWatchdogs, AStalledCameraIsFailedWithinTwoTriggerPeriodsAndRestoredWhenItsFramesReturn) {
  RSMS_VERIFIES("LLR-HLT-007", "HLR-FLT-001");
  Seen seen;
  SimulatedCounters counters;
  counters.start = now_ns();
  // The stall starts right after a frame of camera L: the worst case for the watchdog.
  const std::chrono::nanoseconds stall_at = counters.start + counters.delay + counters.period * 20 + 1ms;
  counters.stall_from = stall_at.count();
  counters.stall_until = (stall_at + 400ms).count();
  run_on_counters(counters, seen, 1500ms);

  const auto failed = seen.first("acquisition/camera-L", rsms::health_state::FAILED, counters.start);
  ASSERT_TRUE(failed.has_value());
  const double detect_ms = ms(failed->at - stall_at);
  std::printf("camera L stalled: FAILED %.1f ms after its last frame (frame timeout 43 ms, budget 57 ms): %s\n",
              detect_ms, failed->reason.c_str());
  EXPECT_GE(detect_ms, 42.0);
  EXPECT_LE(detect_ms, 57.0);
  EXPECT_NE(failed->reason.find("no frame for"), std::string::npos) << failed->reason;
  EXPECT_TRUE(seen.first("acquisition/camera-L", rsms::health_state::OK, stall_at + 400ms).has_value());
  const auto right_failed = seen.first("acquisition/camera-R", rsms::health_state::FAILED, counters.start);
  EXPECT_FALSE(right_failed.has_value()) << right_failed->reason << " at " << ms(right_failed->at - counters.start);
  const auto trigger_stale = seen.first("acquisition/trigger", rsms::health_state::STALE, counters.start);
  EXPECT_FALSE(trigger_stale.has_value()) << trigger_stale->reason << " at " << ms(trigger_stale->at - counters.start);
  // The camera units' counts add up: triggers = frames received + triggers without this camera's frame.
  const std::lock_guard lock(seen.mutex);
  for (const auto& e : seen.entries) {
    const auto& h = e.status;
    EXPECT_EQ(h.triggers(), h.valid() + h.recovered() + h.degraded() + h.invalid() + h.missing()) << e.source;
  }
}

TEST(HealthWatchdogs, TriggersThatStopMakeTheTriggerStaleAndNotTheCamerasFailed) {
  RSMS_VERIFIES("LLR-HLT-007");
  Seen seen;
  SimulatedCounters counters;
  counters.start = now_ns();
  run_on_counters(counters, seen, 700ms, counters.start + 300ms);  // the rotor stops at 300 ms
  const auto stale = seen.first("acquisition/trigger", rsms::health_state::STALE, counters.start);
  ASSERT_TRUE(stale.has_value());
  EXPECT_NE(stale->reason.find("no trigger for"), std::string::npos)
      << stale->reason << " at " << ms(stale->at - counters.start);
  EXPECT_FALSE(seen.any("acquisition/camera-L", rsms::health_state::FAILED));
  EXPECT_TRUE(seen.any("acquisition/camera-L", rsms::health_state::STALE));
}

TEST(HealthWatchdogs, BothCamerasSilentAreReportedAfterTwiceTheFrameTimeout) {
  RSMS_VERIFIES("LLR-HLT-007");
  Seen seen;
  SimulatedCounters counters;
  counters.both = true;
  counters.start = now_ns();
  const std::chrono::nanoseconds stall_at = counters.start + counters.delay + counters.period * 10 + 1ms;
  counters.stall_from = stall_at.count();
  run_on_counters(counters, seen, 800ms);
  // The last frames: those of trigger 10, 1 ms before the stall (frames come at start + delay + k periods). Twice
  // the frame timeout counts from them, not from the stall (measured from the stall, a correct 85.6 ms failed).
  const std::chrono::nanoseconds last_frames = stall_at - 1ms;
  for (const char* camera : {"acquisition/camera-L", "acquisition/camera-R"}) {
    const auto failed = seen.first(camera, rsms::health_state::FAILED, counters.start);
    ASSERT_TRUE(failed.has_value()) << camera;
    const double detect_ms = ms(failed->at - last_frames);
    std::printf("both cameras stalled: %s FAILED %.1f ms after the last frames: %s\n", camera, detect_ms,
                failed->reason.c_str());
    EXPECT_GE(detect_ms, 86.0);
    EXPECT_LE(detect_ms, 86.0 + 15.0);
    EXPECT_NE(failed->reason.find("nor from the other camera"), std::string::npos) << failed->reason;
  }
}
