#pragma once
// The pose of the planar target from the eight labelled blobs of one image, the pose cv::solvePnP(...,
// SOLVEPNP_IPPE) finds, without OpenCV: recovery's monocular prediction (outlier_recovery) made one such call
// per usable image, ~20 us each of cv::Mat allocations, most of the cost of a recovered sample; this takes
// ~1 us. Recovery's gates and predictions read this pose, so it has to be OpenCV's pose: each step below is
// the same mathematical problem OpenCV solves, hence the same solution up to rounding (the test compares the
// two on noisy, mislabelled and displaced images; they agree to ~1e-11), and where the answer is not sure to
// be the same (two IPPE solutions fitting almost equally well, degenerate geometry, a target not flat to
// rounding, a camera matrix with skew) planar_pose_ippe returns nothing and the caller asks cv::solvePnP.
//   1. cv::undistortPoints' normalised coordinates: five fixed-point iterations (undistort_like_opencv; not
//      lens_model's converged Newton: IPPE is given what OpenCV gives it, bit for bit);
//   2. the object in a canonical frame: its centroid at the origin, its plane z = 0;
//   3. the homography canonical plane -> normalised image of Harker & O'Leary (the one OpenCV's IPPE uses):
//      the algebraic least-squares DLT on isotropically normalised points (centroid at the origin, RMS
//      distance sqrt(2)) with the last row of H of unit norm, solved by eliminating the other six entries;
//   4. IPPE (Collins & Bartoli 2014) at the canonical origin: the two rotations whose projection has the
//      homography's Jacobian there, the translation of each by linear least squares over all points, and the
//      one with the smaller reprojection error in normalised coordinates (cv::solvePnP gives IPPE the
//      undistorted points: it ranks them there).
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/LU>

#include <array>
#include <cmath>
#include <optional>

#include "components/estimation/stereo_model.hpp"
#include "components/estimation/target_model.hpp"

