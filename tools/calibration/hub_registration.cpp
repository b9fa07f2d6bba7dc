#include "tools/calibration/hub_registration.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "components/estimation/lens_model.hpp"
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

// Which blob is which disk, from the known pose: the disks are projected with the calibration and a
// hub_T_left guess, the predicted set is moved onto the blobs' mean (a wrong guess shifts every disk alike),
// and each disk takes the nearest blob. Refused (nothing) when two disks take one blob or a blob lies further
// than a third of the smallest predicted disk spacing from its disk.
std::optional<std::array<int, estimation::kDiskCount>> label_by_prediction(
    const std::vector<Eigen::Vector2d>& uv, const estimation::CameraIntrinsics& camera,
    const std::array<Eigen::Vector3d, estimation::kDiskCount>& p_cam) {
  std::array<Eigen::Vector2d, estimation::kDiskCount> predicted;
  Eigen::Vector2d mean_predicted = Eigen::Vector2d::Zero(), mean_blobs = Eigen::Vector2d::Zero();
  for (int i = 0; i < estimation::kDiskCount; ++i) {
    if (!(p_cam[static_cast<std::size_t>(i)].z() > 0.0)) return std::nullopt;
    predicted[static_cast<std::size_t>(i)] =
        estimation::project_to_pixel(camera, p_cam[static_cast<std::size_t>(i)]).uv;
    mean_predicted += predicted[static_cast<std::size_t>(i)] / estimation::kDiskCount;
    mean_blobs += uv[static_cast<std::size_t>(i)] / estimation::kDiskCount;
  }
  double spacing = 1e300;
  for (int i = 0; i < estimation::kDiskCount; ++i) {
    for (int j = i + 1; j < estimation::kDiskCount; ++j) {
      spacing =
          std::min(spacing, (predicted[static_cast<std::size_t>(i)] - predicted[static_cast<std::size_t>(j)]).norm());
    }
  }
  std::array<int, estimation::kDiskCount> labels{};
  std::array<bool, estimation::kDiskCount> taken{};
  for (int i = 0; i < estimation::kDiskCount; ++i) {
    const Eigen::Vector2d expected = predicted[static_cast<std::size_t>(i)] - mean_predicted + mean_blobs;
    int best = -1;
    for (int b = 0; b < estimation::kDiskCount; ++b) {
      if (best < 0 || (uv[static_cast<std::size_t>(b)] - expected).norm() <
                          (uv[static_cast<std::size_t>(best)] - expected).norm()) {
        best = b;
      }
    }
    if (taken[static_cast<std::size_t>(best)] ||
        (uv[static_cast<std::size_t>(best)] - expected).norm() > spacing / 3.0) {
      return std::nullopt;
    }
    taken[static_cast<std::size_t>(best)] = true;
    labels[static_cast<std::size_t>(i)] = best;
  }
  return labels;
}

}  // namespace

