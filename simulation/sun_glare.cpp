#include "simulation/sun_glare.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

namespace rsms::simulation {

namespace {

constexpr double kGhostRadiusPx = 10.0;  // a lens-flare ghost about the size of a disk's image
constexpr double kGhostBorderPx = 12.0;

double radius_of(const estimation::Blob& b) { return std::sqrt(std::max(b.area_px, 0.0) / std::numbers::pi); }

// Merges every disk blob within the spot's reach into one blob with the spot; returns how many it took.
int merge_spot(const Eigen::Vector2d& centre, double radius, CameraBlobs& blobs) {
  double area = std::numbers::pi * radius * radius;
  Eigen::Vector2d moment = area * centre;
  int covered = 0;
  for (std::size_t i = 0; i < blobs.blobs.size();) {
    const auto& b = blobs.blobs[i];
    if ((b.uv - centre).norm() < radius + radius_of(b)) {
      area += b.area_px;
      moment += b.area_px * b.uv;
      blobs.blobs.erase(blobs.blobs.begin() + static_cast<std::ptrdiff_t>(i));
      blobs.disk_of_blob.erase(blobs.disk_of_blob.begin() + static_cast<std::ptrdiff_t>(i));
      ++covered;
    } else {
      ++i;
    }
  }
  blobs.blobs.push_back({moment / area, area});
  blobs.disk_of_blob.push_back(-1);
  return covered;
}

double wrap_deg(double a) {
  a = std::fmod(a + 180.0, 360.0);
  return (a < 0.0 ? a + 360.0 : a) - 180.0;
}

}  // namespace

SunEffect apply_sun(SunPosition sun, double psi_deg, int camera_id, const estimation::StereoModel& cameras,
                    std::uint64_t seed, CameraBlobs& blobs) {
  SunEffect effect;
  const estimation::CameraIntrinsics& cam = camera_id == 0 ? cameras.left : cameras.right;
  char text[160];
  switch (sun) {
    case SunPosition::kNone:
      return effect;
    case SunPosition::kUpper:
      for (auto& b : blobs.blobs) b.uv.x() += kUpperBiasPx;
      effect.description = "upper sun: centroids shaded by " + std::to_string(kUpperBiasPx) + " px";
      return effect;
    case SunPosition::kLower: {
      if (camera_id != 1) return effect;  // the light points at the right camera (paper Figure 9b)
      const double d = wrap_deg(psi_deg - kSunLowerAzimuthDeg) * std::numbers::pi / 180.0;
      const double fx = cam.K(0, 0), cx = cam.K(0, 2);
      const double half_fov = std::atan2(cx + kSunCoreRadiusPx, fx);
      if (std::abs(d) >= half_fov) return effect;
      // The light sits at the target's height in the image: its core sweeps along the row of the disks.
      Eigen::Vector2d mean = Eigen::Vector2d::Zero();
      int disks = 0;
      for (std::size_t i = 0; i < blobs.blobs.size(); ++i) {
        if (blobs.disk_of_blob[i] < 0) continue;
        mean += blobs.blobs[i].uv;
        ++disks;
      }
      const double y = disks > 0 ? mean.y() / disks : cam.K(1, 2);
      const Eigen::Vector2d core(cx + fx * std::tan(d), y);
      effect.in_view = true;
      effect.flags = acquisition::kFlagOverexposed;
      effect.disks_covered = merge_spot(core, kSunCoreRadiusPx, blobs);
      std::snprintf(text, sizeof text, "lower sun: saturated core at (%.0f, %.0f) px covers %d disks", core.x(),
                    core.y(), effect.disks_covered);
      effect.description = text;
      return effect;
    }
    case SunPosition::kMiddle: {
      if (camera_id != 1) return effect;
      std::mt19937_64 rng(seed ^ 0x5A17E5D1C0FFEEULL);
      if (!std::bernoulli_distribution(kMiddleGhostRate)(rng)) return effect;
      std::uniform_real_distribution<double> ux(kGhostBorderPx, cameras.image_width - 1 - kGhostBorderPx);
      std::uniform_real_distribution<double> uy(kGhostBorderPx, cameras.image_height - 1 - kGhostBorderPx);
      const Eigen::Vector2d ghost(ux(rng), uy(rng));
      effect.in_view = true;
      effect.disks_covered = merge_spot(ghost, kGhostRadiusPx, blobs);
      std::snprintf(text, sizeof text, "middle sun: ghost at (%.0f, %.0f) px, on %d disks", ghost.x(), ghost.y(),
                    effect.disks_covered);
      effect.description = text;
      return effect;
    }
  }
  return effect;
}

}  // namespace rsms::simulation
