#pragma once
// The virtual rig's hardware side wired to the real acquisition component: the rotor's 1/rev pulses, two
// simulated smart cameras writing real encoded frames into pseudo-terminals at the trigger times (blobs
// projected from the blade pose at the trigger's true azimuth), and the acquisition reading those ptys like
// RS-422 devices. Every StereoCentroids is audited against what the cameras sent, then handed to the sink.
// Ground-side wiring (tools/): `rsms acquisition --simulate` and `rsms run` both use it.
#include <array>
#include <chrono>
#include <filesystem>
#include <functional>
#include <memory>

#include "components/acquisition/acquisition_component.hpp"
#include "simulation/acquisition_audit.hpp"
#include "simulation/fault_plan.hpp"
#include "simulation/projected_blob_source.hpp"
#include "simulation/rotor_pulse_source.hpp"
#include "simulation/simulated_camera.hpp"
#include "simulation/virtual_installation.hpp"

namespace rsms::tools {

struct SimulatedAcquisitionOptions {
  double rpm = 293.0;            // nominal rotor speed, constant
  double noise_px = 0.05;        // centroid noise of the simulated cameras, 1-sigma px
  double byte_error_rate = 0.0;  // per byte written into the pty
  double drop_rate = 0.0;        // per frame
  std::uint64_t seed = 1;
  double processing_delay_ms = 20.0;  // trigger -> first byte (paper §4.3: about 20 ms)
  estimation::Pattern pattern = estimation::Pattern::C;
  simulation::BladeMotion motion;
  std::uint16_t blade_id = 0;  // the blade this stereo system looks at
  // What the cameras see. Empty: blobs projected from the blade pose at the trigger's true azimuth
  // (ProjectedBlobSource). Else this source, e.g. a recording's blobs (recording::RecordedBlobSource).
  simulation::BlobSource blob_source;
  // A fault campaign's plan (simulation/fault_plan.hpp), its t = 0 at construction: the rotor speed follows its
  // rpm steps and ramps over the first `fault_horizon_s`, and the projected blobs get its blob-level faults.
  // The camera and pulse faults are switched by the campaign through camera() and pulses().
  std::shared_ptr<const simulation::FaultPlan> faults;
  double fault_horizon_s = 0.0;
};

class SimulatedAcquisition {
 public:
  using Sink = std::function<void(const rsms::StereoCentroids&)>;

  // Creates the pty folder in /tmp and every part; nothing runs until start(). `link_event` (optional) hears
  // the camera links open, close and reconnect.
  SimulatedAcquisition(boost::asio::io_context& io, const SimulatedAcquisitionOptions& options, Sink sink,
                       acquisition::AcquisitionComponent::LinkEvent link_event = {});
  ~SimulatedAcquisition();  // removes the pty folder
  SimulatedAcquisition(const SimulatedAcquisition&) = delete;
  SimulatedAcquisition& operator=(const SimulatedAcquisition&) = delete;

  void start();
  // End of the run: no more pulses or triggers; frames already triggered are still paired (a bounded drain of
  // `drain_limit`), then the acquisition stops (closing what is still open: every trigger ends as one record)
  // and the cameras with it. `done` runs on the io_context when all of that has happened.
  void finish(std::function<void()> done, std::chrono::milliseconds drain_limit = std::chrono::seconds(2));

  const simulation::VirtualInstallation& installation() const { return installation_; }
  std::array<std::string, 2> device_paths() const;
  acquisition::AcquisitionComponent& acquisition() { return *acquisition_; }
  const simulation::AcquisitionAudit& audit() const { return *audit_; }
  // The projected blobs' truth (the blade's true pose at a trigger time), also with an external blob source.
  const simulation::ProjectedBlobSource& truth() const { return *source_; }
  simulation::RotorPulseSource& pulses() { return *pulses_; }
  // The rig's t = 0 on the host steady clock (construction): the rotor profile's and the fault plan's origin.
  std::chrono::nanoseconds t0() const { return t0_; }
  const simulation::SimulatedCamera& camera(int index) const { return *cameras_[index]; }
  // For fault injection (stall, unplug): the camera's own methods post to its strand.
  simulation::SimulatedCamera& camera(int index) { return *cameras_[index]; }
  // The acquisition's counters as they were when it stopped (valid after finish() completed).
  const acquisition::AcquisitionCounters& final_counters() const { return final_counters_; }

 private:
  void drain(std::function<void()> done);

  std::filesystem::path dir_;
  std::chrono::nanoseconds t0_{0};
  simulation::VirtualInstallation installation_;
  std::shared_ptr<simulation::ProjectedBlobSource> source_;
  std::array<std::unique_ptr<simulation::SimulatedCamera>, 2> cameras_;
  std::unique_ptr<simulation::AcquisitionAudit> audit_;
  std::unique_ptr<acquisition::AcquisitionComponent> acquisition_;
  std::unique_ptr<simulation::RotorPulseSource> pulses_;
  boost::asio::steady_timer drain_timer_;
  std::chrono::steady_clock::time_point drain_deadline_;
  acquisition::AcquisitionCounters final_counters_{};
  bool finishing_ = false;
};

}  // namespace rsms::tools
