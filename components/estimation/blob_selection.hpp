#pragma once
// Blob selection by area (the first step of every estimate, stereo or monocular): blobs outside
// [min_area_px, max_area_px] or with a non-finite centroid are not disks (noise specks, sun glare). Kept in a
// fixed buffer so that the per-sample path does not allocate.
#include <Eigen/Core>

#include <array>
#include <span>

#include "components/estimation/blob.hpp"

namespace rsms::estimation {

inline constexpr int kMaxSelectedBlobs = 16;  // blobs kept per image after selection; recovery caps it lower

struct SelectedBlobs {
  std::array<Eigen::Vector2d, kMaxSelectedBlobs> uv{};
  int count = 0;    // blobs kept (at most kMaxSelectedBlobs)
  int offered = 0;  // blobs within the area limits, including any past the buffer
  std::span<const Eigen::Vector2d> span() const { return {uv.data(), static_cast<std::size_t>(count)}; }
};

inline SelectedBlobs select_blobs_by_area(std::span<const Blob> blobs, double min_area_px, double max_area_px) {
  SelectedBlobs s;
  for (const Blob& b : blobs) {
    if (!(b.area_px >= min_area_px && b.area_px <= max_area_px) || !b.uv.allFinite()) continue;
    ++s.offered;
    if (s.count < kMaxSelectedBlobs) s.uv[static_cast<std::size_t>(s.count++)] = b.uv;
  }
  return s;
}

}  // namespace rsms::estimation
