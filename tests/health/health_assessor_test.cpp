// The health assessment driven by hand-advanced time (PX4 and F Prime style: `now += 5ms; assessor.tick(now)`):
// the component's loops as its shell runs them (the watchdog tick, the window), the strands' ping answers, the
// acquisition's counters, the StereoCentroids records, BladeState samples, the bus's reports and the acquisition's
// own reports, each at the time it would come. Deterministic and sleep-free: the real strands and bus are the
// shell's smoke test (health_watchdogs_test.cpp).
#include "health/health_assessor.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "tests/support/requirement_tag.hpp"

using namespace std::chrono_literals;
using rsms::health::HealthLevel;
using std::chrono::nanoseconds;

namespace {

using rsms::health::AcquisitionSnapshot;
using rsms::health::HealthAssessment;
using rsms::health::HealthAssessor;
using rsms::health::HealthComponentOptions;

// The host's steady clock as the assessor sees it: any origin will do.
constexpr nanoseconds kT0 = 1000s;

double ms(nanoseconds d) { return std::chrono::duration<double, std::milli>(d).count(); }

// Every unit the assessment published, with the time it was published.
struct Seen {
  struct Entry {
    nanoseconds at;
    std::string source;
    HealthLevel state;
    std::string reason;
    rsms::health::ComponentCounts counts;
    std::vector<std::pair<const char*, std::uint64_t>> counters;
  };
  std::vector<Entry> entries;
  // The first status of `source` in `state` at or after `from`.
  std::optional<Entry> first(const std::string& source, HealthLevel state, nanoseconds from) const {
    for (const auto& e : entries) {
      if (e.source == source && e.state == state && e.at >= from) return e;
    }
    return std::nullopt;
  }
  std::optional<Entry> first_without(const std::string& source, const std::string& text, nanoseconds from) const {
    for (const auto& e : entries) {
      if (e.source == source && e.at >= from && e.reason.find(text) == std::string::npos) return e;
    }
    return std::nullopt;
  }
  bool any(const std::string& source, HealthLevel state) const {
    for (const auto& e : entries) {
      if (e.source == source && e.state == state) return true;
    }
    return false;
  }
};

std::uint64_t counter(const Seen::Entry& e, const std::string& name) {
  for (const auto& [n, v] : e.counters) {
    if (name == n) return v;
  }
  return 99;
}

// The shell's two loops by hand. Every tick: the pings due are posted (a running strand answers at once, a hung
// one when it is released), the acquisition's counters are read (`counters`, when set; the snapshot comes back
// after the tick's assessment, as through the strand), the assessment, the external watchdog's stroke. Every
// window: the window loop.
class Loops {
 public:
  explicit Loops(HealthComponentOptions options) : assessor(options) {}

  void start(nanoseconds at) {
    assessor.start(at);
    now = at;
    next_tick_ = at + assessor.options().watchdogs.tick;
    next_window_ = at + assessor.options().window;
  }
  // Both loops up to `t`, then the clock stands at `t`.
  void run_until(nanoseconds t) {
    while (std::min(next_tick_, next_window_) <= t) {
      if (next_window_ <= next_tick_) {
        now = next_window_;
        take(assessor.close_window(now));
        next_window_ += assessor.options().window;
      } else {
        now = next_tick_;
        tick();
        next_tick_ += assessor.options().watchdogs.tick;
      }
    }
    now = t;
  }
  // Strand `index` (the index watch_ping returned) hangs / runs again and answers its outstanding ping.
  void hang(std::size_t index) { hung_.push_back(index); }
  void release(std::size_t index) {
    std::erase(hung_, index);
    for (auto it = queued_.begin(); it != queued_.end();) {
      if (it->first != index) {
        ++it;
        continue;
      }
      assessor.ping_answered(it->first, it->second, now);
      it = queued_.erase(it);
    }
  }
  void take(const HealthAssessment& a) {
    for (const auto& u : a.publish) {
      log.insert(log.end(), u.log.begin(), u.log.end());
      seen.entries.push_back({a.time, u.component + (u.name.empty() ? "" : "/" + u.name), u.assessment.level,
                              u.assessment.reason, u.counts, u.counters});
    }
    log.insert(log.end(), a.log.begin(), a.log.end());
  }

