#include "simulation/chessboard_renderer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>

#include "components/estimation/lens_model.hpp"

namespace rsms::simulation {
namespace {

constexpr double kBlack = 0.05;            // reflectance of a black square
constexpr double kWhite = 0.85;            // reflectance of a white square and of the margin
constexpr double kBackground = 0.35;       // beyond the board and its back face
constexpr double kWhiteDn = 220.0;         // DN of the white under the calibration lighting
constexpr double kFootprintSafety = 1.05;  // a pixel's footprint radius is taken 5 % larger than its corners say

// The board region in board coordinates (mm): squares and the whole board with its margin.
struct BoardExtent {
  double sq_x0, sq_x1, sq_y0, sq_y1;  // the squares
  double x0, x1, y0, y1;              // the board
};

BoardExtent extent(const ChessboardSpec& s) {
  const double m = s.margin_squares * s.square_mm;
  BoardExtent e{};
  e.sq_x0 = -s.square_mm;
  e.sq_x1 = s.cols * s.square_mm;
  e.sq_y0 = -s.square_mm;
  e.sq_y1 = s.rows * s.square_mm;
  e.x0 = e.sq_x0 - m;
  e.x1 = e.sq_x1 + m;
  e.y0 = e.sq_y0 - m;
  e.y1 = e.sq_y1 + m;
  return e;
}

double reflectance(const ChessboardSpec& s, const BoardExtent& e, double x, double y) {
  if (x < e.x0 || x > e.x1 || y < e.y0 || y > e.y1) return kBackground;
  if (x < e.sq_x0 || x >= e.sq_x1 || y < e.sq_y0 || y >= e.sq_y1) return kWhite;
  const auto i = static_cast<long>(std::floor(x / s.square_mm));
  const auto j = static_cast<long>(std::floor(y / s.square_mm));
  return ((i + j) % 2 == 0) ? kBlack : kWhite;
}

// Distance (mm) from (x, y) to the nearest reflectance edge; grid lines count only near the squares.
double edge_distance(const ChessboardSpec& s, const BoardExtent& e, double x, double y, double reach) {
  double d = std::min({std::abs(x - e.x0), std::abs(x - e.x1), std::abs(y - e.y0), std::abs(y - e.y1)});
  if (x > e.sq_x0 - reach && x < e.sq_x1 + reach && y > e.sq_y0 - reach && y < e.sq_y1 + reach) {
    const double gx = x / s.square_mm, gy = y / s.square_mm;
    d = std::min(d, std::abs(gx - std::round(gx)) * s.square_mm);
    d = std::min(d, std::abs(gy - std::round(gy)) * s.square_mm);
  }
  return d;
}

// The board plane seen from one camera: intersection of normalised rays with it, in board coordinates.
struct BoardPlane {
  Eigen::Matrix3d board_R_cam;
  Eigen::Vector3d origin_cam;  // board origin in the camera frame
  Eigen::Vector3d normal_cam;  // board z in the camera frame
  double n_dot_o = 0.0;

  explicit BoardPlane(const Eigen::Isometry3d& camera_T_board)
      : board_R_cam(camera_T_board.linear().transpose()),
        origin_cam(camera_T_board.translation()),
        normal_cam(camera_T_board.linear().col(2)),
        n_dot_o(normal_cam.dot(origin_cam)) {}

