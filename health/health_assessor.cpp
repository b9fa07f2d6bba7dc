#include "health/health_assessor.hpp"

#include <algorithm>
#include <stdexcept>

namespace rsms::health {

namespace {

using std::chrono::nanoseconds;

// A time a record carries, when it is on this host's steady clock; else the time it was handled (a record
// from another host, or one without times).
nanoseconds plausible(std::int64_t record_ns, nanoseconds now) {
  const nanoseconds t{record_ns};
  const nanoseconds off = t > now ? t - now : now - t;
  return record_ns > 0 && off < std::chrono::seconds(1) ? t : now;
}

std::uint64_t whole_ms(nanoseconds d) {
  return static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::milliseconds>(d).count());
}

}  // namespace

const char* unit_name(Unit u) {
  switch (u) {
    case Unit::kCameraL:
      return "camera-L";
    case Unit::kCameraR:
      return "camera-R";
    case Unit::kTrigger:
      return "trigger";
    case Unit::kAcquisition:
    case Unit::kEstimation:
    case Unit::kHealth:
      break;
  }
  return "";
}

HealthAssessor::HealthAssessor(HealthComponentOptions options)
    : options_(options),
      trigger_watchdog_("trigger", options_.watchdogs.trigger_timeout, false),
      camera_watchdogs_{ArrivalWatchdog("frame", options_.watchdogs.frame_timeout, true),
                        ArrivalWatchdog("frame", options_.watchdogs.frame_timeout, true)},
      blade_state_bus_("rsms/BladeState", options_.window),
      centroids_bus_("rsms/StereoCentroids", options_.window),
      camera_windows_{SlidingWindow<CameraCounts>(options_.window, 20),
                      SlidingWindow<CameraCounts>(options_.window, 20)},
      estimation_sliding_(options_.window, 20) {
  if (options_.window.count() <= 0) throw std::invalid_argument("health window must be > 0 ms");
  if (options_.watchdogs.tick.count() <= 0 || options_.watchdogs.ping_period.count() <= 0 ||
      options_.watchdogs.stroke_period.count() <= 0) {
    throw std::invalid_argument("health watchdog tick, ping period and stroke period must be > 0 ms");
  }
  assess_window({}, options_.thresholds);  // refuses degraded > failed before anything runs
  validate(options_.watchdogs.acquisition_ping, "ping_acquisition_warn_s", "ping_acquisition_fatal_s");
  validate(options_.watchdogs.estimation_ping, "ping_estimation_warn_s", "ping_estimation_fatal_s");
  validate(options_.cameras);
  validate(options_.estimation);
  pings_.emplace_back("health", options_.watchdogs.health_ping);
}

std::size_t HealthAssessor::watch_ping(const std::string& component, PingThresholds thresholds) {
  pings_.emplace_back(component, thresholds);  // validates warn <= fatal
  return pings_.size() - 1;
}

// --- what it is handed ------------------------------------------------------------------------------------

void HealthAssessor::record(const RecordArrival& record, nanoseconds now) {
  ++acquisition_.records;
  ++(record.complete ? acquisition_.paired : acquisition_.missing);
  centroids_bus_.data(now);
  last_record_at_ = now;
  const nanoseconds trigger_time = plausible(record.trigger_time_ns, now);
  const nanoseconds frame_time = plausible(record.frame_time_ns, now);
  trigger_watchdog_.arrived(trigger_time);
  if (!first_trigger_at_) first_trigger_at_ = now;
  for (int c = 0; c < 2; ++c) {
    CameraCounts& counts = camera_counts_[c];
    ++counts.triggers;
    if (record.received[c]) {
      ++counts.frames;
      camera_watchdogs_[c].arrived(frame_time);
    } else {
      ++counts.missing;
      camera_watchdogs_[c].demanded(trigger_time);  // a trigger closed without this camera's frame
    }
  }
}

void HealthAssessor::sample(SampleStatus status, std::int64_t host_latency_ns, nanoseconds now) {
  ++estimation_.records;
  ++estimation_counts_.samples;
  blade_state_bus_.data(now);
  const double latency_ms = static_cast<double>(host_latency_ns) / 1.0e6;
  if (latency_ms > latency_max_ms_) latency_max_ms_ = latency_ms;
  switch (status) {
    case SampleStatus::kValid:
      ++estimation_.valid;
      break;
    case SampleStatus::kRecovered:
      ++estimation_.recovered;
      ++estimation_counts_.recovered;
      break;
    case SampleStatus::kDegraded:
      ++estimation_.degraded;
      break;
    case SampleStatus::kInvalid:
      ++estimation_.invalid;
      break;
    case SampleStatus::kMissing:
      ++estimation_.missing;
      break;
  }
}