  HealthAssessor assessor;
  nanoseconds now{0};
  Seen seen;
  std::vector<std::string> log;  // the health log's lines
  std::function<AcquisitionSnapshot(nanoseconds)> counters;
  bool external_watchdog = false;
  std::uint64_t strokes = 0;

 private:
  void tick() {
    for (const auto& [index, key] : assessor.pings_due(now)) {
      if (std::find(hung_.begin(), hung_.end(), index) != hung_.end()) {
        queued_.emplace_back(index, key);
      } else {
        assessor.ping_answered(index, key, now);
      }
    }
    const bool read = counters && assessor.read_due(now);
    take(assessor.tick(now));
    if (external_watchdog && assessor.stroke_due(now)) {
      assessor.stroked(true, "");
      ++strokes;
    }
    if (read) assessor.snapshot(counters(now));
  }

  nanoseconds next_tick_{0}, next_window_{0};
  std::vector<std::size_t> hung_;
  std::vector<std::pair<std::size_t, std::uint64_t>> queued_;
};

HealthComponentOptions with_window(std::chrono::milliseconds window) {
  HealthComponentOptions o;
  o.window = window;
  return o;
}

}  // namespace

TEST(HealthAssessor, AHungStrandIsFailedWithinItsFatalThresholdAndStopsTheExternalWatchdog) {
  RSMS_VERIFIES("LLR-HLT-006", "HLR-FLT-001");
  RSMS_VERIFIES("LLR-HLT-009");
  HealthComponentOptions options = with_window(500ms);
  options.watchdogs.acquisition_ping = {20ms, 100ms};
  options.watchdogs.stroke_period = 20ms;
  Loops loops(options);
  const std::size_t acquisition = loops.assessor.watch_ping("acquisition", options.watchdogs.acquisition_ping);
  loops.external_watchdog = true;
  loops.start(kT0);

  loops.run_until(kT0 + 300ms);
  const auto strokes_before = loops.strokes;
  EXPECT_GT(strokes_before, 5u);         // stroked every 20 ms while every ping is answered
  const nanoseconds hung = kT0 + 301ms;  // the component hangs on its strand, between two ticks
  loops.run_until(hung);
  loops.hang(acquisition);
  loops.run_until(hung + 140ms);
  const auto strokes_at_fatal = loops.strokes;
  loops.run_until(hung + 500ms);
  const auto strokes_hung = loops.strokes;
  const nanoseconds released_at = loops.now;
  loops.release(acquisition);
  loops.run_until(released_at + 200ms);
  const auto strokes_after = loops.strokes;

  const Seen& seen = loops.seen;
  const auto failed = seen.first("acquisition", HealthLevel::kFailed, hung);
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
  const auto degraded = seen.first("acquisition", HealthLevel::kDegraded, hung);
  ASSERT_TRUE(degraded.has_value());
  EXPECT_LT(degraded->at, failed->at);  // past warn first
  // No stroke while a ping is unanswered beyond its fatal threshold; strokes again after the hang.
  EXPECT_LE(strokes_hung - strokes_at_fatal, 0u);
  EXPECT_GT(strokes_after, strokes_hung);
  // Released, the ping is answered again: the acquisition's status no longer names its strand (without records
  // the window assessment says STALE).
  EXPECT_TRUE(seen.first_without("acquisition", "strand", released_at).has_value());
  // The health loop's own ping stayed answered.
  EXPECT_FALSE(seen.any("health", HealthLevel::kFailed));
}

TEST(HealthAssessor, WarnAboveFatalIsRefusedNamingTheKeys) {
  RSMS_VERIFIES("LLR-HLT-006");
  HealthComponentOptions options;
  options.watchdogs.estimation_ping = {300ms, 200ms};
  try {
    HealthAssessor assessor(options);
    FAIL() << "crossed ping thresholds accepted";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("ping_estimation_warn_s = 0.3 s"), std::string::npos) << what;
    EXPECT_NE(what.find("ping_estimation_fatal_s = 0.2 s"), std::string::npos) << what;
  }
}

