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

void HealthComponent::subscribe(dds::DdsParticipant& participant) {
  // The DDS threads only hand the samples to the strand.
  centroids_ = std::make_unique<dds::TypedReader<StereoCentroidsPubSubType>>(
      participant, dds::kStereoCentroidsTopic,
      dds::TypedReader<StereoCentroidsPubSubType>::Handlers{[this](rsms::StereoCentroids&& s) { post(std::move(s)); },
                                                            {}});
  states_ = std::make_unique<dds::TypedReader<BladeStatePubSubType>>(
      participant, dds::kBladeStateTopic,
      dds::TypedReader<BladeStatePubSubType>::Handlers{[this](rsms::BladeState&& s) { post(std::move(s)); }, {}});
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

void HealthComponent::judge() {
  ++windows_;
  const ComponentCounts& a = acquisition_;
  const ComponentCounts& e = estimation_;
  // Acquisition answers for MISSING records, estimation for INVALID samples (a sample MISSING for lack of data
  // is the acquisition's loss, not the estimation's).
  publish("acquisition", a,
          WindowCounts{a.records - acquisition_before_.records, a.paired - acquisition_before_.paired,
                       a.missing - acquisition_before_.missing, 0});
  const std::uint64_t usable = e.valid + e.recovered + e.degraded;
  const std::uint64_t usable_before =
      estimation_before_.valid + estimation_before_.recovered + estimation_before_.degraded;
  publish("estimation", e,
          WindowCounts{e.records - estimation_before_.records, usable - usable_before, 0,
                       e.invalid - estimation_before_.invalid});
  acquisition_before_ = acquisition_;
  estimation_before_ = estimation_;
}

void HealthComponent::publish(const char* component, const ComponentCounts& now, const WindowCounts& window) {
  const Assessment assessment = assess_window(window, options_.thresholds);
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
  window_records.value(window.triggers);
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
