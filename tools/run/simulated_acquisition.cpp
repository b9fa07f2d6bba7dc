#include "tools/run/simulated_acquisition.hpp"

#include <stdlib.h>

#include <stdexcept>

namespace rsms::tools {

using namespace std::chrono_literals;

SimulatedAcquisition::SimulatedAcquisition(boost::asio::io_context& io, const SimulatedAcquisitionOptions& o, Sink sink,
                                           acquisition::AcquisitionComponent::LinkEvent link_event)
    : installation_(simulation::default_virtual_installation()), drain_timer_(io) {
  char folder[] = "/tmp/rsms-cameras-XXXXXX";
  if (mkdtemp(folder) == nullptr) throw std::runtime_error("cannot create a folder for the camera ptys in /tmp");
  dir_ = folder;
  const auto t0 = acquisition::AcquisitionComponent::now();
  t0_ = t0;
  const simulation::RotorSpeedProfile profile =
      o.faults ? simulation::speed_profile(*o.faults, o.rpm, o.fault_horizon_s) : simulation::RotorSpeedProfile(o.rpm);
  source_ = std::make_shared<simulation::ProjectedBlobSource>(installation_, o.pattern, o.motion, profile, t0,
                                                              o.noise_px, o.seed);
  if (o.faults) source_->set_fault_plan(o.faults);
  for (int cam = 0; cam < 2; ++cam) {
    simulation::SimulatedCameraConfig c;
    c.camera_id = static_cast<std::uint8_t>(cam);
    c.device_path = (dir_ / (cam == 0 ? "camera-left" : "camera-right")).string();
    c.processing_delay = std::chrono::microseconds(static_cast<std::int64_t>(o.processing_delay_ms * 1000.0));
    c.processing_jitter = 1ms;
    c.faults = {o.byte_error_rate, o.drop_rate, o.seed * 2 + static_cast<std::uint64_t>(cam)};
    simulation::BlobSource blobs =
        o.blob_source ? o.blob_source
                      : simulation::BlobSource([src = source_](const acquisition::Trigger& t, std::uint8_t id,
                                                               acquisition::CameraFrame& f) { (*src)(t, id, f); });
    cameras_[cam] = std::make_unique<simulation::SimulatedCamera>(io, c, std::move(blobs));
  }
  audit_ = std::make_unique<simulation::AcquisitionAudit>(cameras_[0]->log(), cameras_[1]->log());
  acquisition::AcquisitionConfig ac;
  ac.serial_devices = device_paths();
  ac.trigger.triggers_per_rev = 7;
  ac.assembler.blade_id = o.blade_id;
  acquisition_ = std::make_unique<acquisition::AcquisitionComponent>(
      io, ac,
      [this, sink = std::move(sink)](const rsms::StereoCentroids& s) {
        audit_->check(s);
        if (sink) sink(s);
      },
      [this](const acquisition::Trigger& t) {
        for (auto& c : cameras_) c->on_trigger(t);
      },
      std::move(link_event));
  pulses_ = std::make_unique<simulation::RotorPulseSource>(
      io, profile, t0, [this](std::chrono::nanoseconds t) { acquisition_->on_pulse(t); });
}

SimulatedAcquisition::~SimulatedAcquisition() {
  std::error_code ignored;
  std::filesystem::remove_all(dir_, ignored);
}

std::array<std::string, 2> SimulatedAcquisition::device_paths() const {
  return {cameras_[0]->config().device_path, cameras_[1]->config().device_path};
}

void SimulatedAcquisition::start() {
  for (auto& c : cameras_) c->start();
  acquisition_->start();
  pulses_->start();
}

void SimulatedAcquisition::finish(std::function<void()> done, std::chrono::milliseconds drain_limit) {
  if (finishing_) return;
  finishing_ = true;
  pulses_->stop();
  acquisition_->stop_triggers();
  drain_deadline_ = std::chrono::steady_clock::now() + drain_limit;
  drain(std::move(done));
}

void SimulatedAcquisition::drain(std::function<void()> done) {
  drain_timer_.expires_after(10ms);
  drain_timer_.async_wait([this, done = std::move(done)](const boost::system::error_code& ec) mutable {
    if (ec) return;
    acquisition_->read_counters([this, done = std::move(done)](const acquisition::AcquisitionCounters& c) mutable {
      if (c.samples < c.triggers && std::chrono::steady_clock::now() < drain_deadline_) {
        drain(std::move(done));
        return;
      }
      acquisition_->stop([this, done = std::move(done)]() mutable {
        final_counters_ = acquisition_->counters();
        for (auto& cam : cameras_) cam->stop();
        // Let the links and cameras run their posted closes before the caller moves on.
        drain_timer_.expires_after(50ms);
        drain_timer_.async_wait([done = std::move(done)](const boost::system::error_code&) { done(); });
      });
    });
  });
}

}  // namespace rsms::tools