TEST(HealthAssessor, JudgesEachComponentPerWindowAndRefusesAnEmptyWindowAndCrossedThresholds) {
  RSMS_VERIFIES("LLR-HLT-002", "HLR-FLT-001");
  Loops loops(with_window(200ms));
  loops.start(kT0);
  // First window: 19 paired records and 1 MISSING (5 %: DEGRADED); 20 samples, all usable (OK).
  for (int i = 0; i < 20; ++i) {
    rsms::health::RecordArrival r;
    r.complete = i != 7;
    r.received = {true, i != 7};
    loops.assessor.record(r, kT0 + 1ms);
    loops.assessor.sample(i == 3 ? rsms::health::SampleStatus::kRecovered : rsms::health::SampleStatus::kValid, 0,
                          kT0 + 1ms);
  }
  loops.run_until(kT0 + 400ms);  // second window: nothing arrives (STALE)
  std::vector<Seen::Entry> windows;
  for (const auto& e : loops.seen.entries) {
    if (e.source == "acquisition" || e.source == "estimation") windows.push_back(e);
  }
  ASSERT_EQ(windows.size(), 4u);
  EXPECT_EQ(windows[0].source, "acquisition");
  EXPECT_EQ(windows[0].state, HealthLevel::kDegraded) << windows[0].reason;
  EXPECT_NE(windows[0].reason.find("5.0 % of 20 samples lost (1 missing, 0 invalid)"), std::string::npos)
      << windows[0].reason;
  EXPECT_EQ(windows[0].counts.records, 20u);
  EXPECT_EQ(windows[0].counts.missing, 1u);
  EXPECT_EQ(windows[1].source, "estimation");
  EXPECT_EQ(windows[1].state, HealthLevel::kOk) << windows[1].reason;
  EXPECT_EQ(windows[1].counts.valid, 19u);
  EXPECT_EQ(windows[1].counts.recovered, 1u);
  EXPECT_EQ(windows[2].state, HealthLevel::kStale);
  EXPECT_EQ(windows[3].state, HealthLevel::kStale);
  EXPECT_EQ(windows[3].counts.records, 20u);  // cumulative counts carry on
  EXPECT_EQ(windows[3].at - windows[0].at, 200ms);
  EXPECT_EQ(loops.assessor.windows(), 2u);
  // Every window also publishes the health loop's own status and the units camera-L, camera-R and trigger.
  EXPECT_GE(loops.seen.entries.size(), 2u * 6u);

  EXPECT_THROW(HealthAssessor{with_window(0ms)}, std::invalid_argument);
  HealthComponentOptions crossed;
  crossed.thresholds.degraded_loss_fraction = 0.6;
  EXPECT_THROW(HealthAssessor{crossed}, std::invalid_argument);
}

namespace {

// A simulated acquisition's counters, as the acquisition reader would take them: a trigger every 28.6 ms
// (35 Hz), each camera's frame 20 ms later, camera L stalled between two instants.
struct SimulatedCounters {
  nanoseconds start;
  nanoseconds period{28571429};
  nanoseconds delay{20ms};
  nanoseconds stall_from = nanoseconds::max();
  nanoseconds stall_until = nanoseconds::max();
  nanoseconds triggers_end = nanoseconds::max();  // no trigger issued after this (the rotor stopped)
  bool both = false;                              // camera R stalls with L
  std::uint64_t frames_l = 0;
  std::uint64_t last_counted_trigger = 0;

  AcquisitionSnapshot at(nanoseconds now) {
    AcquisitionSnapshot s;
    s.time = now;
    const auto triggered = std::min(now, triggers_end);
    s.triggers = static_cast<std::uint64_t>((triggered - start) / period) + 1;
    const auto framed =
        std::min(now < start + delay ? 0 : static_cast<std::uint64_t>((now - start - delay) / period) + 1, s.triggers);
    s.cameras[1].frames = framed;
    for (; last_counted_trigger < framed; ++last_counted_trigger) {
      const nanoseconds frame_time = start + delay + period * static_cast<long>(last_counted_trigger);
      if (frame_time < stall_from || frame_time >= stall_until) ++frames_l;
    }
    s.cameras[0].frames = frames_l;
    if (both) s.cameras[1].frames = frames_l;
    return s;
  }
};

// The assessment for `run_for` on the counters of `counters`, read every tick.
Seen run_on_counters(SimulatedCounters& counters, nanoseconds run_for) {
  Loops loops(with_window(500ms));
  loops.counters = [&](nanoseconds now) { return counters.at(now); };
  loops.start(counters.start);
  loops.run_until(counters.start + run_for);
  return loops.seen;
}

}  // namespace