// The fast path of the frame and trigger watchdogs: a counter that moved since the last snapshot is an arrival
// at the snapshot's time; triggers that moved are a demand on both cameras.
void HealthAssessor::snapshot(const AcquisitionSnapshot& s) {
  read_outstanding_ = false;
  if (last_snapshot_) {
    if (s.triggers > last_snapshot_->triggers) {
      trigger_watchdog_.arrived(s.time);
      if (!first_trigger_at_) first_trigger_at_ = s.time;
      for (auto& camera : camera_watchdogs_) camera.demanded(s.time);
    }
    for (int c = 0; c < 2; ++c) {
      if (s.cameras[c].frames > last_snapshot_->cameras[c].frames) camera_watchdogs_[c].arrived(s.time);
      camera_counts_[c].crc_rejects = s.cameras[c].crc_rejects;
    }
  } else {  // the first snapshot: what has arrived so far arrived now
    if (s.triggers > 0) {
      trigger_watchdog_.arrived(s.time);
      if (!first_trigger_at_) first_trigger_at_ = s.time;
    }
    for (int c = 0; c < 2; ++c) {
      if (s.cameras[c].frames > 0) camera_watchdogs_[c].arrived(s.time);
      camera_counts_[c].crc_rejects = s.cameras[c].crc_rejects;
    }
  }
  last_snapshot_ = s;
}

BusReportResult HealthAssessor::bus_report(const BusReport& report, nanoseconds now) {
  BusReportResult out;
  const std::string& writer = report.writer;
  const std::string& name = report.writer_name;
  const std::string label = writer.empty() ? std::string() : (name.empty() ? writer : name + " (" + writer + ")");
  const bool blade_state = report.topic == BusTopic::kBladeState;
  BusMonitor& bus = blade_state ? blade_state_bus_ : centroids_bus_;
  switch (report.kind) {
    case BusReport::Kind::kDeadlineMissed:
      bus.deadline_missed(label, now);
      break;
    case BusReport::Kind::kSampleLost:
      bus.samples_lost(label, report.total_lost, now);
      break;
    case BusReport::Kind::kLivelinessRecovered:
      if (blade_state) out.liveliness_change = blade_state_writers_.alive(writer, name);
      break;
    case BusReport::Kind::kLivelinessLost:
      if (blade_state) out.liveliness_change = blade_state_writers_.lost(writer, name);
      break;
    case BusReport::Kind::kWriterUnmatched:
      if (blade_state) out.liveliness_change = blade_state_writers_.left(writer, name);
      break;
  }
  if (report.kind == BusReport::Kind::kDeadlineMissed || report.kind == BusReport::Kind::kSampleLost) {
    // Each report is an event of the health log: the repeats of a stopped stream are counted, not re-logged.
    const Assessment a = bus.assess(now);
    out.log = event_log_.record("bus " + bus.topic(), a);
  }
  return out;
}

// Held for two of the acquisition's windows (it publishes every unit once per window): one periodic publication
// may be lost before this component falls back to its own verdict from the records.
bool HealthAssessor::acquisition_report(const std::string& name, const Assessment& reported, nanoseconds window,
                                        nanoseconds now) {
  for (const Unit u : kUnits) {
    if (!acquisition_unit(u) || name != unit_name(u)) continue;
    Report& r = reports_[u];
    r.assessment = reported;
    r.valid_until = now + 2 * (window.count() > 0 ? window : nanoseconds(options_.window));
    r.heard = true;
    return true;
  }
  return false;
}

// --- the loops ----------------------------------------------------------------------------------------------

void HealthAssessor::start(nanoseconds now) {
  started_at_ = now;
  acquisition_before_ = acquisition_;
  estimation_before_ = estimation_;
}

std::vector<std::pair<std::size_t, std::uint64_t>> HealthAssessor::pings_due(nanoseconds now) {
  std::vector<std::pair<std::size_t, std::uint64_t>> due;
  for (std::size_t i = 0; i < pings_.size(); ++i) {
    if (const auto key = pings_[i].due(now, options_.watchdogs.ping_period)) due.emplace_back(i, *key);
  }
  return due;
}

