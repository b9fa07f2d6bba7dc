#pragma once
// ProjectedBlobSource: what each simulated camera sees at a trigger (ground side). The blade pose is taken at
// the rotor's TRUE azimuth at the trigger instant (RotorSpeedProfile, exact), projected through the true
// camera model of the virtual installation with seeded centroid noise (CentroidProjector), and reduced to
// the camera's wire blobs (largest 32 by area; flag kFlagBlobsOmitted if more). Both cameras get the same
// pose and noise draw for a trigger (the seed is a function of the trigger's seq no), in either order.
// With a fault plan (fault_plan.hpp) the blob-level faults active at the trigger's time are applied too:
// spurious blobs and missing disks (drawn per sample at the fault's rate, the projector's faults) and the
// sunlight positions (sun_glare.hpp).
#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>

#include "components/acquisition/frame_codec.hpp"
#include "components/acquisition/trigger_generator.hpp"
#include "simulation/centroid_projector.hpp"
#include "simulation/fault_plan.hpp"
#include "simulation/rotor_model.hpp"
#include "simulation/virtual_installation.hpp"

namespace rsms::simulation {

class ProjectedBlobSource {
 public:
  // `t0`: host steady-clock time (ns) of the profile's t = 0.
  ProjectedBlobSource(const VirtualInstallation& rig, estimation::Pattern pattern, BladeMotion motion,
                      RotorSpeedProfile profile, std::chrono::nanoseconds t0, double noise_sigma_px,
                      std::uint64_t seed);

  // Fills the blobs of `camera_id` (0 left, 1 right) for the image taken at `trigger.time`.
  void operator()(const acquisition::Trigger& trigger, std::uint8_t camera_id, acquisition::CameraFrame& frame) const;

  // The rotor's true azimuth at host time t, degrees in [0, 360), and the blade's true pose then.
  double true_azimuth_deg(std::chrono::nanoseconds t) const;
  BladePose true_pose_at(std::chrono::nanoseconds t) const;

  // Blob-level faults from now on (before the cameras start; the plan's t = 0 is the profile's t0).
  void set_fault_plan(std::shared_ptr<const FaultPlan> plan) { plan_ = std::move(plan); }
  // Frames changed by a blob-level fault so far (both cameras), for the campaign's ground truth.
  std::uint64_t frames_faulted() const { return frames_faulted_.load(); }

 private:
  CentroidProjector projector_;
  estimation::StereoModel cameras_;  // the truth, for the sun's position in each image
  std::shared_ptr<const FaultPlan> plan_;
  mutable std::atomic<std::uint64_t> frames_faulted_{0};
  BladeMotion motion_;
  RotorSpeedProfile profile_;
  std::chrono::nanoseconds t0_;
  double noise_sigma_px_;
  std::uint64_t seed_;
};

}  // namespace rsms::simulation
