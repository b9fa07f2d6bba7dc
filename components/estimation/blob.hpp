#pragma once
// One blob as a smart camera reports it: centroid in pixels of the distorted image (origin at the centre of
// the top-left pixel, x right, y down) and area in pixels.
#include <Eigen/Core>

namespace rsms::estimation {

struct Blob {
  Eigen::Vector2d uv = Eigen::Vector2d::Zero();  // px, distorted image
  double area_px = 0.0;                          // px
};

}  // namespace rsms::estimation
