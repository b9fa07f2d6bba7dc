#include "tools/calibration/hub_registration.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "components/estimation/disk_matcher.hpp"
#include "components/estimation/triangulator.hpp"

namespace rsms::calibration {
namespace {

std::vector<Eigen::Vector2d> disk_candidates(const std::vector<estimation::Blob>& blobs,
                                             const RegistrationParameters& p) {
  std::vector<Eigen::Vector2d> uv;
  for (const estimation::Blob& b : blobs) {
    if (b.area_px >= p.min_area_px && b.area_px <= p.max_area_px) uv.push_back(b.uv);
  }
  return uv;
}

}  // namespace

HubRegistrationResult register_hub(const estimation::StereoModel& calibrated,
                                   const Eigen::Isometry3d& nominal_hub_T_left, const estimation::TargetModel& target,
                                   std::span<const FixtureView> views, const RegistrationParameters& params) {
  estimation::StereoModel nominal = calibrated;
  nominal.hub_T_left = nominal_hub_T_left;
  const estimation::MatchingLayout layout = estimation::make_matching_layout(nominal, target);
  estimation::StereoModel in_left = calibrated;  // triangulates into the left-camera frame
  in_left.hub_T_left = Eigen::Isometry3d::Identity();

  HubRegistrationResult result;
  std::vector<Eigen::Vector3d> p_left, p_hub;
  std::vector<std::size_t> first_point;  // index in p_left of each used view's first disk
  std::vector<std::string> used_names;
  for (const FixtureView& v : views) {
    const auto uv_left = disk_candidates(v.left, params);
    const auto uv_right = disk_candidates(v.right, params);
    std::string why;
    if (uv_left.size() != estimation::kDiskCount || uv_right.size() != estimation::kDiskCount) {
      why = std::to_string(uv_left.size()) + " left and " + std::to_string(uv_right.size()) +
            " right blobs within the area bounds; 8 each are needed";
    }
    std::optional<estimation::DiskLabels> labels_left, labels_right;
    if (why.empty()) {
      labels_left = estimation::match_disks(uv_left, layout.left);
      labels_right = estimation::match_disks(uv_right, layout.right);
      if (!labels_left || !labels_right)
        why = "the disks cannot be matched in the " + std::string(!labels_left ? "left" : "right") + " image";
    }
    std::vector<Eigen::Vector3d> view_left, view_hub;
    const Eigen::Matrix3d R = estimation::rotation_from_angles(v.pose);
    for (int i = 0; why.empty() && i < estimation::kDiskCount; ++i) {
      const auto p = estimation::triangulate_point(in_left, uv_left[(*labels_left)[i]], uv_right[(*labels_right)[i]],
                                                   estimation::TriangulationMethod::kRefined);
      if (!p.valid) {
        why = std::string("disk ") + estimation::kDiskLetters[i] + " cannot be triangulated";
        break;
      }
      view_left.push_back(p.p_hub);  // in the left frame: in_left has hub_T_left = identity
      view_hub.push_back(R * target.p_f0_hub[i] + v.t_mm);
    }
    if (!why.empty()) {
      result.rejected.push_back({v.name, why});
      continue;
    }
    first_point.push_back(p_left.size());
    used_names.push_back(v.name);
    p_left.insert(p_left.end(), view_left.begin(), view_left.end());
    p_hub.insert(p_hub.end(), view_hub.begin(), view_hub.end());
  }
  result.views_used = static_cast<int>(first_point.size());
  if (result.views_used == 0) {
    std::ostringstream why;
    why << "hub registration: none of the " << views.size() << " fixture views is usable";
    for (const auto& r : result.rejected) why << "\n  " << r.name << ": " << r.reason;
    throw std::runtime_error(why.str());
  }
  const auto n = static_cast<Eigen::Index>(p_left.size());
  Eigen::Matrix3Xd src(3, n), dst(3, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    src.col(i) = p_left[static_cast<std::size_t>(i)];
    dst.col(i) = p_hub[static_cast<std::size_t>(i)];
  }
  result.hub_T_left.matrix() = Eigen::umeyama(src, dst, false);
  double sum_sq = 0.0;
  std::size_t worst_view = 0;
  double worst_rms = -1.0;
  for (std::size_t v = 0; v < first_point.size(); ++v) {
    double view_sq = 0.0;
    for (int i = 0; i < estimation::kDiskCount; ++i) {
      const std::size_t k = first_point[v] + static_cast<std::size_t>(i);
      const double e = (result.hub_T_left * p_left[k] - p_hub[k]).norm();
      result.max_residual_mm = std::max(result.max_residual_mm, e);
      view_sq += e * e;
    }
    sum_sq += view_sq;
    const double rms = std::sqrt(view_sq / estimation::kDiskCount);
    result.view_rms_mm.push_back(rms);
    if (rms > worst_rms) {
      worst_rms = rms;
      worst_view = v;
    }
  }
  result.rms_residual_mm = std::sqrt(sum_sq / static_cast<double>(n));
  if (!(result.rms_residual_mm <= params.max_rms_residual_mm)) {
    std::ostringstream why;
    why << "hub registration: RMS residual " << result.rms_residual_mm << " mm exceeds the bound "
        << params.max_rms_residual_mm << " mm (worst view: " << used_names[worst_view] << ", " << worst_rms
        << " mm); check the fixture poses and the stereo calibration";
    throw std::runtime_error(why.str());
  }
  return result;
}

}  // namespace rsms::calibration
