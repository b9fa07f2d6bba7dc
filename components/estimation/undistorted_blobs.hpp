#pragma once
// The blobs of one image (distorted pixels) with their undistortion, computed once per sample. Why: every
// hypothesis of recovery pairs a blob with some blob of the other image, and Newton's undistortion is most of
// the cost of triangulating a pair; undistort_pixel is deterministic, so a blob undistorted once gives bit for
// bit what undistorting it again for each pair would.
#include <Eigen/Core>

#include <array>
#include <span>
#include <stdexcept>

#include "components/estimation/blob_selection.hpp"
#include "components/estimation/lens_model.hpp"

namespace rsms::estimation {

struct UndistortedBlobs {
  std::span<const Eigen::Vector2d> uv;               // distorted pixels, as given (not owned)
  std::array<NormalizedPoint, kMaxSelectedBlobs> n;  // n[i] = undistort_pixel(camera, uv[i]), i < uv.size()
};

// Throws std::invalid_argument for more than kMaxSelectedBlobs blobs (a caller's error: selection caps it).
inline UndistortedBlobs undistort_blobs(const CameraIntrinsics& camera, std::span<const Eigen::Vector2d> uv) {
  if (uv.size() > static_cast<std::size_t>(kMaxSelectedBlobs)) {
    throw std::invalid_argument("undistort_blobs: more blobs than kMaxSelectedBlobs");
  }
  UndistortedBlobs out;
  out.uv = uv;
  undistort_pixels(camera, uv, out.n);
  return out;
}

}  // namespace rsms::estimation