namespace rsms::estimation {

constexpr std::size_t kPlanarPosePoints = kDiskCount;
using PlanarObject = std::array<Eigen::Vector3d, kPlanarPosePoints>;
using PlanarImage = std::array<Eigen::Vector2d, kPlanarPosePoints>;

// What cv::undistortPoints(pixels, out, K, D) returns for a camera without skew: x0 = (u - cx) / fx (as
// u * (1 / fx)), then five times x = (x0 - tangential(x)) / radial(x). Not converged near the corners; that
// is the point: it is what cv::solvePnP gives IPPE.
inline Eigen::Vector2d undistort_like_opencv(const CameraIntrinsics& camera, const Eigen::Vector2d& uv) {
  const double ifx = 1. / camera.K(0, 0), ify = 1. / camera.K(1, 1);
  const double k1 = camera.D(0), k2 = camera.D(1), p1 = camera.D(2), p2 = camera.D(3), k3 = camera.D(4);
  const double x0 = (uv.x() - camera.K(0, 2)) * ifx, y0 = (uv.y() - camera.K(1, 2)) * ify;
  double x = x0, y = y0;
  for (int j = 0; j < 5; ++j) {
    const double r2 = x * x + y * y;
    const double icdist = 1 / (1 + ((k3 * r2 + k2) * r2 + k1) * r2);
    if (icdist < 0) return {x0, y0};  // the model folds over: OpenCV gives up the same way
    const double dx = 2 * p1 * x * y + p2 * (r2 + 2 * x * x);
    const double dy = p1 * (r2 + 2 * y * y) + 2 * p2 * x * y;
    x = (x0 - dx) * icdist;
    y = (y0 - dy) * icdist;
  }
  return {x, y};
}

// True when undistort_like_opencv is what cv::undistortPoints does for this camera (no skew, a plain K).
inline bool opencv_undistortion_applies(const CameraIntrinsics& camera) {
  const Eigen::Matrix3d& K = camera.K;
  return K(0, 1) == 0.0 && K(1, 0) == 0.0 && K(2, 0) == 0.0 && K(2, 1) == 0.0 && K(2, 2) == 1.0;
}

namespace planar_pose_detail {

// Isotropic normalisation: p' = s (p - mean) with RMS |p'| = sqrt(2).
struct Normalised {
  std::array<Eigen::Vector2d, kPlanarPosePoints> p;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  double scale = 1.0;
};

inline Normalised normalise(const std::array<Eigen::Vector2d, kPlanarPosePoints>& x) {
  constexpr double n = kPlanarPosePoints;
  Normalised out;
  for (const auto& p : x) out.mean += p;
  out.mean /= n;
  double sum_sq = 0.0;
  for (const auto& p : x) sum_sq += (p - out.mean).squaredNorm();
  out.scale = std::sqrt(2.0 * n / sum_sq);
  for (std::size_t i = 0; i < x.size(); ++i) out.p[i] = out.scale * (x[i] - out.mean);
  return out;
}

}  // namespace planar_pose_detail

// object: the target's points (any frame, flat); pixels: their images (distorted pixels) in `camera`. Returns
// object -> camera as cv::solvePnP(object, pixels, K, D, rvec, tvec, false, SOLVEPNP_IPPE) does, or nothing
// where cv::solvePnP must decide (see above).
inline std::optional<Eigen::Isometry3d> planar_pose_ippe(const CameraIntrinsics& camera, const PlanarObject& object,
                                                         const PlanarImage& pixels) {
  using planar_pose_detail::normalise;
  constexpr std::size_t n = kPlanarPosePoints;
  if (!opencv_undistortion_applies(camera)) return std::nullopt;
  // 1. What cv::solvePnP gives IPPE.
  PlanarImage normalized;
  for (std::size_t i = 0; i < n; ++i) normalized[i] = undistort_like_opencv(camera, pixels[i]);
  // 2. Canonical frame: rows of Rc are the plane's axes (largest spread first) and its normal.
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& p : object) centroid += p;
  centroid /= static_cast<double>(n);
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const auto& p : object) scatter += (p - centroid) * (p - centroid).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> plane(scatter);
  const Eigen::Vector3d spread = plane.eigenvalues();                                             // ascending
  if (!(spread(1) > 1e-9 * spread(2)) || !(spread(0) <= 1e-12 * spread(2))) return std::nullopt;  // line / not flat
  Eigen::Matrix3d Rc;
  Rc.row(0) = plane.eigenvectors().col(2).transpose();
  Rc.row(1) = plane.eigenvectors().col(1).transpose();
  Rc.row(2) = Rc.row(0).cross(Rc.row(1));
  std::array<Eigen::Vector2d, n> X;
  for (std::size_t i = 0; i < n; ++i) X[i] = (Rc * (object[i] - centroid)).head<2>();

  // 3. Homography: rows [a 1 | 0 | -x (a 1)] and [0 | a 1 | -y (a 1)] times h = (g1, g2, k); minimising over
  // g1, g2 for a given k leaves k^T S k with the Schur complement S; k is its least eigenvector.
  const auto A = normalise(X), B = normalise(normalized);
  Eigen::Matrix3d G = Eigen::Matrix3d::Zero(), Cx = Eigen::Matrix3d::Zero(), Cy = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d a1(A.p[i].x(), A.p[i].y(), 1.0);
    const Eigen::Vector3d mx = -B.p[i].x() * a1, my = -B.p[i].y() * a1;
    G += a1 * a1.transpose();
    Cx += a1 * mx.transpose();
    Cy += a1 * my.transpose();
    S += mx * mx.transpose() + my * my.transpose();
  }
  Eigen::Matrix3d Gi;
  bool invertible = false;
  G.computeInverseWithCheck(Gi, invertible, 1e-12 * G.trace());
  if (!invertible) return std::nullopt;
  S -= Cx.transpose() * Gi * Cx + Cy.transpose() * Gi * Cy;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> least(S);
  const Eigen::Vector3d ev = least.eigenvalues();
  if (!(ev(1) - ev(0) > 1e-9 * std::abs(ev(2)))) return std::nullopt;  // no unique homography
  const Eigen::Vector3d k = least.eigenvectors().col(0);
  Eigen::Matrix3d Hn;
  Hn.row(0) = (-Gi * Cx * k).transpose();
  Hn.row(1) = (-Gi * Cy * k).transpose();
  Hn.row(2) = k.transpose();
  Eigen::Matrix3d TA, TBi;
  TA << A.scale, 0, -A.scale * A.mean.x(), 0, A.scale, -A.scale * A.mean.y(), 0, 0, 1;
  TBi << 1 / B.scale, 0, B.mean.x(), 0, 1 / B.scale, B.mean.y(), 0, 0, 1;
  Eigen::Matrix3d H = TBi * Hn * TA;
  if (!(std::abs(H(2, 2)) > 0.0)) return std::nullopt;
  H /= H(2, 2);

  // 4. IPPE. v: the image of the canonical origin; J: the homography's Jacobian there. With Rv turning the
  // optical axis onto v's ray, [I | -v] R[:, 0:2] = tz J gives the upper-left block of Rv^T R as A / gamma
  // (gamma: the largest singular value of A = B^-1 J, B = [I | -v] Rv[:, 0:2]); its third row follows up to
  // sign from unit columns and orthogonality: the two solutions.
  if (!H.allFinite()) return std::nullopt;
  const Eigen::Vector2d v(H(0, 2), H(1, 2));
  Eigen::Matrix2d J;
  J << H(0, 0) - H(2, 0) * H(0, 2), H(0, 1) - H(2, 1) * H(0, 2), H(1, 0) - H(2, 0) * H(1, 2),
      H(1, 1) - H(2, 1) * H(1, 2);
  const Eigen::Vector3d ray = Eigen::Vector3d(v.x(), v.y(), 1.0).normalized();
  Eigen::Matrix3d Rv = Eigen::Matrix3d::Identity();
  const Eigen::Vector3d axis = Eigen::Vector3d::UnitZ().cross(ray);
  const double sin_angle = axis.norm();
  if (sin_angle > 1e-14) Rv = Eigen::AngleAxisd(std::atan2(sin_angle, ray.z()), axis / sin_angle).toRotationMatrix();
  Eigen::Matrix<double, 2, 3> project_at_v;
  project_at_v << 1, 0, -v.x(), 0, 1, -v.y();
  const Eigen::Matrix2d Bm = project_at_v * Rv.leftCols<2>();
  const Eigen::Matrix2d Am = Bm.inverse() * J;
  const double ata00 = Am.col(0).squaredNorm(), ata11 = Am.col(1).squaredNorm(), ata01 = Am.col(0).dot(Am.col(1));
  const double gamma =
      std::sqrt(0.5 * (ata00 + ata11 + std::sqrt((ata00 - ata11) * (ata00 - ata11) + 4 * ata01 * ata01)));
  if (!(gamma > 0.0) || !std::isfinite(gamma)) return std::nullopt;
  const Eigen::Matrix2d Q = Am / gamma;
  // 1 - |column|^2 >= 0 in exact arithmetic; near 0 rounding decides whether OpenCV's square root is NaN.
  const double b1_sq = 1 - Q.col(0).squaredNorm(), b2_sq = 1 - Q.col(1).squaredNorm();
  if (!(b1_sq > 1e-12) || !(b2_sq > 1e-12)) return std::nullopt;
  const double b1 = std::sqrt(b1_sq);
  const double b2 = (Q.col(0).dot(Q.col(1)) <= 0 ? 1.0 : -1.0) * std::sqrt(b2_sq);
  std::array<Eigen::Isometry3d, 2> pose;
  std::array<double, 2> sum_sq{};
  for (std::size_t s = 0; s < 2; ++s) {
    const double sign = s == 0 ? 1.0 : -1.0;
    const Eigen::Vector3d c1(Q(0, 0), Q(1, 0), sign * b1), c2(Q(0, 1), Q(1, 1), sign * b2);
    Eigen::Matrix3d M;
    M << c1, c2, c1.cross(c2);
    const Eigen::Matrix3d R = Rv * M;
    // Translation: each point gives t_x - x t_z = x r_z - r_x and t_y - y t_z = y r_z - r_y (r = R X).
    Eigen::Matrix3d N = Eigen::Matrix3d::Zero();
    Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d r = R.leftCols<2>() * X[i];
      const Eigen::Vector3d ax(1, 0, -normalized[i].x()), ay(0, 1, -normalized[i].y());
      N += ax * ax.transpose() + ay * ay.transpose();
      rhs += ax * (normalized[i].x() * r.z() - r.x()) + ay * (normalized[i].y() * r.z() - r.y());
    }
    const Eigen::Vector3d t = N.inverse() * rhs;
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d p = R.leftCols<2>() * X[i] + t;
      sum_sq[s] += (p.head<2>() / p.z() - normalized[i]).squaredNorm();
    }
    // Back to the object's frame: p_cam = R Rc (p - centroid) + t.
    pose[s].setIdentity();
    pose[s].linear() = R * Rc;
    pose[s].translation() = t - pose[s].linear() * centroid;
  }
  // OpenCV keeps the solution of the smaller error (normalised coordinates, compared in float): too close to
  // call, it decides.
  if (!(std::abs(sum_sq[0] - sum_sq[1]) > 1e-4 * std::max(sum_sq[0], sum_sq[1]))) return std::nullopt;
  const Eigen::Isometry3d& best = sum_sq[1] < sum_sq[0] ? pose[1] : pose[0];
  if (!best.matrix().allFinite()) return std::nullopt;
  return best;
}

}  // namespace rsms::estimation