void HealthAssessor::ping_answered(std::size_t index, std::uint64_t key, nanoseconds at) {
  pings_.at(index).answered(key, at);
}

bool HealthAssessor::read_due(nanoseconds now) {
  if (read_outstanding_) return false;
  read_outstanding_ = true;
  read_posted_ = now;
  return true;
}

bool HealthAssessor::stroke_due(nanoseconds now) {
  if (now - last_stroke_ < options_.watchdogs.stroke_period) return false;
  for (const auto& ping : pings_) {
    if (!ping.within_fatal(now)) return false;  // a hung component: no stroke, the external watchdog acts
  }
  last_stroke_ = now;
  return true;
}

void HealthAssessor::stroked(bool ok, const std::string& error) {
  if (ok) {
    ++strokes_;
  } else {
    ++stroke_failures_;
    stroke_error_ = error;
  }
}

HealthAssessment HealthAssessor::tick(nanoseconds now) {
  for (int c = 0; c < 2; ++c) camera_windows_[c].update(now, camera_counts_[c]);
  estimation_sliding_.update(now, estimation_counts_, latency_max_ms_);
  latency_max_ms_ = 0.0;
  return assess(now, false);
}

WindowCounts HealthAssessor::acquisition_window() const {
  const ComponentCounts& a = acquisition_;
  const ComponentCounts& b = acquisition_before_;
  return {a.records - b.records, a.paired - b.paired, a.missing - b.missing, 0};
}

// Acquisition answers for MISSING records, estimation for INVALID samples (a sample MISSING for lack of data is
// the acquisition's loss, not the estimation's).
WindowCounts HealthAssessor::estimation_window() const {
  const ComponentCounts& e = estimation_;
  const ComponentCounts& b = estimation_before_;
  return {e.records - b.records, (e.valid + e.recovered + e.degraded) - (b.valid + b.recovered + b.degraded), 0,
          e.invalid - b.invalid};
}

HealthAssessment HealthAssessor::close_window(nanoseconds now) {
  ++windows_;
  const WindowCounts a = acquisition_window();
  const WindowCounts e = estimation_window();
  // Each component's last window level feeds the hysteresis of the next.
  acquisition_window_ = assess_window(a, options_.thresholds, acquisition_level_);
  estimation_window_ = assess_window(e, options_.thresholds, estimation_level_);
  acquisition_level_ = acquisition_window_.level;
  estimation_level_ = estimation_window_.level;
  acquisition_window_records_ = a.triggers;
  estimation_window_records_ = e.triggers;
  HealthAssessment out = assess(now, true);
  out.log = event_log_.flush();
  acquisition_before_ = acquisition_;
  estimation_before_ = estimation_;
  return out;
}

// --- the judgement ------------------------------------------------------------------------------------------

Assessment HealthAssessor::ping_assessment(const std::string& component, nanoseconds now) const {
  Assessment out{HealthLevel::kOk, ""};
  for (const auto& ping : pings_) {
    if (ping.component() == component) out = worse_of(out, ping.assess(now));
  }
  return out;
}

// A camera's frame watchdog, confirmed by the other camera: one camera is stalled when the other has delivered
// a frame since (by more than a third of the frame timeout: frames of one trigger come together); both silent is
// a host that reads late (a loaded machine delays both links alike) until twice the timeout, then both cameras
// are reported.
Assessment HealthAssessor::camera_stall(int c, nanoseconds now) const {
  const ArrivalWatchdog& mine = camera_watchdogs_[c];
  const ArrivalWatchdog& other = camera_watchdogs_[1 - c];
  Assessment a = mine.assess(now);
  if (a.level == HealthLevel::kOk) return a;
  const auto my_last = mine.last_arrival();
  const auto other_last = other.last_arrival();
  const bool other_since = other_last && (!my_last || *other_last > *my_last + options_.watchdogs.frame_timeout / 3);
  if (other_since) return a;
  if (mine.silent_for(now) > 2 * options_.watchdogs.frame_timeout &&
      other.silent_for(now) > 2 * options_.watchdogs.frame_timeout) {
    return {a.level, a.reason + ", nor from the other camera", ReasonCode::kCamerasSilent};
  }
  return {HealthLevel::kOk, ""};
}

