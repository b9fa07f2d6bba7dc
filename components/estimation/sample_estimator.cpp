#include "components/estimation/sample_estimator.hpp"

#include <cstdio>
#include <stdexcept>

#include "components/estimation/blob_selection.hpp"

namespace rsms::estimation {
namespace {

using Selected = SelectedBlobs;
constexpr int kMaxSelected = kMaxSelectedBlobs;

Selected select_by_area(std::span<const Blob> blobs, const EstimatorParameters& p) {
  return select_blobs_by_area(blobs, p.min_area_px, p.max_area_px);
}

bool plausible(const BladeAngles& a, double max_abs_deg) {
  return std::abs(a.lag_deg) <= max_abs_deg && std::abs(a.flap_deg) <= max_abs_deg &&
         std::abs(a.pitch_deg) <= max_abs_deg;
}

}  // namespace

std::string to_string(SampleStatus status) {
  switch (status) {
    case SampleStatus::kValid:
      return "VALID";
    case SampleStatus::kRecovered:
      return "RECOVERED";
    case SampleStatus::kDegraded:
      return "DEGRADED";
    case SampleStatus::kInvalid:
      return "INVALID";
    case SampleStatus::kMissing:
      return "MISSING";
  }
  return "UNKNOWN";
}

SampleEstimator::SampleEstimator(const StereoModel& model, const TargetModel& target, const EstimatorParameters& params)
    : model_(model), target_(target), params_(params), layout_(make_matching_layout(model, target)) {
  const RecoveryParameters& r = params.recovery;
  if (!(params.min_area_px >= 0.0 && params.max_area_px > params.min_area_px)) {
    throw std::invalid_argument("estimator: area limits must satisfy 0 <= min_area_px < max_area_px");
  }
  if (!(params.centroid_sigma_px > 0.0)) throw std::invalid_argument("estimator: centroid_sigma_px must be > 0");
  if (r.min_disks < 4 || r.min_disks > kDiskCount) throw std::invalid_argument("estimator: min_disks must be 4..8");
  if (!(r.max_residual_mm > 0.0) || !(r.ambiguity_ratio > 1.0) || !(r.prediction_gate_px > 0.0) ||
      !(r.pose_agreement_deg > 0.0) || r.max_blobs < kDiskCount || r.max_blobs > kMaxSelected) {
    throw std::invalid_argument("estimator: recovery parameters out of range (see outlier_recovery.hpp)");
  }
}

const EstimatorParameters& SampleEstimator::parameters() const { return params_; }
const StereoModel& SampleEstimator::model() const { return model_; }
const TargetModel& SampleEstimator::target() const { return target_; }

SampleEstimate SampleEstimator::estimate(std::span<const Blob> left, std::span<const Blob> right) const {
  SampleEstimate out;
  const RecoveryParameters& rp = params_.recovery;

  // 1. Blob selection by area.
  const Selected sel_left = select_by_area(left, params_);
  const Selected sel_right = select_by_area(right, params_);
  if (sel_left.offered > rp.max_blobs || sel_right.offered > rp.max_blobs || sel_left.count < rp.min_disks ||
      sel_right.count < rp.min_disks) {
    out.reason = "blobs after area selection: left " + std::to_string(sel_left.offered) + ", right " +
                 std::to_string(sel_right.offered) + " (need " + std::to_string(rp.min_disks) + ".." +
                 std::to_string(rp.max_blobs) + " in each image)";
    return out;
  }

  // Every blob undistorted once, for the eight-disk fit and for recovery alike.
  const UndistortedBlobs und_left = undistort_blobs(model_.left, sel_left.span());
  const UndistortedBlobs und_right = undistort_blobs(model_.right, sel_right.span());

  // 2-4. Matching, triangulation and the rigid fit of all eight disks, when both images show eight blobs.
  SolvedAssignment solved;
  bool have_fit = false;
  if (sel_left.count == kDiskCount && sel_right.count == kDiskCount) {
    const auto labels_left = match_disks(sel_left.span(), layout_.left, rp.matching);
    const auto labels_right = match_disks(sel_right.span(), layout_.right, rp.matching);
    if (labels_left && labels_right) {
      const DiskAssignment all{*labels_left, *labels_right};
      solved = solve_assignment(model_, target_, und_left, und_right, all, rp.triangulation);
      have_fit = solved.fit.valid && solved.count == kDiskCount && solved.fit.rms_residual_mm <= rp.max_residual_mm &&
                 plausible(solved.fit.angles, rp.max_abs_angle_deg);
    }
  }
  out.status = SampleStatus::kValid;

  // 5. Recovery when the eight did not give a consistent fit (or there were not eight in each image).
  if (!have_fit) {
    RecoveryResult rec = recover_sample(model_, target_, layout_, und_left, und_right, rp);
    out.reason = std::move(rec.reason);
    if (!rec.recovered) {
      out.status = SampleStatus::kInvalid;
      return out;
    }
    out.status = SampleStatus::kRecovered;
    out.dropped = rec.dropped;
    solved = rec.solution;
  }

  // 6. Quality: the disks used, the residual and the 1-sigma per angle propagated from the centroid noise.
  const auto n = static_cast<std::size_t>(solved.count);
  out.angles = solved.fit.angles;
  out.t_mm = solved.fit.t_mm;
  out.disks_used = solved.count;
  out.residual_mm = solved.fit.rms_residual_mm;
  const PoseUncertainty u = propagate_pose_uncertainty(solved.fit, std::span(solved.p_f0.data(), n),
                                                       std::span(solved.points.data(), n), params_.centroid_sigma_px);
  out.sigma = u.sigma;
  return out;
}

}  // namespace rsms::estimation
