#pragma once
// The acquisition chain on real pseudo-terminals, for tests: two simulated cameras (ground truth logs), the
// virtual rotor's 1/rev sensor and the acquisition component on one io_context, driven by run_until() with a
// bounded wall-clock deadline. The rotor turns 10x faster than the real one (2930 rpm, 342 triggers/s) so a
// few hundred triggers take about a second; delays and timeouts are scaled with it.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <boost/asio/io_context.hpp>
#include <chrono>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "components/acquisition/acquisition_component.hpp"
#include "simulation/acquisition_audit.hpp"
#include "simulation/projected_blob_source.hpp"
#include "simulation/rotor_pulse_source.hpp"
#include "simulation/simulated_camera.hpp"
#include "simulation/virtual_installation.hpp"

namespace rsms::test {

using namespace std::chrono_literals;

struct ChainOptions {
  double rpm = 2930.0;
  simulation::CameraFaults left_faults{};
  simulation::CameraFaults right_faults{};
  std::chrono::nanoseconds processing_delay = 3ms;
  // Long against the 3 ms processing delay, so a loaded build machine does not make frames late.
  std::chrono::nanoseconds timeout = 150ms;
  std::size_t max_pending = 512;
  std::chrono::milliseconds reopen_interval{20};
};

struct RecordedSample {
  std::uint64_t seq = 0;
  bool complete = false;
  bool left = false, right = false;
  std::string reason;
};

class Chain {
 public:
  explicit Chain(const ChainOptions& o = {}) {
    char templ[] = "/tmp/rsms-chain-XXXXXX";
    dir_ = mkdtemp(templ);
    const auto t0 = acquisition::AcquisitionComponent::now();
    simulation::RotorSpeedProfile profile(o.rpm);
    source_ = std::make_shared<simulation::ProjectedBlobSource>(simulation::default_virtual_installation(),
                                                                estimation::Pattern::C, simulation::BladeMotion{},
                                                                profile, t0, 0.05, 7);
    for (int cam = 0; cam < 2; ++cam) {
      simulation::SimulatedCameraConfig c;
      c.camera_id = static_cast<std::uint8_t>(cam);
      c.device_path = (dir_ / (cam == 0 ? "camera-left" : "camera-right")).string();
      c.processing_delay = o.processing_delay;
      c.faults = cam == 0 ? o.left_faults : o.right_faults;
      cameras_[cam] = std::make_unique<simulation::SimulatedCamera>(
          io, c, [src = source_](const acquisition::Trigger& t, std::uint8_t id, acquisition::CameraFrame& f) {
            (*src)(t, id, f);
          });
      cameras_[cam]->start();
    }
    acquisition::AcquisitionConfig ac;
    ac.serial_devices = {cameras_[0]->config().device_path, cameras_[1]->config().device_path};
    ac.reopen_interval = o.reopen_interval;
    ac.assembler.timeout = o.timeout;
    ac.assembler.max_pending = o.max_pending;
    acquisition_ = std::make_unique<acquisition::AcquisitionComponent>(
        io, ac,
        [this](const rsms::StereoCentroids& s) {
          audit_->check(s);
          samples.push_back(
              {s.seq_no(), s.complete(), s.left().received(), s.right().received(), s.reason().to_string()});
        },
        [this](const acquisition::Trigger& t) {
          for (auto& c : cameras_) c->on_trigger(t);
        },
        [this](int cam, platform::LinkState s, const std::string&) { link_events.emplace_back(cam, s); });
    audit_ = std::make_unique<simulation::AcquisitionAudit>(cameras_[0]->log(), cameras_[1]->log());
    pulses_ = std::make_unique<simulation::RotorPulseSource>(
        io, profile, t0, [this](std::chrono::nanoseconds t) { acquisition_->on_pulse(t); });
  }

  ~Chain() {
    pulses_->stop();
    for (auto& c : cameras_) c->stop();
    bool done = false;
    acquisition_->stop([&] { done = true; });
    run_until([&] { return done; }, 5s);
    io.restart();
    io.run_for(20ms);  // the links' own close handlers
    std::filesystem::remove_all(dir_);
  }

  void start() {
    acquisition_->start();
    pulses_->start();
  }

  // Runs the io_context until `done` or `limit`; returns done().
  bool run_until(const std::function<bool()>& done, std::chrono::steady_clock::duration limit = 20s) {
    const auto deadline = std::chrono::steady_clock::now() + limit;
    while (!done() && std::chrono::steady_clock::now() < deadline) {
      io.restart();
      io.run_for(2ms);
    }
    return done();
  }

  bool run_until_triggers(std::uint64_t n) {
    return run_until([&] { return acquisition_->counters().triggers >= n; });
  }

  // No more triggers; waits until every issued trigger has its record (bounded), then stops everything.
  bool drain_and_stop() {
    acquisition_->stop_triggers();
    pulses_->stop();
    const bool drained = run_until([&] { return samples.size() >= acquisition_->counters().triggers; }, 5s);
    bool done = false;
    acquisition_->stop([&] { done = true; });
    return run_until([&] { return done; }, 5s) && drained;
  }

  // Stops the acquisition at once (open triggers close as MISSING); the cameras keep running.
  bool stop_now() {
    bool done = false;
    acquisition_->stop([&] { done = true; });
    return run_until([&] { return done; }, 5s);
  }

  acquisition::AcquisitionCounters counters() const { return acquisition_->counters(); }
  const simulation::AuditCounters& audit() const { return audit_->counters(); }
  std::uint64_t audit_gaps() const { return audit_->gaps(); }
  simulation::SimulatedCamera& camera(int i) { return *cameras_[i]; }

  boost::asio::io_context io;
  std::vector<RecordedSample> samples;
  std::vector<std::pair<int, platform::LinkState>> link_events;

 private:
  std::filesystem::path dir_;
  std::shared_ptr<simulation::ProjectedBlobSource> source_;
  std::array<std::unique_ptr<simulation::SimulatedCamera>, 2> cameras_;
  std::unique_ptr<acquisition::AcquisitionComponent> acquisition_;
  std::unique_ptr<simulation::AcquisitionAudit> audit_;
  std::unique_ptr<simulation::RotorPulseSource> pulses_;
};

// The accounting every run must satisfy (issue 5), whatever the faults.
inline void expect_every_trigger_accounted(const Chain& chain) {
  const auto c = chain.counters();
  const auto& a = chain.audit();
  EXPECT_GT(c.triggers, 0U);
  EXPECT_EQ(c.samples, c.triggers);
  EXPECT_EQ(c.paired + c.missing, c.triggers);
  EXPECT_EQ(a.samples, c.triggers);
  EXPECT_EQ(a.duplicate_seq, 0U);
  EXPECT_EQ(a.next_seq, c.triggers) << "a seq no was never published";
  EXPECT_EQ(chain.audit_gaps(), 0U);
  for (int cam = 0; cam < 2; ++cam) {
    SCOPED_TRACE(cam == 0 ? "left" : "right");
    const auto& ac = c.camera[cam].assembler;
    const auto& au = a.camera[cam];
    EXPECT_EQ(ac.accepted + ac.never_arrived, c.triggers);
    EXPECT_EQ(au.accepted, ac.accepted);
    EXPECT_EQ(au.lost, ac.never_arrived);
    EXPECT_EQ(au.lost_rejected + au.lost_never_arrived, au.lost);
    EXPECT_EQ(au.corrupted_accepted, 0U) << "a corrupted frame was accepted";
    EXPECT_EQ(au.unverifiable, 0U);
    EXPECT_EQ(au.verified, au.accepted);
  }
}

}  // namespace rsms::test