namespace {

struct Correspondences {
  std::vector<Eigen::Vector3d> p_left, p_hub;
  std::vector<std::size_t> first_point;  // index in p_left of each used view's first disk
  std::vector<std::string> used_names;
  std::vector<RejectedFixtureView> rejected;
};

// Labels every view's disks from its pose and `guess`, triangulates them in the left frame and pairs them
// with their known hub positions.
Correspondences correspond(const estimation::StereoModel& calibrated, const Eigen::Isometry3d& guess,
                           const estimation::TargetModel& target, std::span<const FixtureView> views,
                           const RegistrationParameters& params) {
  estimation::StereoModel in_left = calibrated;  // triangulates into the left-camera frame
  in_left.hub_T_left = Eigen::Isometry3d::Identity();
  const Eigen::Isometry3d right_T_left = calibrated.left_T_right.inverse();
  Correspondences c;
  for (const FixtureView& v : views) {
    const auto uv_left = disk_candidates(v.left, params);
    const auto uv_right = disk_candidates(v.right, params);
    std::string why;
    if (uv_left.size() != estimation::kDiskCount || uv_right.size() != estimation::kDiskCount) {
      why = std::to_string(uv_left.size()) + " left and " + std::to_string(uv_right.size()) +
            " right blobs within the area bounds; 8 each are needed";
    }
    const Eigen::Matrix3d R = estimation::rotation_from_angles(v.pose);
    std::array<Eigen::Vector3d, estimation::kDiskCount> hub{}, in_left_guess{}, in_right_guess{};
    for (std::size_t i = 0; i < estimation::kDiskCount; ++i) {
      hub[i] = R * target.p_f0_hub[i] + v.t_mm;
      in_left_guess[i] = guess.inverse() * hub[i];
      in_right_guess[i] = right_T_left * in_left_guess[i];
    }
    std::optional<std::array<int, estimation::kDiskCount>> labels_left, labels_right;
    if (why.empty()) {
      labels_left = label_by_prediction(uv_left, calibrated.left, in_left_guess);
      labels_right = label_by_prediction(uv_right, calibrated.right, in_right_guess);
      if (!labels_left || !labels_right) {
        why = "the blobs of the " + std::string(!labels_left ? "left" : "right") +
              " image do not fit the disks predicted at the fixture pose";
      }
    }
    std::vector<Eigen::Vector3d> view_left;
    for (int i = 0; why.empty() && i < estimation::kDiskCount; ++i) {
      const auto p = estimation::triangulate_point(in_left, uv_left[static_cast<std::size_t>((*labels_left)[i])],
                                                   uv_right[static_cast<std::size_t>((*labels_right)[i])],
                                                   estimation::TriangulationMethod::kRefined);
      if (!p.valid) {
        why = std::string("disk ") + estimation::kDiskLetters[i] + " cannot be triangulated";
        break;
      }
      view_left.push_back(p.p_hub);  // in the left frame: in_left has hub_T_left = identity
    }
    if (!why.empty()) {
      c.rejected.push_back({v.name, why});
      continue;
    }
    c.first_point.push_back(c.p_left.size());
    c.used_names.push_back(v.name);
    c.p_left.insert(c.p_left.end(), view_left.begin(), view_left.end());
    c.p_hub.insert(c.p_hub.end(), hub.begin(), hub.end());
  }
  return c;
}

Eigen::Isometry3d fit(const Correspondences& c) {
  const auto n = static_cast<Eigen::Index>(c.p_left.size());
  Eigen::Matrix3Xd src(3, n), dst(3, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    src.col(i) = c.p_left[static_cast<std::size_t>(i)];
    dst.col(i) = c.p_hub[static_cast<std::size_t>(i)];
  }
  Eigen::Isometry3d T;
  T.matrix() = Eigen::umeyama(src, dst, false);
  return T;
}

}  // namespace

HubRegistrationResult register_hub(const estimation::StereoModel& calibrated,
                                   const Eigen::Isometry3d& nominal_hub_T_left, const estimation::TargetModel& target,
                                   std::span<const FixtureView> views, const RegistrationParameters& params) {
  // Labelled with the nominal transform, fitted, then labelled again with the fit (a nominal off by a few
  // degrees can leave a view unlabelled that the fit labels) and fitted again.
  Correspondences c = correspond(calibrated, nominal_hub_T_left, target, views, params);
  if (!c.first_point.empty()) c = correspond(calibrated, fit(c), target, views, params);
  HubRegistrationResult result;
  result.rejected = c.rejected;
  result.views_used = static_cast<int>(c.first_point.size());
  if (result.views_used == 0) {
    std::ostringstream why;
    why << "hub registration: none of the " << views.size() << " fixture views is usable";
    for (const auto& r : result.rejected) why << "\n  " << r.name << ": " << r.reason;
    throw std::runtime_error(why.str());
  }
  result.hub_T_left = fit(c);
  double sum_sq = 0.0;
  std::size_t worst_view = 0;
  double worst_rms = -1.0;
  for (std::size_t v = 0; v < c.first_point.size(); ++v) {
    double view_sq = 0.0;
    for (int i = 0; i < estimation::kDiskCount; ++i) {
      const std::size_t k = c.first_point[v] + static_cast<std::size_t>(i);
      const double e = (result.hub_T_left * c.p_left[k] - c.p_hub[k]).norm();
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
  result.rms_residual_mm = std::sqrt(sum_sq / static_cast<double>(c.p_left.size()));
  if (!(result.rms_residual_mm <= params.max_rms_residual_mm)) {
    std::ostringstream why;
    why << "hub registration: RMS residual " << result.rms_residual_mm << " mm exceeds the bound "
        << params.max_rms_residual_mm << " mm (worst view: " << c.used_names[worst_view] << ", " << worst_rms
        << " mm); check the fixture poses and the stereo calibration";
    throw std::runtime_error(why.str());
  }
  return result;
}

}  // namespace rsms::calibration
