#include "health/health_component.hpp"

#include <boost/asio/post.hpp>

#include <stdexcept>
#include <utility>

namespace rsms::health {

namespace {

using std::chrono::nanoseconds;

nanoseconds steady_now() {
  return std::chrono::duration_cast<nanoseconds>(std::chrono::steady_clock::now().time_since_epoch());
}

// A time a record carries, when it is on this host's steady clock; else the time it was handled (a record
// from another host, or one without times).
nanoseconds plausible(std::int64_t record_ns, nanoseconds now) {
  const nanoseconds t{record_ns};
  const nanoseconds off = t > now ? t - now : now - t;
  return record_ns > 0 && off < std::chrono::seconds(1) ? t : now;
}

const char* const kCameraUnits[2] = {"camera-L", "camera-R"};

HealthLevel from_wire(rsms::health_state::HealthState state) {
  switch (state) {
    case rsms::health_state::OK:
      return HealthLevel::kOk;
    case rsms::health_state::DEGRADED:
      return HealthLevel::kDegraded;
    case rsms::health_state::FAILED:
      return HealthLevel::kFailed;
    case rsms::health_state::STALE:
      return HealthLevel::kStale;
  }
  return HealthLevel::kStale;
}

// units_[3..5]: the units the acquisition's own process also publishes (kAcquisitionSelf).
constexpr std::size_t kFirstAcquisitionUnit = 3;

}  // namespace

struct HealthComponent::Unit {
  std::string component, name;
  HealthLevel level = HealthLevel::kOk;  // as last published
  std::string signature;                 // its reason without the numbers
  bool published = false;
  std::uint64_t seq = 0;
  // Filled by evaluate() before publish().
  ComponentCounts counts;
  std::vector<std::pair<const char*, std::uint64_t>> counters;
};

rsms::health_state::HealthState to_wire(HealthLevel level) {
  switch (level) {
    case HealthLevel::kOk:
      return rsms::health_state::OK;
    case HealthLevel::kDegraded:
      return rsms::health_state::DEGRADED;
    case HealthLevel::kFailed:
      return rsms::health_state::FAILED;
    case HealthLevel::kStale:
      return rsms::health_state::STALE;
  }
  return rsms::health_state::STALE;
}

HealthComponent::HealthComponent(platform::Strand strand, dds::DdsParticipant& participant,
                                 HealthComponentOptions options, Observer observer)
    : strand_(std::move(strand)),
      options_(options),
      observer_(std::move(observer)),
      timer_(strand_),
      tick_timer_(strand_),
      writer_(participant, dds::kHealthStatusTopic),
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
  ping_strands_.push_back(strand_);
  for (const char* component : {"acquisition", "estimation", "health"}) {
    units_.push_back(std::make_unique<Unit>());
    units_.back()->component = component;
  }
  for (const char* name : {kCameraUnits[0], kCameraUnits[1], "trigger"}) {
    units_.push_back(std::make_unique<Unit>());
    units_.back()->component =
        options_.publication == Publication::kAcquisitionUnits ? kAcquisitionSelf : "acquisition";
    units_.back()->name = name;
  }
}

HealthComponent::~HealthComponent() = default;

void HealthComponent::watch_strand(const std::string& component, platform::Strand strand) {
  watch_strand(component, std::move(strand),
               component == "acquisition" ? options_.watchdogs.acquisition_ping : options_.watchdogs.estimation_ping);
}

void HealthComponent::watch_strand(const std::string& component, platform::Strand strand, PingThresholds thresholds) {
  pings_.emplace_back(component, thresholds);  // validates warn <= fatal
  ping_strands_.push_back(std::move(strand));
}

void HealthComponent::watch_acquisition(AcquisitionReader reader) { acquisition_reader_ = std::move(reader); }

void HealthComponent::set_external_watchdog(std::unique_ptr<ExternalWatchdog> watchdog) {
  external_ = std::move(watchdog);
}