// acquisition: the last window's loss, its ping, the StereoCentroids stream on the bus.
void HealthAssessor::assess_acquisition(UnitReport& r, nanoseconds now) const {
  r.assessment =
      worse_of(worse_of(acquisition_window_, ping_assessment("acquisition", now)), centroids_bus_.assess(now));
  r.counts = acquisition_;
  r.counts.valid = acquisition_.paired;  // triggers = paired + missing
  r.counters = {{"window_records", acquisition_window_records_},
                {"paired", acquisition_.paired},
                {"deadlines_missed", centroids_bus_.deadlines_missed()},
                {"samples_lost", centroids_bus_.samples_lost()}};
}

// estimation: the last window's INVALID share, the writers' liveliness, its ping, the BladeState stream, and the
// RECOVERED share and host latency over the sliding window.
void HealthAssessor::assess_estimation_unit(UnitReport& r, nanoseconds now) {
  const EstimationCounts& eb = estimation_sliding_.empty() ? estimation_counts_ : estimation_sliding_.base();
  const EstimationWindow ew{estimation_counts_.samples - eb.samples, estimation_counts_.recovered - eb.recovered,
                            std::max(estimation_sliding_.max(), latency_max_ms_)};
  const WindowThresholds& t = options_.thresholds;
  r.assessment =
      worse_of(worse_of(worse_of(estimation_window_, blade_state_writers_.assessment()),
                        worse_of(ping_assessment("estimation", now), blade_state_bus_.assess(now))),
               assess_estimation(ew, options_.estimation, t.hysteresis_fraction, t.min_triggers, estimation_levels_));
  r.counts = estimation_;
  r.counters = {{"window_records", estimation_window_records_},
                {"deadlines_missed", blade_state_bus_.deadlines_missed()},
                {"samples_lost", blade_state_bus_.samples_lost()},
                {"writers_alive", blade_state_writers_.alive_count()},
                {"worst_latency_us", static_cast<std::uint64_t>(ew.worst_latency_ms * 1000.0)}};
}

// health: its own loop's ping and the external watchdog (an error is reported once).
void HealthAssessor::assess_health(UnitReport& r, nanoseconds now) {
  r.assessment = ping_assessment("health", now);
  if (stroke_failures_ != 0 && !stroke_error_.empty()) {
    r.assessment = worse_of(
        r.assessment, {HealthLevel::kDegraded, "external watchdog: " + stroke_error_, ReasonCode::kExternalWatchdog});
    stroke_error_.clear();
  }
  r.counters = {{"strokes", strokes_}, {"stroke_failures", stroke_failures_}};
  for (const auto& ping : pings_) {
    if (ping.component() != "health") continue;
    r.counters.push_back({"pings", ping.sent()});
    r.counters.push_back({"late_pings", ping.late_answers()});
    r.counters.push_back(
        {"worst_ping_us", static_cast<std::uint64_t>(
                              std::chrono::duration_cast<std::chrono::microseconds>(ping.worst_delay()).count())});
  }
}

// trigger: nothing for the trigger timeout is STALE (the source has gone quiet).
void HealthAssessor::assess_trigger(UnitReport& r, nanoseconds now) const {
  if (trigger_watchdog_.arrivals() == 0) {
    if (now - started_at_ > options_.watchdogs.trigger_timeout) {
      r.assessment = {HealthLevel::kStale, "no trigger since start", ReasonCode::kNoTriggerSinceStart};
    }
  } else {
    r.assessment = trigger_watchdog_.assess(now);
  }
  r.counts.records = acquisition_.records;
  r.counts.valid = acquisition_.paired;
  r.counts.missing = acquisition_.missing;
  r.counters = {{"triggers_seen", trigger_watchdog_.arrivals()}};
}

