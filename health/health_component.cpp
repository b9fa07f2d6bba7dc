#include "health/health_component.hpp"

#include "health/systemd_watchdog.hpp"

#include <boost/asio/post.hpp>

#include <utility>

namespace rsms::health {

namespace {

using std::chrono::nanoseconds;

nanoseconds steady_now() {
  return std::chrono::duration_cast<nanoseconds>(std::chrono::steady_clock::now().time_since_epoch());
}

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

SampleStatus from_wire(rsms::sample_status::SampleStatus status) {
  switch (status) {
    case rsms::sample_status::VALID:
      return SampleStatus::kValid;
    case rsms::sample_status::RECOVERED:
      return SampleStatus::kRecovered;
    case rsms::sample_status::DEGRADED:
      return SampleStatus::kDegraded;
    case rsms::sample_status::INVALID:
      return SampleStatus::kInvalid;
    case rsms::sample_status::MISSING:
      break;
  }
  return SampleStatus::kMissing;
}

RecordArrival arrival_of(const rsms::StereoCentroids& record) {
  RecordArrival a;
  a.complete = record.complete();
  a.received = {record.left().received(), record.right().received()};
  a.trigger_time_ns = record.trigger_time_ns();
  a.frame_time_ns = record.frame_bytes_time_ns();
  return a;
}

}  // namespace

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
      assessor_(options),
      observer_(std::move(observer)),
      timer_(strand_),
      tick_timer_(strand_),
      writer_(participant, dds::kHealthStatusTopic) {
  ping_strands_.push_back(strand_);  // the assessor's ping 0: the health loop's own
  // Under a systemd unit with WatchdogSec= the health loop strokes systemd's watchdog (systemd_watchdog.hpp).
  external_ = systemd_watchdog_if_supervised(assessor_.options().watchdogs.stroke_period);
}

HealthComponent::~HealthComponent() = default;

void HealthComponent::watch_strand(const std::string& component, platform::Strand strand) {
  const WatchdogOptions& w = assessor_.options().watchdogs;
  watch_strand(component, std::move(strand), component == "acquisition" ? w.acquisition_ping : w.estimation_ping);
}

void HealthComponent::watch_strand(const std::string& component, platform::Strand strand, PingThresholds thresholds) {
  assessor_.watch_ping(component, thresholds);  // validates warn <= fatal
  ping_strands_.push_back(std::move(strand));
}

void HealthComponent::watch_acquisition(AcquisitionReader reader) { acquisition_reader_ = std::move(reader); }

void HealthComponent::set_external_watchdog(std::unique_ptr<ExternalWatchdog> watchdog) {
  external_ = std::move(watchdog);
}

void HealthComponent::set_event_log(EventLine line) { event_line_ = std::move(line); }

// --- what it is handed: counted on the strand ---------------------------------------------------------------

void HealthComponent::post(rsms::StereoCentroids record) {
  boost::asio::post(strand_, [this, a = arrival_of(record)] { assessor_.record(a, steady_now()); });
}

void HealthComponent::post(rsms::BladeState state) {
  boost::asio::post(strand_, [this, status = from_wire(state.status()), latency = state.host_latency_ns()] {
    assessor_.sample(status, latency, steady_now());
  });
}

void HealthComponent::post(const AcquisitionSnapshot& s) {
  boost::asio::post(strand_, [this, s] { assessor_.snapshot(s); });
}

void HealthComponent::subscribe(dds::DdsParticipant& participant,
                                std::function<void(const std::string&)> on_bus_change) {
  on_bus_change_ = std::move(on_bus_change);
  assessor_.take_acquisition_reports();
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
                                                             acquisition_report(h);
                                                           });
                                                         },
                                                         {}});
}

void HealthComponent::acquisition_report(const rsms::HealthStatus& h) {
  const nanoseconds now = steady_now();
  nanoseconds window{0};
  for (const auto& c : h.counters()) {
    if (c.name() == "window_ms" && c.value() > 0) window = std::chrono::milliseconds(c.value());
  }
  const bool taken = assessor_.acquisition_report(h.unit_name().to_string(),
                                                  {from_wire(h.state()), h.reason().to_string()}, window, now);
  if (taken && running_) publish(assessor_.assess(now));  // the fast signal is passed on at once, not at the tick
}