void HealthComponent::set_event_log(EventLine line) { event_line_ = std::move(line); }

// --- what it is handed ------------------------------------------------------------------------------------

void HealthComponent::post(rsms::StereoCentroids record) {
  boost::asio::post(strand_, [this, record = std::move(record)] { count(record, steady_now()); });
}

void HealthComponent::count(const rsms::StereoCentroids& record, nanoseconds now) {
  const bool complete = record.complete();
  ++acquisition_.records;
  ++(complete ? acquisition_.paired : acquisition_.missing);
  centroids_bus_.data(now);
  last_record_at_ = now;
  const nanoseconds trigger_time = plausible(record.trigger_time_ns(), now);
  const nanoseconds frame_time = plausible(record.frame_bytes_time_ns(), now);
  trigger_watchdog_.arrived(trigger_time);
  if (!first_trigger_at_) first_trigger_at_ = now;
  const rsms::CameraCentroids* cameras[2] = {&record.left(), &record.right()};
  for (int c = 0; c < 2; ++c) {
    CameraCounts& counts = camera_counts_[c];
    ++counts.triggers;
    if (cameras[c]->received()) {
      ++counts.frames;
      camera_watchdogs_[c].arrived(frame_time);
    } else {
      ++counts.missing;
      camera_watchdogs_[c].demanded(trigger_time);  // a trigger closed without this camera's frame
    }
  }
}

void HealthComponent::post(rsms::BladeState state) {
  boost::asio::post(strand_, [this, status = state.status(), latency = state.host_latency_ns()] {
    ++estimation_.records;
    ++estimation_counts_.samples;
    blade_state_bus_.data(steady_now());
    const double latency_ms = static_cast<double>(latency) / 1.0e6;
    if (latency_ms > latency_max_ms_) latency_max_ms_ = latency_ms;
    switch (status) {
      case rsms::sample_status::VALID:
        ++estimation_.valid;
        break;
      case rsms::sample_status::RECOVERED:
        ++estimation_.recovered;
        ++estimation_counts_.recovered;
        break;
      case rsms::sample_status::DEGRADED:
        ++estimation_.degraded;
        break;
      case rsms::sample_status::INVALID:
        ++estimation_.invalid;
        break;
      case rsms::sample_status::MISSING:
        ++estimation_.missing;
        break;
    }
  });
}

void HealthComponent::post(const AcquisitionSnapshot& s) {
  boost::asio::post(strand_, [this, s] { snapshot(s); });
}

