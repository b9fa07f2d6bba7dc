#pragma once
// The undistorted viewing ray of every point of a camera's image, computed once per camera model: the
// renderers (image_renderer, chessboard_renderer) map pixels back into the scene with it (inverse mapping,
// exact in perspective and lens distortion). Ground-side.
//
// The rays are stored at the pixel-grid nodes, i.e. the pixel corners: node (i, j) sits at pixel coordinates
// (i - 0.5, j - 0.5), i = 0..width, j = 0..height (pixel centres at integers, OpenCV convention). A ray inside
// a pixel is the bilinear interpolation of its four corner rays. Why that is exact enough: the distortion is
// smooth at the pixel scale; the interpolation error is (1/8) h^2 |d2(xy)/d(uv)2| with h = 1 px, which for
// this rig's lens (about 8 % barrel at the corners) re-projects to below 1e-3 px (tested), far below any
// effect a renderer shows.
#include <Eigen/Core>

#include <vector>

#include "components/estimation/stereo_model.hpp"

namespace rsms::simulation {

class PixelRayMap {
 public:
  // Undistorts every node with estimation::undistort_pixel. Precondition: width, height >= 1.
  PixelRayMap(const estimation::CameraIntrinsics& camera, int width, int height);

  int width() const { return width_; }
  int height() const { return height_; }
  const estimation::CameraIntrinsics& camera() const { return camera_; }

  // Normalised undistorted coordinates (x/z, y/z) of node (i, j); valid(i, j) is false where the
  // undistortion did not converge (the distortion model folds over) and the node must not be used.
  const Eigen::Vector2d& node(int i, int j) const { return nodes_[index(i, j)]; }
  bool valid(int i, int j) const { return valid_[index(i, j)] != 0; }

  // The ray through pixel coordinates (u, v) of pixel (pu, pv) (|u - pu|, |v - pv| <= 0.5), by bilinear
  // interpolation of the pixel's corner nodes. Precondition: the four nodes are valid.
  Eigen::Vector2d ray(int pu, int pv, double u, double v) const;

 private:
  std::size_t index(int i, int j) const {
    return static_cast<std::size_t>(j) * static_cast<std::size_t>(width_ + 1) + static_cast<std::size_t>(i);
  }
  estimation::CameraIntrinsics camera_;
  int width_;
  int height_;
  std::vector<Eigen::Vector2d> nodes_;
  std::vector<unsigned char> valid_;
};

// Offsets (-0.5..0.5 px on each axis) of `count` samples inside a pixel: the Hammersley point set, x = (k + 0.5)
// / count and y the base-2 radical inverse of k. Why not a regular n x n grid: a grid resolves an edge
// parallel to a pixel axis only in steps of 1/n px (0.125 px for 8 x 8: a visible bias of chessboard corners
// and disk centroids); the Hammersley set has count distinct x and y values and low discrepancy for edges at
// any angle. Precondition: count >= 1.
std::vector<Eigen::Vector2d> pixel_sample_offsets(int count);

}  // namespace rsms::simulation
