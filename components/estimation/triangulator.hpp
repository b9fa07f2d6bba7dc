#pragma once
// Stereo triangulation of matched disk centroids: undistort both pixels (lens_model), intersect the rays by
// linear least squares (DLT with the point's w = 1), optionally refine by Gauss-Newton on the pixel
// reprojection error, and express the point in the hub frame with hub_T_left (paper §3, [32]).
// Inputs: distorted pixel coordinates uv_left, uv_right (OpenCV convention: origin at the centre of the
// top-left pixel, u right, v down). Outputs: p_hub in mm, and d(p_hub)/d(uL, vL, uR, vR) in mm/px for the
// uncertainty propagation (pose_uncertainty).
#include <Eigen/Core>

#include <span>

#include "components/estimation/lens_model.hpp"
#include "components/estimation/stereo_model.hpp"

namespace rsms::estimation {

enum class TriangulationMethod {
  kLinear,   // DLT in normalised coordinates; exact for exact data; ~0.1 us a point
  kRefined,  // kLinear, then Gauss-Newton on the reprojection error in pixels (both images)
};

struct TriangulatedPoint {
  Eigen::Vector3d p_hub = Eigen::Vector3d::Zero();                                 // mm, hub frame
  Eigen::Matrix<double, 3, 4> d_p_hub_d_uv = Eigen::Matrix<double, 3, 4>::Zero();  // mm/px
  // False when a pixel cannot be undistorted or the point is not in front of both cameras; p_hub is then
  // NaN so that it cannot be used by accident.
  bool valid = false;
};

TriangulatedPoint triangulate_point(const StereoModel& model, const Eigen::Vector2d& uv_left,
                                    const Eigen::Vector2d& uv_right,
                                    TriangulationMethod method = TriangulationMethod::kLinear);

// triangulate_point for pixels already undistorted (n_left = undistort_pixel(model.left, uv_left), n_right
// likewise), bit for bit the same result. Why: recovery pairs each blob with several blobs of the other
// image, and the undistortion (Newton's method) is most of the cost of a point; this way each blob is
// undistorted once per sample.
TriangulatedPoint triangulate_undistorted(const StereoModel& model, const Eigen::Vector2d& uv_left,
                                          const NormalizedPoint& n_left, const Eigen::Vector2d& uv_right,
                                          const NormalizedPoint& n_right,
                                          TriangulationMethod method = TriangulationMethod::kLinear);

// The point alone, mm, hub frame; NaN components when it is not valid.
Eigen::Vector3d triangulate_hub(const StereoModel& model, const Eigen::Vector2d& uv_left,
                                const Eigen::Vector2d& uv_right,
                                TriangulationMethod method = TriangulationMethod::kLinear);

// Pairs i of uv_left and uv_right (same length) into points[i]. Throws std::invalid_argument when the
// three spans differ in length.
void triangulate_hub(const StereoModel& model, std::span<const Eigen::Vector2d> uv_left,
                     std::span<const Eigen::Vector2d> uv_right, std::span<TriangulatedPoint> points,
                     TriangulationMethod method = TriangulationMethod::kLinear);

}  // namespace rsms::estimation