// The fast path of the frame and trigger watchdogs: a counter that moved since the last snapshot is an arrival
// at the snapshot's time; triggers that moved are a demand on both cameras.
void HealthComponent::snapshot(const AcquisitionSnapshot& s) {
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

void HealthComponent::subscribe(dds::DdsParticipant& participant,
                                std::function<void(const std::string&)> on_bus_change) {
  on_bus_change_ = std::move(on_bus_change);
  // The DDS threads only hand the samples and events to the strand (naming the writer there is a lookup in
  // the participant's thread-safe directory).
  auto on_event = [this, &participant](const dds::BusEvent& e) {
    boost::asio::post(strand_, [this, e, name = participant.peer_name(e.writer)] { bus_event(e, name); });
  };
  centroids_ = std::make_unique<dds::TypedReader<StereoCentroidsPubSubType>>(
      participant, dds::kStereoCentroidsTopic,
      dds::TypedReader<StereoCentroidsPubSubType>::Handlers{[this](rsms::StereoCentroids&& s) { post(std::move(s)); },
                                                            on_event});
  states_ = std::make_unique<dds::TypedReader<BladeStatePubSubType>>(
      participant, dds::kBladeStateTopic,
      dds::TypedReader<BladeStatePubSubType>::Handlers{[this](rsms::BladeState&& s) { post(std::move(s)); }, on_event});
  // The acquisition's own reports of its units (its own writes, and other health processes', are not).
  acquisition_reports_ = std::make_unique<dds::TypedReader<HealthStatusPubSubType>>(
      participant, dds::kHealthStatusTopic,
      dds::TypedReader<HealthStatusPubSubType>::Handlers{[this](rsms::HealthStatus&& h) {
                                                           if (h.component_name() != kAcquisitionSelf) return;
                                                           boost::asio::post(strand_, [this, h = std::move(h)] {
                                                             acquisition_report(h, steady_now());
                                                           });
                                                         },
                                                         {}});
}

// Held for two of the acquisition's windows (it publishes every unit once per window): one periodic publication
// may be lost before this component falls back to its own verdict from the records.
void HealthComponent::acquisition_report(const rsms::HealthStatus& h, nanoseconds now) {
  for (std::size_t i = kFirstAcquisitionUnit; i < units_.size(); ++i) {
    if (h.unit_name() != units_[i]->name) continue;
    nanoseconds window = options_.window;
    for (const auto& c : h.counters()) {
      if (c.name() == "window_ms" && c.value() > 0) window = std::chrono::milliseconds(c.value());
    }
    Report& r = reports_[i - kFirstAcquisitionUnit];
    r.assessment = {from_wire(h.state()), h.reason().to_string()};
    r.valid_until = now + 2 * window;
    r.heard = true;
    if (running_) evaluate(now, false);  // the fast signal is passed on at once, not at the next tick
    return;
  }
}

Assessment HealthComponent::followed(std::size_t index, const Assessment& own, bool records_come, nanoseconds now) {
  const Report& r = reports_[index - kFirstAcquisitionUnit];
  const bool follow = r.heard && now <= r.valid_until && records_come;
  units_[index]->counters.push_back({"from_acquisition", follow ? 1 : 0});
  if (!follow) return own;
  return {r.assessment.level,
          r.assessment.reason.empty() ? std::string() : std::string(kAcquisitionSelf) + ": " + r.assessment.reason};
}

void HealthComponent::bus_event(const dds::BusEvent& event, const std::string& writer_name) {
  const nanoseconds now = steady_now();
  const std::string label = event.writer.empty()
                                ? std::string()
                                : (writer_name.empty() ? event.writer : writer_name + " (" + event.writer + ")");
  const bool blade_state = event.topic == dds::kBladeStateTopic.topic_name;
  BusMonitor& bus = blade_state ? blade_state_bus_ : centroids_bus_;
  std::optional<std::string> change;
  switch (event.kind) {
    case dds::BusEvent::Kind::kDeadlineMissed:
      bus.deadline_missed(label, now);
      break;
    case dds::BusEvent::Kind::kSampleLost:
      bus.samples_lost(label, static_cast<std::uint64_t>(event.count), now);
      break;
    case dds::BusEvent::Kind::kLivelinessRecovered:
      if (blade_state) change = blade_state_writers_.alive(event.writer, writer_name);
      break;
    case dds::BusEvent::Kind::kLivelinessLost:
      if (blade_state) change = blade_state_writers_.lost(event.writer, writer_name);
      break;
    case dds::BusEvent::Kind::kWriterUnmatched:
      if (blade_state) change = blade_state_writers_.left(event.writer, writer_name);
      break;
    case dds::BusEvent::Kind::kWriterMatched:
      return;
  }
  if (event.kind == dds::BusEvent::Kind::kDeadlineMissed || event.kind == dds::BusEvent::Kind::kSampleLost) {
    // Each report is an event of the health log: the repeats of a stopped stream are counted, not re-logged.
    const Assessment a = bus.assess(now);
    for (const auto& line : event_log_.record("bus " + event.topic, a.level, a.reason)) {
      if (event_line_) event_line_(line);
    }
  }
  if (change && on_bus_change_) on_bus_change_(*change);
  // A change is published at once, not at the end of the window.
  if (running_) evaluate(now, false);
}

// --- the loops ----------------------------------------------------------------------------------------------

void HealthComponent::start() {
  boost::asio::post(strand_, [this] {
    if (running_) return;
    running_ = true;
    started_at_ = steady_now();
    acquisition_before_ = acquisition_;
    estimation_before_ = estimation_;
    schedule();
    schedule_tick();
  });
}

void HealthComponent::stop(std::function<void()> done) {
  boost::asio::post(strand_, [this, done = std::move(done)] {
    running_ = false;
    timer_.cancel();
    tick_timer_.cancel();
    if (done) done();
  });
}

void HealthComponent::schedule() {
  timer_.expires_after(options_.window);
  timer_.async_wait([this](const boost::system::error_code& ec) {
    if (ec || !running_) return;
    judge();
    schedule();
  });
}

void HealthComponent::schedule_tick() {
  tick_timer_.expires_after(options_.watchdogs.tick);
  tick_timer_.async_wait([this](const boost::system::error_code& ec) {
    if (ec || !running_) return;
    tick();
    schedule_tick();
  });
}

WindowCounts HealthComponent::acquisition_window() const {
  const ComponentCounts& a = acquisition_;
  const ComponentCounts& b = acquisition_before_;
  return {a.records - b.records, a.paired - b.paired, a.missing - b.missing, 0};
}

// Acquisition answers for MISSING records, estimation for INVALID samples (a sample MISSING for lack of data is
// the acquisition's loss, not the estimation's).
WindowCounts HealthComponent::estimation_window() const {
  const ComponentCounts& e = estimation_;
  const ComponentCounts& b = estimation_before_;
  return {e.records - b.records, (e.valid + e.recovered + e.degraded) - (b.valid + b.recovered + b.degraded), 0,
          e.invalid - b.invalid};
}

void HealthComponent::judge() {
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
  evaluate(steady_now(), true);
  for (const auto& line : event_log_.flush()) {
    if (event_line_) event_line_(line);
  }
  acquisition_before_ = acquisition_;
  estimation_before_ = estimation_;
}

void HealthComponent::tick() {
  const nanoseconds now = steady_now();
  send_pings(now);
  if (acquisition_reader_ && !read_outstanding_) {
    read_outstanding_ = true;
    read_posted_ = now;
    acquisition_reader_([this](const AcquisitionSnapshot& s) { post(s); });
  }
  for (int c = 0; c < 2; ++c) camera_windows_[c].update(now, camera_counts_[c]);
  estimation_sliding_.update(now, estimation_counts_, latency_max_ms_);
  latency_max_ms_ = 0.0;
  evaluate(now, false);
  stroke(now);
}

// Each strand answers its ping on itself, stamping the time it ran; the answer comes back to this strand.
void HealthComponent::send_pings(nanoseconds now) {
  for (std::size_t i = 0; i < pings_.size(); ++i) {
    const std::optional<std::uint64_t> key = pings_[i].due(now, options_.watchdogs.ping_period);
    if (!key) continue;
    boost::asio::post(ping_strands_[i], [this, i, key = *key] {
      const nanoseconds answered_at = steady_now();
      boost::asio::post(strand_, [this, i, key, answered_at] { pings_[i].answered(key, answered_at); });
    });
  }
}

void HealthComponent::stroke(nanoseconds now) {
  if (!external_ || now - last_stroke_ < options_.watchdogs.stroke_period) return;
  for (const auto& ping : pings_) {
    if (!ping.within_fatal(now)) return;  // a hung component: no stroke, the external watchdog acts
  }
  last_stroke_ = now;
  if (external_->stroke()) {
    ++strokes_;
  } else {
    ++stroke_failures_;
    stroke_error_ = external_->last_error();
  }
}

Assessment HealthComponent::ping_assessment(const std::string& component, nanoseconds now) const {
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
Assessment HealthComponent::camera_stall(int c, nanoseconds now) const {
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
    return {a.level, a.reason + ", nor from the other camera"};
  }
  return {HealthLevel::kOk, ""};
}

// --- publication --------------------------------------------------------------------------------------------

void HealthComponent::evaluate(nanoseconds now, bool periodic) {
  const double hysteresis = options_.thresholds.hysteresis_fraction;
  const std::uint64_t min_records = options_.thresholds.min_triggers;
  std::array<Assessment, 6> assessments;
  assessments.fill({HealthLevel::kOk, ""});

  // acquisition: the last window's loss, its ping, the StereoCentroids stream on the bus.
  Unit& acq = *units_[0];
  assessments[0] =
      worse_of(worse_of(acquisition_window_, ping_assessment("acquisition", now)), centroids_bus_.assess(now));
  acq.counts = acquisition_;
  acq.counts.valid = acquisition_.paired;  // triggers = paired + missing
  acq.counters = {{"window_records", acquisition_window_records_},
                  {"paired", acquisition_.paired},
                  {"deadlines_missed", centroids_bus_.deadlines_missed()},
                  {"samples_lost", centroids_bus_.samples_lost()}};

  // estimation: the last window's INVALID share, the writers' liveliness, its ping, the BladeState stream, and
  // the RECOVERED share and host latency over the sliding window.
  Unit& est = *units_[1];
  const EstimationCounts& eb = estimation_sliding_.empty() ? estimation_counts_ : estimation_sliding_.base();
  const EstimationWindow ew{estimation_counts_.samples - eb.samples, estimation_counts_.recovered - eb.recovered,
                            std::max(estimation_sliding_.max(), latency_max_ms_)};
  assessments[1] = worse_of(worse_of(worse_of(estimation_window_, blade_state_writers_.assessment()),
                                     worse_of(ping_assessment("estimation", now), blade_state_bus_.assess(now))),
                            assess_estimation(ew, options_.estimation, hysteresis, min_records, estimation_levels_));
  est.counts = estimation_;
  est.counters = {{"window_records", estimation_window_records_},
                  {"deadlines_missed", blade_state_bus_.deadlines_missed()},
                  {"samples_lost", blade_state_bus_.samples_lost()},
                  {"writers_alive", blade_state_writers_.alive_count()},
                  {"worst_latency_us", static_cast<std::uint64_t>(ew.worst_latency_ms * 1000.0)}};

  // health: its own loop's ping and the external watchdog.
  Unit& self = *units_[2];
  assessments[2] = ping_assessment("health", now);
  if (stroke_failures_ != 0 && !stroke_error_.empty()) {
    assessments[2] = worse_of(assessments[2], {HealthLevel::kDegraded, "external watchdog: " + stroke_error_});
    stroke_error_.clear();
  }
  self.counts = {};
  self.counters = {{"strokes", strokes_}, {"stroke_failures", stroke_failures_}};
  for (const auto& ping : pings_) {
    if (ping.component() == "health") {
      self.counters.push_back({"pings", ping.sent()});
      self.counters.push_back({"late_pings", ping.late_answers()});
      self.counters.push_back(
          {"worst_ping_us", static_cast<std::uint64_t>(
                                std::chrono::duration_cast<std::chrono::microseconds>(ping.worst_delay()).count())});
    }
  }

  // trigger: nothing for the trigger timeout is STALE (the source has gone quiet).
  const bool counters_stale =
      acquisition_reader_ && read_outstanding_ && now - read_posted_ > options_.watchdogs.frame_timeout;
  Unit& trigger = *units_[5];
  if (trigger_watchdog_.arrivals() == 0) {
    if (now - started_at_ > options_.watchdogs.trigger_timeout) {
      assessments[5] = {HealthLevel::kStale, "no trigger since start"};
    }
  } else {
    assessments[5] = trigger_watchdog_.assess(now);
  }
  trigger.counts = {};
  trigger.counts.records = acquisition_.records;
  trigger.counts.valid = acquisition_.paired;
  trigger.counts.missing = acquisition_.missing;
  trigger.counters = {{"triggers_seen", trigger_watchdog_.arrivals()}};

  // cameras: the frame watchdog and the monitors over the sliding window; no evidence is STALE.
  for (int c = 0; c < 2; ++c) {
    Unit& camera = *units_[3 + c];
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
    Assessment a =
        worse_of(camera_stall(c, now), assess_camera(w, options_.cameras, hysteresis, min_records, camera_levels_[c]));
    if (a.level != HealthLevel::kFailed) {
      if (counters_stale) {
        a = {HealthLevel::kStale,
             "no counters from acquisition for " +
                 std::to_string(std::chrono::duration_cast<std::chrono::milliseconds>(now - read_posted_).count()) +
                 " ms"};
      } else if (assessments[5].level == HealthLevel::kStale) {
        a = worse_of(a, assessments[5]);
      }
    }
    assessments[3 + c] = a;
    camera.counts = {};
    camera.counts.records = now_counts.triggers;
    camera.counts.valid = now_counts.frames;  // triggers = frames received + triggers without this camera's frame
    camera.counts.missing = now_counts.missing;
    camera.counters = {
        {"window_frames", w.frames},
        {"window_triggers", w.triggers},
        {"crc_rejects", now_counts.crc_rejects},
        {"silent_ms",
         static_cast<std::uint64_t>(
             std::chrono::duration_cast<std::chrono::milliseconds>(camera_watchdogs_[c].silent_for(now)).count())}};
  }

  // The acquisition's own report of a unit wins over the records' (slower) verdict while it holds and records
  // still come (one arrived within the trigger timeout: an acquisition gone silent is judged from here again).
  // Their arrival, not their trigger times: with a camera stalled a record closes 60 ms after its trigger.
  const bool all = options_.publication == Publication::kAll;
  const bool records_come = last_record_at_ && now - *last_record_at_ <= options_.watchdogs.trigger_timeout;
  for (std::size_t i = kFirstAcquisitionUnit; i < units_.size(); ++i) {
    if (all && acquisition_reports_) {
      assessments[i] = followed(i, assessments[i], records_come, now);
    } else if (!all) {
      units_[i]->counters.push_back({"window_ms", static_cast<std::uint64_t>(options_.window.count())});
    }
  }

  // Periodic: every unit, component-level first (acquisition, estimation), then the rest. On change: a unit
  // never published counts as OK, so nothing is published before the first window unless something is wrong.
  // In the acquisition's own process only its units.
  for (std::size_t i = all ? 0 : kFirstAcquisitionUnit; i < units_.size(); ++i) {
    Unit& unit = *units_[i];
    const Assessment& a = assessments[i];
    const bool changed = a.level != unit.level || reason_signature(a.reason) != unit.signature;
    if (periodic || changed) publish(unit, a, now);
  }
}

void HealthComponent::publish(Unit& unit, const Assessment& assessment, nanoseconds now) {
  const std::string source = unit.component + (unit.name.empty() ? "" : "/" + unit.name);
  for (const auto& line : event_log_.record(source, assessment.level, assessment.reason)) {
    if (event_line_) event_line_(line);
  }
  unit.level = assessment.level;
  unit.signature = reason_signature(assessment.reason);
  unit.published = true;
  rsms::HealthStatus h;
  h.component_name(unit.component);
  h.unit_name(unit.name);
  h.seq_no(unit.seq++);
  h.time_ns(now.count());
  h.state(to_wire(assessment.level));
  std::string reason = assessment.reason;
  if (reason.size() > 256) reason.resize(256);  // string<256> on the wire
  h.reason(reason);
  const ComponentCounts& n = unit.counts;
  h.triggers(n.records);
  h.valid(n.valid);
  h.recovered(n.recovered);
  h.degraded(n.degraded);
  h.invalid(n.invalid);
  h.missing(n.missing);
  for (const auto& [name, value] : unit.counters) {
    rsms::Counter c;
    c.name(name);
    c.value(value);
    h.counters().push_back(c);
  }
  if (writer_.write(h)) ++published_;
  if (observer_) observer_(h);
}

}  // namespace rsms::health
