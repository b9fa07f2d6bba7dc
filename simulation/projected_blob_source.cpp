#include "simulation/projected_blob_source.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <utility>
#include <vector>

namespace rsms::simulation {

ProjectedBlobSource::ProjectedBlobSource(const VirtualInstallation& rig, estimation::Pattern pattern,
                                         BladeMotion motion, RotorSpeedProfile profile, std::chrono::nanoseconds t0,
                                         double noise_sigma_px, std::uint64_t seed)
    : projector_(rig.stereo, target_for(rig, pattern)),
      motion_(std::move(motion)),
      profile_(std::move(profile)),
      t0_(t0),
      noise_sigma_px_(noise_sigma_px),
      seed_(seed) {}

double ProjectedBlobSource::true_azimuth_deg(std::chrono::nanoseconds t) const {
  const double psi = std::fmod(profile_.azimuth_rad(t - t0_), 2.0 * std::numbers::pi);
  return (psi < 0.0 ? psi + 2.0 * std::numbers::pi : psi) * 180.0 / std::numbers::pi;
}

void ProjectedBlobSource::operator()(const acquisition::Trigger& trigger, std::uint8_t camera_id,
                                     acquisition::CameraFrame& frame) const {
  const double psi = true_azimuth_deg(trigger.time) * std::numbers::pi / 180.0;
  const BladePose pose = blade_pose_at(motion_, psi);
  ProjectionOptions options;
  options.noise_sigma_px = noise_sigma_px_;
  options.seed = seed_ * 0x9E3779B97F4A7C15ULL + trigger.seq_no;
  const SimulatedSample sample =
      projector_.project(blade_rotation(pose.lag_deg, pose.flap_deg, pose.pitch_deg), pose.t_mm, options);
  const std::vector<estimation::Blob>& blobs = (camera_id == 0 ? sample.left : sample.right).blobs;
  // The camera sends at most kMaxBlobs, the largest by area, in its own (raster) order otherwise.
  std::vector<std::size_t> order(blobs.size());
  std::iota(order.begin(), order.end(), 0);
  frame.flags = 0;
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
