#include "flight/flight_chain.hpp"

#include <sstream>
#include <utility>

#include "components/estimation/calibration_file.hpp"
#include "components/estimation/target_file.hpp"
#include "flight/deployment_links.hpp"
#include "health/acquisition_reader.hpp"
#include "platform/dds/topics.hpp"

namespace rsms::deployment {

namespace {

bool runs_acquisition(Role r) { return r == Role::all || r == Role::acquisition; }
bool runs_estimation(Role r) { return r == Role::all || r == Role::estimation_primary || r == Role::estimation_backup; }
bool runs_health(Role r) { return r == Role::all || r == Role::health; }

// The trigger link's known latency: a report is sent once its trigger has fired and arrives when its last byte has,
// one frame time later on a serial line. On UDP the datagram's time on the wire is negligible against it.
std::chrono::nanoseconds trigger_link_latency(const LinkSettings& link) {
  return link.kind == LinkKind::serial
             ? acquisition::serial_frame_time(static_cast<std::uint32_t>(acquisition::kTriggerFrameBytes), link.baud)
             : std::chrono::nanoseconds::zero();
}

}  // namespace

struct FlightChain::Blade {
  int blade_id = 0;
  std::unique_ptr<acquisition::AcquisitionComponent> acquisition;
  std::unique_ptr<estimation::EstimationComponent> estimation;
  std::optional<acquisition::AcquisitionCounters> final_acquisition;  // taken in stop()'s chain
};

FlightChain::FlightChain(platform::Runtime& runtime, dds::DdsParticipant& participant, const DeploymentConfig& config,
                         Role role)
    : runtime_(runtime), config_(config), role_(role) {
  if (runs_health(role_)) {
    health_ = std::make_unique<health::HealthComponent>(runtime_.make_strand(), participant,
                                                        config_.health.component_options());
    if (role_ == Role::health) health_->subscribe(participant);
  }
  if (runs_acquisition(role_)) {
    centroids_writer_ =
        std::make_unique<dds::TypedWriter<StereoCentroidsPubSubType>>(participant, dds::kStereoCentroidsTopic);
  }
  for (std::size_t i = 0; i < config_.blades.size(); ++i) {
    auto blade = std::make_unique<Blade>();
    blade->blade_id = config_.blades[i].blade_id;
    if (runs_estimation(role_)) {
      const BladeSettings& b = config_.blades[i];
      estimation::EstimationStage stage(
          estimation::SampleEstimator(estimation::load_calibration(b.calibration), estimation::load_target(b.target)),
          config_.triggers_per_rev);
      estimation::EstimationComponent::Observers observers;
      if (health_) observers.on_state = [h = health_.get()](const BladeState& s) { h->post(s); };
      const platform::Strand strand = runtime_.make_strand();
      blade->estimation = std::make_unique<estimation::EstimationComponent>(
          strand, participant, std::move(stage),
          role_ == Role::estimation_backup ? estimation::EstimationRole::kBackup : estimation::EstimationRole::kPrimary,
          std::move(observers));
      if (health_) health_->watch_strand("estimation", strand);
    }
    if (runs_acquisition(role_)) {
      Blade* raw = blade.get();
      blade->acquisition = std::make_unique<acquisition::AcquisitionComponent>(
          runtime_.context(), acquisition_config(config_, i), [this, raw](const StereoCentroids& s) {
            // On the acquisition's strand: on the bus, and straight to this blade's estimation in this process.
            const bool written = centroids_writer_->write(s);
            if (raw->estimation) raw->estimation->post(s);
            if (health_) health_->post(s);
            const std::lock_guard lock(counters_mutex_);
            if (written) ++centroids_published_;
          });
      if (health_) {
        health_->watch_strand("acquisition", blade->acquisition->strand());
        health_->watch_acquisition(health::acquisition_reader(*blade->acquisition));
      }
    }
    blades_.push_back(std::move(blade));
  }
  if (role_ != Role::all && runs_estimation(role_)) {
    // Estimation in its own process: one reader, each sample to its blade's estimation.
    centroids_reader_ = std::make_unique<dds::TypedReader<StereoCentroidsPubSubType>>(
        participant, dds::kStereoCentroidsTopic,
        dds::TypedReader<StereoCentroidsPubSubType>::Handlers{[this](StereoCentroids&& s) {
                                                                for (auto& b : blades_) {
                                                                  if (b->blade_id != s.blade_id()) continue;
                                                                  b->estimation->post(std::move(s));
                                                                  return;
                                                                }
                                                                const std::lock_guard lock(counters_mutex_);
                                                                ++centroids_of_no_blade_;
                                                              },
                                                              {}});
  }
  if (runs_acquisition(role_)) {
    acquisition::ReportedTriggerConfig rc;
    rc.triggers_per_rev = config_.triggers_per_rev;
    rc.link_latency = trigger_link_latency(config_.trigger);
    converter_ = std::make_unique<acquisition::ReportedTriggerConverter>(rc);
    trigger_input_ = std::make_unique<acquisition::LinkTriggerInput>(runtime_.context(), trigger_link_config(config_));
  }
}

FlightChain::~FlightChain() = default;

void FlightChain::on_report(const acquisition::TriggerReport& report) {
  // On the trigger input's strand, under its lock: the converter is used here only.
  const auto arrival = acquisition::AcquisitionComponent::now();
  converter_->on_report(report, arrival, [this](const acquisition::ReportedTrigger& t) {
    for (auto& b : blades_) b->acquisition->on_external_trigger(t.trigger);
  });
}

void FlightChain::start() {
  for (auto& b : blades_) {
    if (b->acquisition) b->acquisition->start();
  }
  if (health_) health_->start();
  // The trigger input last: its first trigger must find every acquisition accepting triggers (start() is posted to
  // each acquisition's strand before any trigger can be).
  if (trigger_input_) trigger_input_->start([this](const acquisition::TriggerReport& r) { on_report(r); });
}

void FlightChain::stop_acquisitions(std::size_t i, std::function<void()> done) {
  while (i < blades_.size() && !blades_[i]->acquisition) ++i;
  if (i == blades_.size()) {
    done();
    return;
  }
  Blade* b = blades_[i].get();
  b->acquisition->stop([this, b, i, done = std::move(done)]() mutable {
    b->final_acquisition = b->acquisition->counters();  // on its strand, after its last record
    stop_acquisitions(i + 1, std::move(done));
  });
}

void FlightChain::finish_estimations(std::size_t i, std::function<void()> done) {
  while (i < blades_.size() && !blades_[i]->estimation) ++i;
  if (i == blades_.size()) {
    done();
    return;
  }
  blades_[i]->estimation->finish(
      [this, i, done = std::move(done)]() mutable { finish_estimations(i + 1, std::move(done)); });
}

void FlightChain::stop(std::function<void()> done) {
  if (trigger_input_) trigger_input_->stop();  // synchronous: no report reaches on_report() after this
  // Each acquisition's last records are posted to its estimation before its stop completes, so the estimations
  // finish after them.
  stop_acquisitions(0, [this, done = std::move(done)]() mutable {
    finish_estimations(0, [this, done = std::move(done)]() mutable {
      if (health_) {
        health_->stop(std::move(done));
      } else {
        done();
      }
    });
  });
}

std::string FlightChain::describe() const {
  std::ostringstream out;
  out << "rsms-flight: role " << to_string(role_);
  if (trigger_input_) out << ", trigger unit on " << trigger_input_->describe();
  out << "\n";
  for (std::size_t i = 0; i < config_.blades.size(); ++i) {
    const BladeSettings& b = config_.blades[i];
    out << "rsms-flight: blade " << b.blade_id;
    if (blades_[i]->acquisition) {
      const auto a = acquisition_config(config_, i);
      if (a.link == acquisition::CameraLinkKind::kSerial) {
        out << " cameras on " << a.serial_devices[0] << " and " << a.serial_devices[1] << " at " << a.baud_rate
            << " baud";
      } else {
        out << " cameras on udp ports " << a.udp[0].port << " and " << a.udp[1].port;
      }
    }
    if (blades_[i]->estimation) out << ", estimation with " << b.calibration << " and " << b.target;
    out << "\n";
  }
  return out.str();
}

FlightCounters FlightChain::counters() const {
  FlightCounters c;
  if (converter_) c.reported = converter_->counters();
  if (trigger_input_) c.trigger_link = trigger_input_->counters();
  for (const auto& b : blades_) {
    if (b->acquisition) c.acquisition.push_back(b->final_acquisition.value_or(b->acquisition->counters()));
    if (b->estimation) c.estimation.push_back(b->estimation->counters());
  }
  const std::lock_guard lock(counters_mutex_);
  c.centroids_published = centroids_published_;
  c.centroids_of_no_blade = centroids_of_no_blade_;
  return c;
}

}  // namespace rsms::deployment
