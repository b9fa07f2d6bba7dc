#include "health/health_component.hpp"

#include <boost/asio/post.hpp>

#include <stdexcept>

namespace rsms::health {

namespace {
std::int64_t steady_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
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
      options_(options),
      observer_(std::move(observer)),
      timer_(strand_),
      writer_(participant, dds::kHealthStatusTopic) {
  if (options_.window.count() <= 0) throw std::invalid_argument("health window must be > 0 ms");
  assess_window({}, options_.thresholds);  // refuses degraded > failed before anything runs
}

void HealthComponent::post(rsms::StereoCentroids record) {
  boost::asio::post(strand_, [this, complete = record.complete()] {
    ++acquisition_.records;
    ++(complete ? acquisition_.paired : acquisition_.missing);
  });
}

void HealthComponent::post(rsms::BladeState state) {
  boost::asio::post(strand_, [this, status = state.status()] {
    ++estimation_.records;
    switch (status) {
      case rsms::sample_status::VALID:
        ++estimation_.valid;
        break;
      case rsms::sample_status::RECOVERED:
        ++estimation_.recovered;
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

void HealthComponent::subscribe(dds::DdsParticipant& participant,
                                std::function<void(const std::string&)> on_bus_change) {
  on_bus_change_ = std::move(on_bus_change);
  // The DDS threads only hand the samples and events to the strand (naming the writer there is a lookup in
  // the participant's thread-safe directory).
  centroids_ = std::make_unique<dds::TypedReader<StereoCentroidsPubSubType>>(
      participant, dds::kStereoCentroidsTopic,
      dds::TypedReader<StereoCentroidsPubSubType>::Handlers{[this](rsms::StereoCentroids&& s) { post(std::move(s)); },
                                                            {}});
  states_ = std::make_unique<dds::TypedReader<BladeStatePubSubType>>(
      participant, dds::kBladeStateTopic,
      dds::TypedReader<BladeStatePubSubType>::Handlers{
          [this](rsms::BladeState&& s) { post(std::move(s)); },
          [this, &participant](const dds::BusEvent& e) {
            boost::asio::post(strand_, [this, e, name = participant.peer_name(e.writer)] { bus_event(e, name); });
          }});
}

void HealthComponent::start() {
  boost::asio::post(strand_, [this] {
    if (running_) return;
    running_ = true;
    acquisition_before_ = acquisition_;
    estimation_before_ = estimation_;
    schedule();
  });
}

void HealthComponent::stop(std::function<void()> done) {
  boost::asio::post(strand_, [this, done = std::move(done)] {
    running_ = false;
    timer_.cancel();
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
  const Assessment acquisition = assess_window(a, options_.thresholds, acquisition_level_);
  const Assessment estimation = assess_window(e, options_.thresholds, estimation_level_);
  acquisition_level_ = acquisition.level;
  estimation_level_ = estimation.level;
  publish("acquisition", acquisition_, acquisition, a.triggers);
  publish("estimation", estimation_, worse_of(estimation, blade_state_writers_.assessment()), e.triggers);
  acquisition_before_ = acquisition_;
  estimation_before_ = estimation_;
}

void HealthComponent::bus_event(const dds::BusEvent& event, const std::string& writer_name) {
  std::optional<std::string> change;
  switch (event.kind) {
    case dds::BusEvent::Kind::kLivelinessRecovered:
      change = blade_state_writers_.alive(event.writer, writer_name);
      break;
    case dds::BusEvent::Kind::kLivelinessLost:
      change = blade_state_writers_.lost(event.writer, writer_name);
      break;
    case dds::BusEvent::Kind::kWriterUnmatched:
      change = blade_state_writers_.left(event.writer, writer_name);
      break;
    default:  // deadlines and lost samples: issue 7's monitors
      return;
  }
  if (!change) return;
  if (on_bus_change_) on_bus_change_(*change);
  // A loss is published at once, not at the end of the window; a writer back is published at once too. The
  // window assessment is left out: the window is not over.
  if (running_) {
    publish("estimation", estimation_, blade_state_writers_.assessment(), estimation_window().triggers);
  }
}

void HealthComponent::publish(const char* component, const ComponentCounts& now, const Assessment& assessment,
                              std::uint64_t records_in_window) {
  rsms::HealthStatus h;
  h.component_name(component);
  h.unit_name("");
  h.seq_no(seq_++);
  h.time_ns(steady_now_ns());
  h.state(to_wire(assessment.level));
  h.reason(assessment.reason);
  h.triggers(now.records);
  h.valid(now.valid);
  h.recovered(now.recovered);
  h.degraded(now.degraded);
  h.invalid(now.invalid);
  h.missing(now.missing);
  rsms::Counter window_records;
  window_records.name("window_records");
  window_records.value(records_in_window);
  h.counters().push_back(window_records);
  if (now.paired != 0 || std::string(component) == "acquisition") {
    rsms::Counter paired;
    paired.name("paired");
    paired.value(now.paired);
    h.counters().push_back(paired);
  }
  if (writer_.write(h)) ++published_;
  if (observer_) observer_(h);
}

}  // namespace rsms::health
