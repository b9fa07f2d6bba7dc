#include "simulation/projected_blob_source.hpp"

#include "simulation/sun_glare.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <random>
#include <utility>
#include <vector>

namespace rsms::simulation {

ProjectedBlobSource::ProjectedBlobSource(const VirtualInstallation& rig, estimation::Pattern pattern,
                                         BladeMotion motion, RotorSpeedProfile profile, std::chrono::nanoseconds t0,
                                         double noise_sigma_px, std::uint64_t seed)
    : projector_(rig.stereo, target_for(rig, pattern)),
      cameras_(rig.stereo),
      motion_(std::move(motion)),
      profile_(std::move(profile)),
      t0_(t0),
      noise_sigma_px_(noise_sigma_px),
      seed_(seed) {}

double ProjectedBlobSource::true_azimuth_deg(std::chrono::nanoseconds t) const {
  const double psi = std::fmod(profile_.azimuth_rad(t - t0_), 2.0 * std::numbers::pi);
  return (psi < 0.0 ? psi + 2.0 * std::numbers::pi : psi) * 180.0 / std::numbers::pi;
}

BladePose ProjectedBlobSource::true_pose_at(std::chrono::nanoseconds t) const {
  return blade_pose_at(motion_, true_azimuth_deg(t) * std::numbers::pi / 180.0);
}

void ProjectedBlobSource::operator()(const acquisition::Trigger& trigger, std::uint8_t camera_id,
                                     acquisition::CameraFrame& frame) const {
  const double psi_deg = true_azimuth_deg(trigger.time);
  const BladePose pose = blade_pose_at(motion_, psi_deg * std::numbers::pi / 180.0);
  ProjectionOptions options;
  options.noise_sigma_px = noise_sigma_px_;
  options.seed = seed_ * 0x9E3779B97F4A7C15ULL + trigger.seq_no;
  ActiveBlobFaults faults;
  if (plan_) {
    faults = blob_faults_at(*plan_, std::chrono::duration<double>(trigger.time - t0_).count());
    // One draw per sample (a function of the seq no): both cameras see the same fault.
    std::mt19937_64 draw(options.seed ^ 0xB10BFA17ULL);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const double spurious = u(draw), missing = u(draw);
    if (faults.spurious && spurious < faults.spurious->rate) {
      options.fault = BlobFault::kSpurious;
    } else if (faults.missing && missing < faults.missing->rate) {
      options.fault = BlobFault::kMissing;
    }
  }
  SimulatedSample sample =
      projector_.project(blade_rotation(pose.lag_deg, pose.flap_deg, pose.pitch_deg), pose.t_mm, options);
  CameraBlobs& camera = camera_id == 0 ? sample.left : sample.right;
  frame.flags = 0;
  bool faulted =
      !sample.fault_description.empty() && sample.fault_description.rfind(camera_id == 0 ? "left" : "right", 0) == 0;
  if (faults.sun) {
    const SunEffect sun = apply_sun(faults.sun->sun, psi_deg, camera_id, cameras_, options.seed, camera);
    frame.flags |= sun.flags;
    faulted = faulted || sun.in_view;  // the core or the ghost changed the blob set
  }
  if (faulted) frames_faulted_.fetch_add(1);
  const std::vector<estimation::Blob>& blobs = camera.blobs;
  // The camera sends at most kMaxBlobs, the largest by area, in its own (raster) order otherwise.
  std::vector<std::size_t> order(blobs.size());
  std::iota(order.begin(), order.end(), 0);
  if (order.size() > acquisition::kMaxBlobs) {
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return blobs[a].area_px > blobs[b].area_px; });
    order.resize(acquisition::kMaxBlobs);
    std::sort(order.begin(), order.end());
    frame.flags |= acquisition::kFlagBlobsOmitted;
  }
  frame.blob_count = static_cast<std::uint8_t>(order.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    const estimation::Blob& b = blobs[order[i]];
    frame.blobs[i] = {static_cast<float>(b.uv.x()), static_cast<float>(b.uv.y()), static_cast<float>(b.area_px)};
  }
}

}  // namespace rsms::simulation