TEST(HealthAssessor, AStalledCameraIsFailedWithinTwoTriggerPeriodsAndRestoredWhenItsFramesReturn) {
  RSMS_VERIFIES("LLR-HLT-007", "HLR-FLT-001");
  SimulatedCounters counters;
  counters.start = kT0;
  // The stall starts right after a frame of camera L: the worst case for the watchdog.
  const nanoseconds stall_at = counters.start + counters.delay + counters.period * 20 + 1ms;
  counters.stall_from = stall_at;
  counters.stall_until = stall_at + 400ms;
  const Seen seen = run_on_counters(counters, 1500ms);

  const auto failed = seen.first("acquisition/camera-L", HealthLevel::kFailed, counters.start);
  ASSERT_TRUE(failed.has_value());
  const double detect_ms = ms(failed->at - stall_at);
  std::printf("camera L stalled: FAILED %.1f ms after its last frame (frame timeout 43 ms, budget 57 ms): %s\n",
              detect_ms, failed->reason.c_str());
  EXPECT_GE(detect_ms, 42.0);
  EXPECT_LE(detect_ms, 57.0);
  EXPECT_NE(failed->reason.find("no frame for"), std::string::npos) << failed->reason;
  EXPECT_TRUE(seen.first("acquisition/camera-L", HealthLevel::kOk, stall_at + 400ms).has_value());
  const auto right_failed = seen.first("acquisition/camera-R", HealthLevel::kFailed, counters.start);
  EXPECT_FALSE(right_failed.has_value()) << right_failed->reason << " at " << ms(right_failed->at - counters.start);
  const auto trigger_stale = seen.first("acquisition/trigger", HealthLevel::kStale, counters.start);
  EXPECT_FALSE(trigger_stale.has_value()) << trigger_stale->reason << " at " << ms(trigger_stale->at - counters.start);
  // The camera units' counts add up: triggers = frames received + triggers without this camera's frame.
  for (const auto& e : seen.entries) {
    const auto& c = e.counts;
    EXPECT_EQ(c.records, c.valid + c.recovered + c.degraded + c.invalid + c.missing) << e.source;
  }
}

TEST(HealthAssessor, TriggersThatStopMakeTheTriggerStaleAndNotTheCamerasFailed) {
  RSMS_VERIFIES("LLR-HLT-007");
  SimulatedCounters counters;
  counters.start = kT0;
  counters.triggers_end = counters.start + 300ms;  // the rotor stops at 300 ms
  const Seen seen = run_on_counters(counters, 700ms);
  const auto stale = seen.first("acquisition/trigger", HealthLevel::kStale, counters.start);
  ASSERT_TRUE(stale.has_value());
  EXPECT_NE(stale->reason.find("no trigger for"), std::string::npos)
      << stale->reason << " at " << ms(stale->at - counters.start);
  EXPECT_FALSE(seen.any("acquisition/camera-L", HealthLevel::kFailed));
  EXPECT_TRUE(seen.any("acquisition/camera-L", HealthLevel::kStale));
}

TEST(HealthAssessor, BothCamerasSilentAreReportedAfterTwiceTheFrameTimeout) {
  RSMS_VERIFIES("LLR-HLT-007");
  SimulatedCounters counters;
  counters.both = true;
  counters.start = kT0;
  const nanoseconds stall_at = counters.start + counters.delay + counters.period * 10 + 1ms;
  counters.stall_from = stall_at;
  const Seen seen = run_on_counters(counters, 800ms);
  // The last frames: those of trigger 10, 1 ms before the stall (frames come at start + delay + k periods). Twice
  // the frame timeout counts from them, not from the stall.
  const nanoseconds last_frames = stall_at - 1ms;
  for (const char* camera : {"acquisition/camera-L", "acquisition/camera-R"}) {
    const auto failed = seen.first(camera, HealthLevel::kFailed, counters.start);
    ASSERT_TRUE(failed.has_value()) << camera;
    const double detect_ms = ms(failed->at - last_frames);
    std::printf("both cameras stalled: %s FAILED %.1f ms after the last frames: %s\n", camera, detect_ms,
                failed->reason.c_str());
    EXPECT_GE(detect_ms, 86.0);
    EXPECT_LE(detect_ms, 86.0 + 15.0);
    EXPECT_NE(failed->reason.find("nor from the other camera"), std::string::npos) << failed->reason;
  }
}

