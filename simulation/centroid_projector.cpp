#include "simulation/centroid_projector.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <stdexcept>

namespace rsms::simulation {
namespace {

constexpr int kRimPoints = 48;               // polygon of the projected disk rim used for its area
constexpr double kSpuriousClearancePx = 15;  // a displaced or extra blob lands at least this far from every disk
constexpr double kSpuriousBorderPx = 4;      // and inside the image by this much

double polygon_area(const std::array<Eigen::Vector2d, kRimPoints>& p) {
  double twice = 0.0;
  for (int i = 0; i < kRimPoints; ++i) {
    const auto& a = p[static_cast<std::size_t>(i)];
    const auto& b = p[static_cast<std::size_t>((i + 1) % kRimPoints)];
    twice += a.x() * b.y() - b.x() * a.y();
  }
  return 0.5 * std::abs(twice);
}

}  // namespace

Eigen::Vector2d project_distorted(const estimation::CameraIntrinsics& camera, const Eigen::Vector3d& p_camera) {
  const double x = p_camera.x() / p_camera.z();
  const double y = p_camera.y() / p_camera.z();
  const double k1 = camera.D(0), k2 = camera.D(1), p1 = camera.D(2), p2 = camera.D(3), k3 = camera.D(4);
  const double r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (k1 + r2 * (k2 + r2 * k3));
  const double xd = x * radial + 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x);
  const double yd = y * radial + p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y;
  const Eigen::Matrix3d& K = camera.K;
  return {K(0, 0) * xd + K(0, 1) * yd + K(0, 2), K(1, 1) * yd + K(1, 2)};
}

