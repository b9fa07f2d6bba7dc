#include "simulation/pixel_ray_map.hpp"

#include <stdexcept>
#include <string>

#include "components/estimation/lens_model.hpp"

namespace rsms::simulation {

PixelRayMap::PixelRayMap(const estimation::CameraIntrinsics& camera, int width, int height)
    : camera_(camera), width_(width), height_(height) {
  if (width < 1 || height < 1) {
    throw std::invalid_argument("PixelRayMap: image size " + std::to_string(width) + "x" + std::to_string(height) +
                                " is not at least 1x1");
  }
  const std::size_t n = static_cast<std::size_t>(width + 1) * static_cast<std::size_t>(height + 1);
  nodes_.resize(n);
  valid_.resize(n);
  for (int j = 0; j <= height; ++j) {
    for (int i = 0; i <= width; ++i) {
      const auto p = estimation::undistort_pixel(camera, {i - 0.5, j - 0.5});
      nodes_[index(i, j)] = p.xy;
      valid_[index(i, j)] = p.converged ? 1 : 0;
    }
  }
}

Eigen::Vector2d PixelRayMap::ray(int pu, int pv, double u, double v) const {
  const double a = u - (pu - 0.5), b = v - (pv - 0.5);  // 0..1 inside the pixel
  const Eigen::Vector2d& n00 = node(pu, pv);
  const Eigen::Vector2d& n10 = node(pu + 1, pv);
  const Eigen::Vector2d& n01 = node(pu, pv + 1);
  const Eigen::Vector2d& n11 = node(pu + 1, pv + 1);
  return (1.0 - b) * ((1.0 - a) * n00 + a * n10) + b * ((1.0 - a) * n01 + a * n11);
}

std::vector<Eigen::Vector2d> pixel_sample_offsets(int count) {
  if (count < 1) throw std::invalid_argument("pixel_sample_offsets: count " + std::to_string(count) + " < 1");
  std::vector<Eigen::Vector2d> offsets;
  offsets.reserve(static_cast<std::size_t>(count));
  for (int k = 0; k < count; ++k) {
    double inverse = 0.0, digit = 0.5;
    for (unsigned bits = static_cast<unsigned>(k); bits != 0; bits >>= 1U, digit *= 0.5) {
      if ((bits & 1U) != 0) inverse += digit;
    }
    // Centre the radical inverse in its stratum too (mean offset 0 on both axes).
    offsets.emplace_back((k + 0.5) / count - 0.5, inverse + 0.5 / count - 0.5);
  }
  return offsets;
}

}  // namespace rsms::simulation