namespace {

constexpr nanoseconds kPeriod{28571429};  // 35 Hz

// The record of a trigger at `trigger`, the right camera's frame in, the left's as `left` says.
rsms::health::RecordArrival record(nanoseconds trigger, bool left) {
  rsms::health::RecordArrival r;
  r.complete = left;
  r.received = {left, true};
  r.trigger_time_ns = trigger.count();
  r.frame_time_ns = (trigger + 21ms).count();
  return r;
}

// The acquisition's own report that camera-L stalled.
const rsms::health::Assessment kCameraLFailed{HealthLevel::kFailed, "no frame for 45 ms (timeout 43 ms)"};

// A health process on the bus: it takes the acquisition's own reports; bus reports and reports are passed on at
// once (the shell assesses after each while running).
struct OnTheBus {
  Loops loops{with_window(500ms)};
  OnTheBus() {
    loops.assessor.take_acquisition_reports();
    loops.start(kT0);
  }
  void report(const rsms::health::Assessment& a, nanoseconds window, nanoseconds at) {
    loops.run_until(at);
    if (loops.assessor.acquisition_report("camera-L", a, window, at)) loops.take(loops.assessor.assess(at));
  }
  void bus(const rsms::health::BusReport& r, nanoseconds at) {
    loops.run_until(at);
    const auto result = loops.assessor.bus_report(r, at);
    loops.log.insert(loops.log.end(), result.log.begin(), result.log.end());
    loops.take(loops.assessor.assess(at));
  }
  void record(const rsms::health::RecordArrival& r, nanoseconds at) {
    loops.run_until(at);
    loops.assessor.record(r, at);
  }
};

}  // namespace

