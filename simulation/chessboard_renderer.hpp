#pragma once
// Rendered views of a planar calibration chessboard through the virtual rig's true camera models, so that
// calibration (tools/calibration) can run on images of a rig whose truth is known. Ground-side.
//
// Board frame (OpenCV's calibration convention): origin at the first inner corner, x along the COLS inner
// corners, y along the ROWS, z = x cross y into the board (a camera sees the printed face from the board's
// -z side), mm. The pattern has (cols + 1) x (rows + 1) squares of square_mm; the square at the board's
// (-x, -y) corner is black. Around the pattern a white margin of margin_squares squares; beyond the board
// a uniform mid-grey background (reflectance 0.35); the back of the board is the same grey.
// Rendering: inverse mapping through a cached PixelRayMap (exact perspective and distortion), uniform
// illumination (a calibration set-up is lit for it), supersampled near edges, then the common sensor model
// (simulation/image_sensor.hpp). Reflectances: black 0.05, white 0.85 -> 13 and 220 DN before noise.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include <array>
#include <cstdint>
#include <vector>

#include "components/estimation/stereo_model.hpp"
#include "simulation/image_sensor.hpp"
#include "simulation/pixel_ray_map.hpp"
#include "simulation/virtual_installation.hpp"

namespace rsms::simulation {

struct ChessboardSpec {
  int cols = 9;                 // inner corners along board x
  int rows = 6;                 // inner corners along board y
  double square_mm = 8.0;       // side of one square
  double margin_squares = 1.0;  // white margin around the squares, in squares (>= 1 for findChessboardCorners)
};

struct ChessboardRenderOptions {
  SensorOptions sensor;              // PSF, noise, seed
  int samples_per_edge_pixel = 256;  // samples in a pixel that an edge crosses (1..4096; pixel_sample_offsets)
};

// The inner corners in the board frame (z = 0), row by row (x fastest): the object points of
// cv::calibrateCamera, in the order cv::findChessboardCorners reports them for an upright view.
std::vector<Eigen::Vector3d> chessboard_corners_board(const ChessboardSpec& spec);

// Throws std::invalid_argument naming the field and its bound (cols, rows 2..64; square_mm 0.5..500;
// margin_squares 1..10).
void check_chessboard_spec(const ChessboardSpec& spec);

// One camera's renderer: the ray map is computed once and reused for every board pose.
class ChessboardRenderer {
 public:
  ChessboardRenderer(const estimation::CameraIntrinsics& camera, int width, int height);

  // 8-bit image (CV_8UC1, width x height) of the board at camera_T_board (board -> camera, mm).
  cv::Mat render(const Eigen::Isometry3d& camera_T_board, const ChessboardSpec& spec,
                 const ChessboardRenderOptions& options = {}) const;

 private:
  PixelRayMap rays_;
};

// One image; builds the ray map on each call (use ChessboardRenderer for many poses).
cv::Mat render_chessboard(const estimation::CameraIntrinsics& camera, int width, int height,
                          const Eigen::Isometry3d& camera_T_board, const ChessboardSpec& spec,
                          const ChessboardRenderOptions& options = {});

// Both cameras of the rig. The right image's noise uses seed + 1.
class StereoChessboardRenderer {
 public:
  explicit StereoChessboardRenderer(const VirtualInstallation& rig);
  // Index 0 left, 1 right. left_T_board: board -> left camera, mm.
  std::array<cv::Mat, 2> render(const Eigen::Isometry3d& left_T_board, const ChessboardSpec& spec,
                                const ChessboardRenderOptions& options = {}) const;
  // The same with the board given in the hub frame: left_T_board = hub_T_left^-1 * hub_T_board.
  std::array<cv::Mat, 2> render_hub(const Eigen::Isometry3d& hub_T_board, const ChessboardSpec& spec,
                                    const ChessboardRenderOptions& options = {}) const;

 private:
  Eigen::Isometry3d hub_T_left_;
  Eigen::Isometry3d right_T_left_;
  ChessboardRenderer left_;
  ChessboardRenderer right_;
};

// The true pixel of every inner corner (chessboard_corners_board order) in one camera, with distortion.
std::vector<Eigen::Vector2d> project_chessboard_corners(const estimation::CameraIntrinsics& camera,
                                                        const Eigen::Isometry3d& camera_T_board,
                                                        const ChessboardSpec& spec);

// n board poses (left_T_board) for stereo calibration of the rig, spread in tilt (10..40 deg from facing the
// rig, about every in-plane axis), in-plane rotation (+/-20 deg), distance and position, each with the whole
// board (margin included) at least 8 px inside both images, seen from its front by both cameras at no more
// than 60 deg from the board normal, and squares of at least 8 px. Deterministic in the seed: candidates are
// drawn at random and n of them chosen by farthest-point sampling over (tilt, in-plane angle, position). Throws
// std::runtime_error when the board cannot be placed n times (too large for the rig's common field of view).
std::vector<Eigen::Isometry3d> stereo_calibration_board_poses(const VirtualInstallation& rig,
                                                              const ChessboardSpec& spec, int n,
                                                              std::uint64_t seed = 1);

}  // namespace rsms::simulation