// A camera: the frame watchdog and the monitors over the sliding window; no evidence (the trigger STALE, or the
// acquisition's counters not coming) is STALE.
void HealthAssessor::assess_camera_unit(int c, UnitReport& r, const Assessment& trigger, nanoseconds now) {
  const WindowThresholds& t = options_.thresholds;
  const CameraCounts& now_counts = camera_counts_[c];
  const CameraCounts& base = camera_windows_[c].empty() ? now_counts : camera_windows_[c].base();
  const nanoseconds span = camera_windows_[c].span(now);
  CameraWindow w;
  w.seconds = std::chrono::duration<double>(span).count();
  w.triggers = now_counts.triggers - base.triggers;
  w.frames = now_counts.frames - base.frames;
  w.missing = now_counts.missing - base.missing;
  w.crc_rejects = now_counts.crc_rejects >= base.crc_rejects ? now_counts.crc_rejects - base.crc_rejects : 0;
  // Full: the window has seen triggers over its whole span (not at the start of a run, or a rotor that just
  // started), so that a rate over it means something.
  w.full = span * 10 >= options_.window * 9 && first_trigger_at_ && now - *first_trigger_at_ >= options_.window;
  Assessment a = worse_of(camera_stall(c, now),
                          assess_camera(w, options_.cameras, t.hysteresis_fraction, t.min_triggers, camera_levels_[c]));
  const bool counters_stale = read_outstanding_ && now - read_posted_ > options_.watchdogs.frame_timeout;
  if (a.level != HealthLevel::kFailed) {
    if (counters_stale) {
      a = {HealthLevel::kStale,
           "no counters from acquisition for " + std::to_string(whole_ms(now - read_posted_)) + " ms",
           ReasonCode::kCountersStale};
    } else if (trigger.level == HealthLevel::kStale) {
      a = worse_of(a, trigger);
    }
  }
  r.assessment = a;
  r.counts.records = now_counts.triggers;
  r.counts.valid = now_counts.frames;  // triggers = frames received + triggers without this camera's frame
  r.counts.missing = now_counts.missing;
  r.counters = {{"window_frames", w.frames},
                {"window_triggers", w.triggers},
                {"crc_rejects", now_counts.crc_rejects},
                {"silent_ms", whole_ms(camera_watchdogs_[c].silent_for(now))}};
}

// The acquisition's own report of a unit wins over the records' (slower) verdict while it holds and records still
// come (one arrived within the trigger timeout: an acquisition gone silent is judged from here again).
void HealthAssessor::follow(UnitReport& r, bool records_come, nanoseconds now) const {
  const Report& report = reports_[r.unit];
  const bool follow = report.heard && now <= report.valid_until && records_come;
  r.counters.push_back({"from_acquisition", follow ? 1 : 0});
  if (!follow) return;
  const Assessment& a = report.assessment;
  r.assessment = {a.level, a.reason.empty() ? std::string() : std::string(kAcquisitionSelf) + ": " + a.reason};
}

HealthAssessment HealthAssessor::assess(nanoseconds now, bool periodic) {
  const bool all = options_.publication == Publication::kAll;
  PerUnit<UnitReport> r;
  for (const Unit u : kUnits) {
    r[u].unit = u;
    r[u].component = acquisition_unit(u)       ? (all ? "acquisition" : kAcquisitionSelf)
                     : u == Unit::kAcquisition ? "acquisition"
                     : u == Unit::kEstimation  ? "estimation"
                                               : "health";
    r[u].name = unit_name(u);
  }
  assess_acquisition(r[Unit::kAcquisition], now);
  assess_estimation_unit(r[Unit::kEstimation], now);
  assess_health(r[Unit::kHealth], now);
  assess_trigger(r[Unit::kTrigger], now);
  for (int c = 0; c < 2; ++c) assess_camera_unit(c, r[camera_unit(c)], r[Unit::kTrigger].assessment, now);

  // The records' arrival, not their trigger times: with a camera stalled a record closes 60 ms after its trigger.
  const bool records_come = last_record_at_ && now - *last_record_at_ <= options_.watchdogs.trigger_timeout;
  for (const Unit u : kUnits) {
    if (!acquisition_unit(u)) continue;
    if (all && takes_reports_) {
      follow(r[u], records_come, now);
    } else if (!all) {
      r[u].counters.push_back({"window_ms", static_cast<std::uint64_t>(options_.window.count())});
    }
  }

  // Periodic: every unit, component-level first (acquisition, estimation), then the rest. On change: a unit
  // never published counts as OK. In the acquisition's own process only its units.
  HealthAssessment out;
  out.time = now;
  for (const Unit u : kUnits) {
    if (!all && !acquisition_unit(u)) continue;
    UnitReport& report = r[u];
    const Assessment& a = report.assessment;
    EventKey key = event_key(a);
    if (!periodic && key == published_[u]) continue;  // the same event: its numbers alone changed
    const std::string source = report.component + (report.name.empty() ? "" : "/" + report.name);
    report.log = event_log_.record(source, a);
    published_[u] = std::move(key);
    out.publish.push_back(std::move(report));
  }
  return out;
}

}  // namespace rsms::health