void HealthComponent::bus_event(const dds::BusEvent& event, const std::string& writer_name) {
  const nanoseconds now = steady_now();
  BusReport report;
  switch (event.kind) {
    case dds::BusEvent::Kind::kDeadlineMissed:
      report.kind = BusReport::Kind::kDeadlineMissed;
      break;
    case dds::BusEvent::Kind::kSampleLost:
      report.kind = BusReport::Kind::kSampleLost;
      break;
    case dds::BusEvent::Kind::kLivelinessRecovered:
      report.kind = BusReport::Kind::kLivelinessRecovered;
      break;
    case dds::BusEvent::Kind::kLivelinessLost:
      report.kind = BusReport::Kind::kLivelinessLost;
      break;
    case dds::BusEvent::Kind::kWriterUnmatched:
      report.kind = BusReport::Kind::kWriterUnmatched;
      break;
    case dds::BusEvent::Kind::kWriterMatched:
      return;
  }
  report.topic = event.topic == dds::kBladeStateTopic.topic_name ? BusTopic::kBladeState : BusTopic::kStereoCentroids;
  report.writer = event.writer;
  report.writer_name = writer_name;
  report.total_lost = static_cast<std::uint64_t>(event.count);
  const BusReportResult result = assessor_.bus_report(report, now);
  log(result.log);
  if (result.liveliness_change && on_bus_change_) on_bus_change_(*result.liveliness_change);
  // A change is published at once, not at the end of the window.
  if (running_) publish(assessor_.assess(now));
}

// --- the loops ----------------------------------------------------------------------------------------------

void HealthComponent::start() {
  boost::asio::post(strand_, [this] {
    if (running_) return;
    running_ = true;
    assessor_.start(steady_now());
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
  timer_.expires_after(assessor_.options().window);
  timer_.async_wait([this](const boost::system::error_code& ec) {
    if (ec || !running_) return;
    publish(assessor_.close_window(steady_now()));
    schedule();
  });
}

void HealthComponent::schedule_tick() {
  tick_timer_.expires_after(assessor_.options().watchdogs.tick);
  tick_timer_.async_wait([this](const boost::system::error_code& ec) {
    if (ec || !running_) return;
    tick();
    schedule_tick();
  });
}

// Each strand answers its ping on itself, stamping the time it ran; the answer comes back to this strand.
void HealthComponent::tick() {
  const nanoseconds now = steady_now();
  for (const auto& [i, key] : assessor_.pings_due(now)) {
    boost::asio::post(ping_strands_[i], [this, i = i, key = key] {
      const nanoseconds answered_at = steady_now();
      boost::asio::post(strand_, [this, i, key, answered_at] { assessor_.ping_answered(i, key, answered_at); });
    });
  }
  if (acquisition_reader_ && assessor_.read_due(now)) {
    acquisition_reader_([this](const AcquisitionSnapshot& s) { post(s); });
  }
  publish(assessor_.tick(now));
  if (external_ && assessor_.stroke_due(now)) {
    const bool ok = external_->stroke();
    assessor_.stroked(ok, ok ? std::string() : external_->last_error());
  }
}

// --- publication --------------------------------------------------------------------------------------------

void HealthComponent::log(const std::vector<std::string>& lines) const {
  if (!event_line_) return;
  for (const auto& line : lines) event_line_(line);
}

void HealthComponent::publish(const HealthAssessment& assessment) {
  for (const UnitReport& unit : assessment.publish) {
    log(unit.log);
    rsms::HealthStatus h;
    h.component_name(unit.component);
    h.unit_name(unit.name);
    h.seq_no(seq_[unit.unit]++);
    h.time_ns(assessment.time.count());
    h.state(to_wire(unit.assessment.level));
    std::string reason = unit.assessment.reason;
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
  log(assessment.log);
}

}  // namespace rsms::health