  // Board (x, y) of the ray (x/z, y/z); false when the ray misses the plane or meets it behind the camera.
  // front is true when the printed face (-z side) faces the camera.
  bool hit(const Eigen::Vector2d& xy, Eigen::Vector2d& board_xy, bool& front) const {
    const Eigen::Vector3d d(xy.x(), xy.y(), 1.0);
    const double nd = normal_cam.dot(d);
    if (std::abs(nd) < 1e-12) return false;
    const double s = n_dot_o / nd;
    if (s <= 0.0) return false;
    const Eigen::Vector3d p_board = board_R_cam * (s * d - origin_cam);
    board_xy = p_board.head<2>();
    front = nd > 0.0;  // the ray runs along +z of the board: it meets the -z face
    return true;
  }
};

}  // namespace

std::vector<Eigen::Vector3d> chessboard_corners_board(const ChessboardSpec& spec) {
  std::vector<Eigen::Vector3d> corners;
  corners.reserve(static_cast<std::size_t>(spec.cols * spec.rows));
  for (int r = 0; r < spec.rows; ++r) {
    for (int c = 0; c < spec.cols; ++c) corners.emplace_back(c * spec.square_mm, r * spec.square_mm, 0.0);
  }
  return corners;
}

void check_chessboard_spec(const ChessboardSpec& spec) {
  auto bad = [](const std::string& field, double v, const std::string& bound) {
    throw std::invalid_argument("chessboard: " + field + " = " + std::to_string(v) + " outside " + bound);
  };
  if (spec.cols < 2 || spec.cols > 64) bad("cols", spec.cols, "[2, 64]");
  if (spec.rows < 2 || spec.rows > 64) bad("rows", spec.rows, "[2, 64]");
  if (!(spec.square_mm >= 0.5 && spec.square_mm <= 500.0)) bad("square_mm", spec.square_mm, "[0.5, 500]");
  if (!(spec.margin_squares >= 1.0 && spec.margin_squares <= 10.0)) {
    bad("margin_squares", spec.margin_squares, "[1, 10]");
  }
}

ChessboardRenderer::ChessboardRenderer(const estimation::CameraIntrinsics& camera, int width, int height)
    : rays_(camera, width, height) {}

cv::Mat ChessboardRenderer::render(const Eigen::Isometry3d& camera_T_board, const ChessboardSpec& spec,
                                   const ChessboardRenderOptions& options) const {
  check_chessboard_spec(spec);
  if (options.samples_per_edge_pixel < 1 || options.samples_per_edge_pixel > 4096) {
    throw std::invalid_argument("chessboard: samples_per_edge_pixel = " +
                                std::to_string(options.samples_per_edge_pixel) + " outside [1, 4096]");
  }
  const std::vector<Eigen::Vector2d> samples = pixel_sample_offsets(options.samples_per_edge_pixel);
  const int w = rays_.width(), h = rays_.height();
  const BoardPlane plane(camera_T_board);
  const BoardExtent ext = extent(spec);

  // Board coordinates of every node (pixel corner); a node off the board plane marks its pixels background.
  std::vector<Eigen::Vector2d> node_xy(static_cast<std::size_t>((w + 1) * (h + 1)));
  std::vector<unsigned char> node_ok(node_xy.size());
  for (int j = 0; j <= h; ++j) {
    for (int i = 0; i <= w; ++i) {
      const auto k = static_cast<std::size_t>(j * (w + 1) + i);
      bool front = false;
      node_ok[k] = rays_.valid(i, j) && plane.hit(rays_.node(i, j), node_xy[k], front) && front;
    }
  }

  const double dn_per_reflectance = kWhiteDn / kWhite;
  cv::Mat signal(h, w, CV_32FC1);
  for (int v = 0; v < h; ++v) {
    float* row = signal.ptr<float>(v);
    for (int u = 0; u < w; ++u) {
      const std::size_t k00 = static_cast<std::size_t>(v * (w + 1) + u), k10 = k00 + 1;
      const std::size_t k01 = k00 + static_cast<std::size_t>(w + 1), k11 = k01 + 1;
      double refl = kBackground;
      if (node_ok[k00] && node_ok[k10] && node_ok[k01] && node_ok[k11]) {
        Eigen::Vector2d centre = Eigen::Vector2d::Zero();
        bool front = false;
        if (!plane.hit(rays_.ray(u, v, u, v), centre, front) || !front) {
          row[u] = static_cast<float>(kBackground * dn_per_reflectance);
          continue;
        }
        double footprint = 0.0;
        for (const std::size_t k : {k00, k10, k01, k11}) footprint = std::max(footprint, (node_xy[k] - centre).norm());
        footprint *= kFootprintSafety;
        if (edge_distance(spec, ext, centre.x(), centre.y(), footprint) > footprint) {
          refl = reflectance(spec, ext, centre.x(), centre.y());
        } else {
          double sum = 0.0;
          for (const Eigen::Vector2d& s : samples) {
            Eigen::Vector2d p = Eigen::Vector2d::Zero();
            sum += plane.hit(rays_.ray(u, v, u + s.x(), v + s.y()), p, front) && front
                       ? reflectance(spec, ext, p.x(), p.y())
                       : kBackground;
          }
          refl = sum / static_cast<double>(samples.size());
        }
      }
      row[u] = static_cast<float>(refl * dn_per_reflectance);
    }
  }
  return expose_to_8bit(signal, options.sensor);
}

cv::Mat render_chessboard(const estimation::CameraIntrinsics& camera, int width, int height,
                          const Eigen::Isometry3d& camera_T_board, const ChessboardSpec& spec,
                          const ChessboardRenderOptions& options) {
  return ChessboardRenderer(camera, width, height).render(camera_T_board, spec, options);
}

StereoChessboardRenderer::StereoChessboardRenderer(const VirtualInstallation& rig)
    : hub_T_left_(rig.stereo.hub_T_left),
      right_T_left_(rig.stereo.left_T_right.inverse()),
      left_(rig.stereo.left, rig.stereo.image_width, rig.stereo.image_height),
      right_(rig.stereo.right, rig.stereo.image_width, rig.stereo.image_height) {}

std::array<cv::Mat, 2> StereoChessboardRenderer::render(const Eigen::Isometry3d& left_T_board,
                                                        const ChessboardSpec& spec,
                                                        const ChessboardRenderOptions& options) const {
  ChessboardRenderOptions right_options = options;
  right_options.sensor.seed = options.sensor.seed + 1;
  return {left_.render(left_T_board, spec, options), right_.render(right_T_left_ * left_T_board, spec, right_options)};
}

std::array<cv::Mat, 2> StereoChessboardRenderer::render_hub(const Eigen::Isometry3d& hub_T_board,
                                                            const ChessboardSpec& spec,
                                                            const ChessboardRenderOptions& options) const {
  return render(hub_T_left_.inverse() * hub_T_board, spec, options);
}

std::vector<Eigen::Vector2d> project_chessboard_corners(const estimation::CameraIntrinsics& camera,
                                                        const Eigen::Isometry3d& camera_T_board,
                                                        const ChessboardSpec& spec) {
  std::vector<Eigen::Vector2d> uv;
  for (const auto& p : chessboard_corners_board(spec)) {
    uv.push_back(estimation::project_to_pixel(camera, camera_T_board * p).uv);
  }
  return uv;
}

namespace {

constexpr double kBorderPx = 8.0;          // the whole board this far inside each image
constexpr double kMinSquarePx = 8.0;       // adjacent inner corners at least this far apart in each image
constexpr double kMaxViewAngleDeg = 60.0;  // angle between each line of sight and the board normal
constexpr int kOutlinePointsPerSide = 12;

// Largest undistorted radius the image reaches: beyond it the distortion polynomial may fold points back in.
double max_image_radius(const estimation::CameraIntrinsics& cam, int w, int h) {
  double r = 0.0;
  for (const auto& uv : {Eigen::Vector2d(-0.5, -0.5), Eigen::Vector2d(w - 0.5, -0.5), Eigen::Vector2d(-0.5, h - 0.5),
                         Eigen::Vector2d(w - 0.5, h - 0.5)}) {
    r = std::max(r, estimation::undistort_pixel(cam, uv).xy.norm());
  }
  return r * 1.01;
}

bool board_in_view(const estimation::CameraIntrinsics& cam, int w, int h, double r_max,
                   const Eigen::Isometry3d& camera_T_board, const ChessboardSpec& spec) {
  const BoardExtent e = extent(spec);
  const Eigen::Vector3d centre_board(0.5 * (e.x0 + e.x1), 0.5 * (e.y0 + e.y1), 0.0);
  const Eigen::Vector3d c_cam = camera_T_board * centre_board;
  const double cos_view = c_cam.normalized().dot(camera_T_board.linear().col(2));
  if (cos_view < std::cos(kMaxViewAngleDeg * std::numbers::pi / 180.0)) return false;  // also rejects the back
  for (int side = 0; side < 4; ++side) {
    for (int k = 0; k <= kOutlinePointsPerSide; ++k) {
      const double t = static_cast<double>(k) / kOutlinePointsPerSide;
      Eigen::Vector3d p_board;
      if (side == 0) p_board = {e.x0 + t * (e.x1 - e.x0), e.y0, 0.0};
      if (side == 1) p_board = {e.x0 + t * (e.x1 - e.x0), e.y1, 0.0};
      if (side == 2) p_board = {e.x0, e.y0 + t * (e.y1 - e.y0), 0.0};
      if (side == 3) p_board = {e.x1, e.y0 + t * (e.y1 - e.y0), 0.0};
      const Eigen::Vector3d p = camera_T_board * p_board;
      if (p.z() <= 1.0 || Eigen::Vector2d(p.x() / p.z(), p.y() / p.z()).norm() > r_max) return false;
      const Eigen::Vector2d uv = estimation::project_to_pixel(cam, p).uv;
      if (uv.x() < kBorderPx || uv.y() < kBorderPx || uv.x() > w - 1 - kBorderPx || uv.y() > h - 1 - kBorderPx) {
        return false;
      }
    }
  }
  const auto uv = project_chessboard_corners(cam, camera_T_board, spec);
  for (int r = 0; r < spec.rows; ++r) {
    for (int c = 0; c < spec.cols; ++c) {
      const auto i = static_cast<std::size_t>(r * spec.cols + c);
      if (c + 1 < spec.cols && (uv[i + 1] - uv[i]).norm() < kMinSquarePx) return false;
      if (r + 1 < spec.rows && (uv[i + static_cast<std::size_t>(spec.cols)] - uv[i]).norm() < kMinSquarePx) {
        return false;
      }
    }
  }
  return true;
}

}  // namespace

std::vector<Eigen::Isometry3d> stereo_calibration_board_poses(const VirtualInstallation& rig,
                                                              const ChessboardSpec& spec, int n, std::uint64_t seed) {
  check_chessboard_spec(spec);
  if (n < 1 || n > 1000)
    throw std::invalid_argument("stereo_calibration_board_poses: n = " + std::to_string(n) + " outside [1, 1000]");
  constexpr double kDeg = std::numbers::pi / 180.0;
  const auto& st = rig.stereo;
  const int w = st.image_width, h = st.image_height;
  const double r_left = max_image_radius(st.left, w, h), r_right = max_image_radius(st.right, w, h);
  const Eigen::Isometry3d right_T_left = st.left_T_right.inverse();
  const Eigen::Vector3d mid_left = 0.5 * st.left_T_right.translation();  // rig centre, left frame
  const Eigen::Vector3d aim_left = st.hub_T_left.inverse() * rig.placement.center_hub;
  const double standoff = (aim_left - mid_left).norm();
  const Eigen::Vector3d axis = (aim_left - mid_left).normalized();
  const Eigen::Vector3d across = (Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitX().dot(axis) * axis).normalized();
  const Eigen::Vector3d down = axis.cross(across);
  const BoardExtent e = extent(spec);
  const Eigen::Vector3d centre_board(0.5 * (e.x0 + e.x1), 0.5 * (e.y0 + e.y1), 0.0);

  struct Candidate {
    Eigen::Isometry3d left_T_board;
    Eigen::Matrix<double, 6, 1> feature;
  };
  std::vector<Candidate> pool;
  const std::size_t wanted = static_cast<std::size_t>(std::max(20 * n, 200));
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const long attempts = 2000L * n + 20000L;
  for (long a = 0; a < attempts && pool.size() < wanted; ++a) {
    const double dist = standoff * (0.6 + 1.6 * unit(rng));
    const double off_x = (unit(rng) - 0.5) * 0.6 * dist, off_y = (unit(rng) - 0.5) * 0.45 * dist;
    const double tilt = (15.0 + 30.0 * unit(rng)) * kDeg, phi = 2.0 * std::numbers::pi * unit(rng);
    const double spin = (unit(rng) - 0.5) * 40.0 * kDeg;
    const Eigen::Vector3d c_left = mid_left + dist * axis + off_x * across + off_y * down;
    // Facing the rig centre (z away from the pair), board x along the image x, then tilted and spun.
    const Eigen::Vector3d z = (c_left - mid_left).normalized();
    const Eigen::Vector3d x = (across - across.dot(z) * z).normalized();
    Eigen::Matrix3d base;
    base << x, z.cross(x), z;
    const Eigen::Vector3d tilt_axis = std::cos(phi) * base.col(0) + std::sin(phi) * base.col(1);
    const Eigen::Matrix3d R = Eigen::AngleAxisd(tilt, tilt_axis).toRotationMatrix() * base *
                              Eigen::AngleAxisd(spin, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    Eigen::Isometry3d left_T_board = Eigen::Isometry3d::Identity();
    left_T_board.linear() = R;
    left_T_board.translation() = c_left - R * centre_board;
    if (!board_in_view(st.left, w, h, r_left, left_T_board, spec)) continue;
    if (!board_in_view(st.right, w, h, r_right, right_T_left * left_T_board, spec)) continue;
    Candidate cand{left_T_board, {}};
    cand.feature << tilt * std::cos(phi) / (20.0 * kDeg), tilt * std::sin(phi) / (20.0 * kDeg), spin / (20.0 * kDeg),
        off_x / (0.1 * standoff), off_y / (0.1 * standoff), (dist - standoff) / (0.2 * standoff);
    pool.push_back(cand);
  }
  if (pool.size() < static_cast<std::size_t>(n)) {
    throw std::runtime_error("stereo_calibration_board_poses: only " + std::to_string(pool.size()) + " of " +
                             std::to_string(n) + " poses keep the " + std::to_string(spec.cols) + "x" +
                             std::to_string(spec.rows) + " board of " + std::to_string(spec.square_mm) +
                             " mm squares inside both images (board too large or squares too small)");
  }
  // Farthest-point sampling: each next pose is the candidate farthest from all chosen so far.
  std::vector<Eigen::Isometry3d> poses{pool.front().left_T_board};
  std::vector<double> nearest(pool.size(), std::numeric_limits<double>::infinity());
  std::size_t last = 0;
  while (poses.size() < static_cast<std::size_t>(n)) {
    std::size_t best = 0;
    for (std::size_t i = 0; i < pool.size(); ++i) {
      nearest[i] = std::min(nearest[i], (pool[i].feature - pool[last].feature).norm());
      if (nearest[i] > nearest[best]) best = i;
    }
    poses.push_back(pool[best].left_T_board);
    last = best;
  }
  return poses;
}

}  // namespace rsms::simulation