TEST(HealthAssessor, PerCameraHealthAStallFromTheRecordsAndADeadlineMissedNamingItsWriter) {
  RSMS_VERIFIES("LLR-HLT-010", "HLR-FLT-001");
  RSMS_VERIFIES("LLR-HLT-011");
  RSMS_VERIFIES("LLR-HLT-007");
  OnTheBus b;
  auto& loops = b.loops;
  // 35 Hz for 1.5 s; camera L stalls at 0.7 s: its records close at the assembler timeout (60 ms after the
  // trigger) without it. BladeState stops at 1.2 s; then the bus reports a deadline missed every 57 ms.
  const nanoseconds start = kT0 + 300ms;
  nanoseconds stall_at{0}, last_left_frame{0}, states_stopped{0}, last_state_write{0};
  struct Pending {
    nanoseconds at;
    rsms::health::RecordArrival record;
  };
  std::vector<Pending> pending;  // records at their close time
  for (std::uint64_t k = 0; k < 53; ++k) {
    const nanoseconds trigger = start + static_cast<long>(k) * kPeriod;
    const bool left = trigger + 20ms < start + 700ms;
    if (!left && stall_at.count() == 0) stall_at = last_left_frame + 1ns;
    if (left) last_left_frame = trigger + 20ms;
    pending.push_back({left ? trigger + 22ms : trigger + 60ms, record(trigger, left)});
  }
  std::sort(pending.begin(), pending.end(), [](const Pending& a, const Pending& c) { return a.at < c.at; });
  for (const auto& p : pending) {
    if (p.at < start + 1200ms) last_state_write = p.at;  // a BladeState sample with each record until 1.2 s
  }
  rsms::health::BusReport deadline;
  deadline.kind = rsms::health::BusReport::Kind::kDeadlineMissed;
  deadline.topic = rsms::health::BusTopic::kBladeState;
  deadline.writer = "01.0f.aa.bb";
  deadline.writer_name = "rsms-estimation-test";
  const nanoseconds end = pending.back().at + 600ms;  // one more window
  nanoseconds next_deadline = last_state_write + 57ms;
  std::uint64_t written_states = 0;
  for (const auto& p : pending) {
    for (; next_deadline <= p.at; next_deadline += 57ms) b.bus(deadline, next_deadline);
    b.record(p.record, p.at);
    if (p.at <= last_state_write) {
      loops.assessor.sample(rsms::health::SampleStatus::kValid, 300000, p.at);
      ++written_states;
    } else if (states_stopped.count() == 0) {
      states_stopped = p.at;
    }
  }
  for (; next_deadline < end; next_deadline += 57ms) b.bus(deadline, next_deadline);
  loops.run_until(end);

  const Seen& seen = loops.seen;
  const auto failed = seen.first("acquisition/camera-L", HealthLevel::kFailed, start);
  ASSERT_TRUE(failed.has_value());
  const double detect_ms = ms(failed->at - stall_at);
  std::printf("camera L stall from the records: FAILED %.1f ms after its last frame: %s\n", detect_ms,
              failed->reason.c_str());
  // The first record without it closes 60 ms after a trigger that came up to one period after the last frame.
  EXPECT_GE(detect_ms, 40.0);
  EXPECT_LE(detect_ms, 100.0);
  EXPECT_FALSE(seen.first("acquisition/camera-R", HealthLevel::kFailed, start).has_value());
  const auto deadline_seen = seen.first("estimation", HealthLevel::kDegraded, states_stopped);
  ASSERT_TRUE(deadline_seen.has_value());
  const std::string& reason = deadline_seen->reason;
  EXPECT_NE(reason.find("deadline missed on rsms/BladeState (writer rsms-estimation-test ("), std::string::npos)
      << reason;
  EXPECT_GE(deadline_seen->at - last_state_write, 50ms);
  EXPECT_LE(deadline_seen->at - last_state_write, 57ms + 50ms);
  // Per-camera HealthStatus with counts that add up.
  std::uint64_t camera_l = 0;
  for (const auto& e : seen.entries) {
    const auto& c = e.counts;
    EXPECT_EQ(c.records, c.valid + c.recovered + c.degraded + c.invalid + c.missing) << e.source;
    if (e.source == "acquisition/camera-L") {
      ++camera_l;
      EXPECT_LE(c.valid, 25u);
    }
  }
  EXPECT_GE(camera_l, 3u);  // periodic and on change
  EXPECT_EQ(loops.assessor.acquisition().records, 53u);
  EXPECT_EQ(loops.assessor.estimation().records, written_states);
  // The repeated deadline misses were counted, not each logged: fewer lines than reports, and a count line.
  std::size_t deadline_lines = 0;
  bool counted = false;
  std::string all;
  for (const auto& line : loops.log) {
    all += line + "\n";
    if (line.rfind("bus rsms/BladeState DEGRADED: deadline missed", 0) != 0) continue;
    ++deadline_lines;
    counted = counted || line.find(") (x") != std::string::npos;
  }
  EXPECT_GE(loops.assessor.blade_state_bus().deadlines_missed(), 3u);
  EXPECT_LT(deadline_lines, loops.assessor.blade_state_bus().deadlines_missed()) << all;
  EXPECT_TRUE(counted) << all;
  EXPECT_EQ(all.find("OK (x"), std::string::npos) << all;       // a run of OK is not an event worth a count
  EXPECT_EQ(all.find("frame rate"), std::string::npos) << all;  // no rate judged on a window not yet full
}