Eigen::Matrix3d blade_rotation(double lag_deg, double flap_deg, double pitch_deg) {
  constexpr double kRad = std::numbers::pi / 180.0;
  return (Eigen::AngleAxisd(lag_deg * kRad, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(flap_deg * kRad, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(pitch_deg * kRad, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

CentroidProjector::CentroidProjector(const estimation::StereoModel& truth, const estimation::TargetModel& target)
    : truth_(truth),
      target_(target),
      left_T_hub_(truth.hub_T_left.inverse()),
      right_T_hub_(truth.left_T_right.inverse() * truth.hub_T_left.inverse()) {}

std::array<std::array<Eigen::Vector2d, estimation::kDiskCount>, 2> CentroidProjector::project_centres(
    const Eigen::Matrix3d& R, const Eigen::Vector3d& t_mm) const {
  std::array<std::array<Eigen::Vector2d, estimation::kDiskCount>, 2> uv{};
  for (std::size_t i = 0; i < estimation::kDiskCount; ++i) {
    const Eigen::Vector3d p_hub = R * target_.p_f0_hub[i] + t_mm;
    uv[0][i] = project_distorted(truth_.left, left_T_hub_ * p_hub);
    uv[1][i] = project_distorted(truth_.right, right_T_hub_ * p_hub);
  }
  return uv;
}

std::array<std::array<double, estimation::kDiskCount>, 2> CentroidProjector::project_areas(
    const Eigen::Matrix3d& R, const Eigen::Vector3d& t_mm) const {
  // The disk plane is spanned by the target's row and column directions (E -> H, E -> F).
  const Eigen::Vector3d u0 = (target_.p_f0_hub[3] - target_.p_f0_hub[0]).normalized();
  const Eigen::Vector3d v0 = (target_.p_f0_hub[4] - target_.p_f0_hub[0]).normalized();
  const Eigen::Vector3d u = R * u0, v = R * v0;
  const double radius = 0.5 * target_.L2_mm;
  std::array<std::array<double, estimation::kDiskCount>, 2> area{};
  for (std::size_t i = 0; i < estimation::kDiskCount; ++i) {
    const Eigen::Vector3d c_hub = R * target_.p_f0_hub[i] + t_mm;
    std::array<Eigen::Vector2d, kRimPoints> rim_left, rim_right;
    for (int k = 0; k < kRimPoints; ++k) {
      const double a = 2.0 * std::numbers::pi * k / kRimPoints;
      const Eigen::Vector3d p_hub = c_hub + radius * (std::cos(a) * u + std::sin(a) * v);
      rim_left[static_cast<std::size_t>(k)] = project_distorted(truth_.left, left_T_hub_ * p_hub);
      rim_right[static_cast<std::size_t>(k)] = project_distorted(truth_.right, right_T_hub_ * p_hub);
    }
    area[0][i] = polygon_area(rim_left);
    area[1][i] = polygon_area(rim_right);
  }
  return area;
}

SimulatedSample CentroidProjector::project(const Eigen::Matrix3d& R, const Eigen::Vector3d& t_mm,
                                           const ProjectionOptions& options) const {
  if (!(options.noise_sigma_px >= 0.0)) throw std::invalid_argument("CentroidProjector: negative noise sigma");
  std::mt19937_64 rng(options.seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  const auto uv = project_centres(R, t_mm);
  const auto area = project_areas(R, t_mm);

  SimulatedSample sample;
  std::array<CameraBlobs*, 2> cams{&sample.left, &sample.right};
  for (std::size_t c = 0; c < 2; ++c) {
    for (std::size_t i = 0; i < estimation::kDiskCount; ++i) {
      const Eigen::Vector2d n(noise(rng), noise(rng));
      cams[c]->blobs.push_back({uv[c][i] + options.noise_sigma_px * n, area[c][i]});
      cams[c]->disk_of_blob.push_back(static_cast<int>(i));
    }
  }

  if (options.fault != BlobFault::kNone) {
    std::uniform_int_distribution<int> pick_camera(0, 1), pick_disk(0, estimation::kDiskCount - 1);
    const auto c = static_cast<std::size_t>(pick_camera(rng));
    const auto d = static_cast<std::size_t>(pick_disk(rng));
    CameraBlobs& cam = *cams[c];
    const char* side = c == 0 ? "left" : "right";
    char text[160];
    if (options.fault == BlobFault::kMissing) {
      cam.blobs.erase(cam.blobs.begin() + static_cast<std::ptrdiff_t>(d));
      cam.disk_of_blob.erase(cam.disk_of_blob.begin() + static_cast<std::ptrdiff_t>(d));
      std::snprintf(text, sizeof text, "%s: disk %c missing", side, estimation::kDiskLetters[d]);
    } else {
      // A wrong place: anywhere in the image, clear of every true disk (a blob on top of a disk would be the
      // disk). Rejection sampling; the image is far larger than the target, so this ends quickly.
      std::uniform_real_distribution<double> ux(kSpuriousBorderPx, truth_.image_width - 1 - kSpuriousBorderPx);
      std::uniform_real_distribution<double> uy(kSpuriousBorderPx, truth_.image_height - 1 - kSpuriousBorderPx);
      Eigen::Vector2d place;
      for (;;) {
        place = {ux(rng), uy(rng)};
        bool clear = true;
        for (const auto& p : uv[c]) clear = clear && (p - place).norm() >= kSpuriousClearancePx;
        if (clear) break;
      }
      std::uniform_real_distribution<double> area_scale(0.85, 1.15);
      const bool displaced = pick_camera(rng) == 0;
      if (displaced) {
        std::snprintf(text, sizeof text, "%s: disk %c displaced by %.1f px to (%.1f, %.1f)", side,
                      estimation::kDiskLetters[d], (place - uv[c][d]).norm(), place.x(), place.y());
        cam.blobs[d].uv = place;
        cam.disk_of_blob[d] = -1;  // the blob is no longer that disk
      } else {
        std::snprintf(text, sizeof text, "%s: extra blob at (%.1f, %.1f)", side, place.x(), place.y());
        cam.blobs.push_back({place, area[c][d] * area_scale(rng)});
        cam.disk_of_blob.push_back(-1);
      }
    }
    sample.fault_description = text;
  }

  // A camera reports blobs in raster order, not by letter: shuffle so that nothing downstream relies on it.
  for (CameraBlobs* cam : cams) {
    std::vector<std::size_t> order(cam->blobs.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::shuffle(order.begin(), order.end(), rng);
    CameraBlobs shuffled;
    for (std::size_t i : order) {
      shuffled.blobs.push_back(cam->blobs[i]);
      shuffled.disk_of_blob.push_back(cam->disk_of_blob[i]);
    }
    *cam = std::move(shuffled);
  }
  return sample;
}

}  // namespace rsms::simulation
