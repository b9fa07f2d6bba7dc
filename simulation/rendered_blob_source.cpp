#include "simulation/rendered_blob_source.hpp"

#include <numbers>
#include <stdexcept>
#include <string>

namespace rsms::simulation {

RenderedBlobSource::RenderedBlobSource(const VirtualInstallation& rig, const RenderedBlobSourceOptions& o)
    : frames_per_k_(o.frames) {
  if (o.triggers_per_rev < 1 || o.triggers_per_rev > 255) {
    throw std::invalid_argument("RenderedBlobSource: triggers_per_rev = " + std::to_string(o.triggers_per_rev) +
                                " is outside 1..255");
  }
  if (o.frames < 1 || o.frames > 64) {
    throw std::invalid_argument("RenderedBlobSource: frames = " + std::to_string(o.frames) + " is outside 1..64");
  }
  const StereoRenderer renderer(rig, target_for(rig, o.pattern), o.render);
  smart_camera::BlobExtractor extractor(o.camera);
  std::uint64_t frame_number = 0;
  for (int k = 0; k < o.triggers_per_rev; ++k) {
    const double psi = (o.psi0_deg + 360.0 * k / o.triggers_per_rev) * std::numbers::pi / 180.0;
    const BladePose pose = blade_pose_at(o.motion, psi);
    for (int f = 0; f < o.frames; ++f) {
      const auto images = renderer.render(pose.lag_deg, pose.flap_deg, pose.pitch_deg, pose.t_mm, frame_number++);
      std::array<acquisition::CameraFrame, 2> made{};
      for (std::uint8_t cam = 0; cam < 2; ++cam) {
        const cv::Mat& image = images[cam];
        const auto extraction =
            extractor.extract(image.data, image.cols, image.rows, static_cast<std::ptrdiff_t>(image.step));
        made[cam] = smart_camera::to_camera_frame(extraction, cam, 0, static_cast<std::uint8_t>(k));
      }
      frames_.push_back(made);
    }
  }
}

void RenderedBlobSource::operator()(const acquisition::Trigger& trigger, std::uint8_t camera_id,
                                    acquisition::CameraFrame& frame) const {
  const std::size_t n_k = frames_.size() / static_cast<std::size_t>(frames_per_k_);
  const std::size_t k = trigger.k % n_k;
  const std::size_t f = trigger.revolution % static_cast<std::uint32_t>(frames_per_k_);
  const acquisition::CameraFrame& made =
      frames_[k * static_cast<std::size_t>(frames_per_k_) + f][camera_id == 0 ? 0 : 1];
  frame.flags = made.flags;
  frame.blob_count = made.blob_count;
  frame.blobs = made.blobs;
}

}  // namespace rsms::simulation