// The rule of a health process on the bus: its camera and trigger units are the acquisition's own report
// (acquisition-self) while the last one was heard within two of the acquisition's windows and records still come;
// else its own verdict from the records. Here the acquisition reports camera-L FAILED twice (window 200 ms) while
// its records say both cameras are fine.
TEST(HealthAssessor, UnitsFollowTheAcquisitionsOwnReportWhileItHoldsAndRecordsComeElseTheRecords) {
  RSMS_VERIFIES("LLR-HLT-012", "HLR-FLT-001");
  OnTheBus b;
  // Records at 35 Hz, both cameras in, for 1.1 s; the acquisition's reports at 0.3 s and 1.0 s.
  const nanoseconds start = kT0 + 300ms;
  nanoseconds first_report{0}, second_report{0};
  for (std::uint64_t k = 0; k < 39; ++k) {
    const nanoseconds trigger = start + static_cast<long>(k) * kPeriod;
    b.record(record(trigger, true), trigger + 22ms);
    const nanoseconds now = trigger + 22ms;
    if (first_report.count() == 0 && now >= start + 300ms) b.report(kCameraLFailed, 200ms, first_report = now);
    if (second_report.count() == 0 && now >= start + 1000ms) b.report(kCameraLFailed, 200ms, second_report = now);
  }
  const nanoseconds records_stopped = b.loops.now;
  b.loops.run_until(records_stopped + 400ms);

  const Seen& seen = b.loops.seen;
  const auto followed = seen.first("acquisition/camera-L", HealthLevel::kFailed, first_report);
  ASSERT_TRUE(followed.has_value());
  EXPECT_EQ(counter(*followed, "from_acquisition"), 1u);
  EXPECT_EQ(followed->reason, "acquisition-self: no frame for 45 ms (timeout 43 ms)");
  EXPECT_LE(followed->at - first_report, 20ms);  // at once, not at the next window
  // Two of its windows (400 ms) without a report: back to the records' verdict (OK).
  const auto fell_back = seen.first("acquisition/camera-L", HealthLevel::kOk, followed->at);
  ASSERT_TRUE(fell_back.has_value());
  EXPECT_EQ(counter(*fell_back, "from_acquisition"), 0u);
  const double held_ms = ms(fell_back->at - first_report);
  EXPECT_GE(held_ms, 400.0 - 10.0);
  EXPECT_LE(held_ms, 400.0 + 100.0);
  // The second report is followed until the records stop: then the records' trigger is STALE, and so is camera-L.
  const auto again = seen.first("acquisition/camera-L", HealthLevel::kFailed, second_report);
  ASSERT_TRUE(again.has_value());
  const auto stale = seen.first("acquisition/camera-L", HealthLevel::kStale, records_stopped);
  ASSERT_TRUE(stale.has_value());
  EXPECT_EQ(counter(*stale, "from_acquisition"), 0u);
  EXPECT_LT(stale->at, second_report + 400ms) << "fell back because the records stopped, not the report aged";
  // camera-R was never reported by the acquisition: its own verdict throughout, never FAILED.
  EXPECT_FALSE(seen.first("acquisition/camera-R", HealthLevel::kFailed, start).has_value());
  for (const auto& e : seen.entries) {
    if (e.source == "acquisition/camera-R") {
      EXPECT_EQ(counter(e, "from_acquisition"), 0u);
    }
  }
}

TEST(HealthAssessor, AReportHeldWhileRecordsStoppedIsFollowedAtTheFirstRecordAgainNotAtTheNextWindow) {
  RSMS_VERIFIES("LLR-HLT-012");
  OnTheBus b;
  // Records at 35 Hz for 0.3 s, none for 0.4 s (four trigger timeouts), then again for 0.3 s. The acquisition
  // reports camera-L FAILED 0.15 s into the gap, to hold for 2 s (window 1 s): not followed while no records
  // come, followed from the first record after the gap.
  auto records_for = [&](nanoseconds first, nanoseconds duration) {
    for (nanoseconds trigger = first; trigger < first + duration; trigger += kPeriod) {
      b.record(record(trigger, true), trigger);
    }
  };
  const nanoseconds start = kT0 + 300ms;
  records_for(start, 300ms);
  const nanoseconds reported = b.loops.now + 150ms;
  b.report(kCameraLFailed, 1000ms, reported);
  const nanoseconds resumed = reported + 250ms;
  records_for(resumed, 300ms);
  b.loops.run_until(b.loops.now + 100ms);

  const auto followed = b.loops.seen.first("acquisition/camera-L", HealthLevel::kFailed, reported);
  ASSERT_TRUE(followed.has_value());
  EXPECT_GE(followed->at, resumed) << "followed while no records came";
  // Within a watchdog tick (5 ms) of the first record again, plus delivery; not at the next window (500 ms).
  EXPECT_LE(followed->at - resumed, 20ms);
}
