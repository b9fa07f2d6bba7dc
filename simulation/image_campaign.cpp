#include "simulation/image_campaign.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "components/estimation/attitude_solver.hpp"
#include "components/estimation/triangulator.hpp"
#include "simulation/accuracy_campaign.hpp"
#include "simulation/camera_blobs.hpp"
#include "simulation/centroid_projector.hpp"

namespace rsms::simulation {
namespace {

// One camera's blob set (within the estimator's area bounds) against the true disk centres: which blob is
// which disk (the nearest within match_px; -1 when none), and what is wrong ("" when it is exactly the eight
// disks).
struct TrueLabels {
  std::vector<Eigen::Vector2d> uv;  // the blobs within the area bounds
  std::array<int, estimation::kDiskCount> blob_of_disk{};
  std::string problem;
};

TrueLabels label_by_truth(const std::vector<estimation::Blob>& blobs,
                          const std::array<Eigen::Vector2d, estimation::kDiskCount>& disks,
                          const estimation::EstimatorParameters& params, double match_px) {
  TrueLabels t;
  for (const auto& b : blobs) {
    if (b.area_px >= params.min_area_px && b.area_px <= params.max_area_px) t.uv.push_back(b.uv);
  }
  std::vector<bool> is_disk(t.uv.size(), false);
  for (int i = 0; i < estimation::kDiskCount; ++i) {
    int& best = t.blob_of_disk[static_cast<std::size_t>(i)];
    best = -1;
    for (std::size_t b = 0; b < t.uv.size(); ++b) {
      const double d = (t.uv[b] - disks[static_cast<std::size_t>(i)]).norm();
      if (d > match_px) continue;
      is_disk[b] = true;
      if (best < 0 || d < (t.uv[static_cast<std::size_t>(best)] - disks[static_cast<std::size_t>(i)]).norm()) {
        best = static_cast<int>(b);
      }
    }
    if (best < 0)
      t.problem += std::string(t.problem.empty() ? "" : ", ") + "disk " + estimation::kDiskLetters[i] + " missing";
  }
  const auto extra = std::count(is_disk.begin(), is_disk.end(), false);
  if (extra > 0) t.problem += (t.problem.empty() ? "" : ", ") + std::to_string(extra) + " blob(s) that are no disk";
  return t;
}

// The ideal pipeline on the same blobs: true labels, linear triangulation with the calibration, SVD fit.
// NaN when a disk has no blob in one of the images.
std::array<double, 3> ideal_error(const estimation::StereoModel& calibration, const estimation::TargetModel& target,
                                  const TrueLabels& l, const TrueLabels& r, const Table3Pose& pose) {
  std::vector<Eigen::Vector3d> p0, p;
  for (std::size_t i = 0; i < estimation::kDiskCount; ++i) {
    if (l.blob_of_disk[i] < 0 || r.blob_of_disk[i] < 0) {
      const double nan = std::numeric_limits<double>::quiet_NaN();
      return {nan, nan, nan};
    }
    p0.push_back(target.p_f0_hub[i]);
    p.push_back(estimation::triangulate_hub(calibration, l.uv[static_cast<std::size_t>(l.blob_of_disk[i])],
                                            r.uv[static_cast<std::size_t>(r.blob_of_disk[i])],
                                            estimation::TriangulationMethod::kLinear));
  }
  const auto fit = estimation::fit_attitude_svd(p0, p);
  return {fit.angles.lag_deg - pose.lag_deg, fit.angles.flap_deg - pose.flap_deg,
          fit.angles.pitch_deg - pose.pitch_deg};
}

}  // namespace

ImageCampaignResult run_image_campaign(const VirtualInstallation& rig, const estimation::StereoModel& calibration,
                                       const ImageCampaignOptions& options,
                                       const estimation::EstimatorParameters& params) {
  const estimation::TargetModel target = target_for(rig, options.pattern);
  RenderOptions ro;
  ro.noise = options.noise;
  ro.jitter = options.jitter;
  ro.sun = options.sun;
  ro.seed = options.seed;
  const StereoRenderer renderer(rig, target, ro);
  const CentroidProjector truth(rig.stereo, target);
  const estimation::SampleEstimator estimator(calibration, target, params);
  smart_camera::BlobExtractor extractor(options.camera);

  ImageCampaignResult result;
  ImageCampaignSummary& sum = result.summary;
  sum.min_abs_error_deg.fill(std::numeric_limits<double>::infinity());
  for (const Table3Pose& pose : table3_poses()) {
    const auto images = renderer.render(pose.lag_deg, pose.flap_deg, pose.pitch_deg, Eigen::Vector3d::Zero(),
                                        static_cast<std::uint64_t>(pose.case_number));
    const SmartCameraOutput left = camera_blobs(images[0], extractor);
    const SmartCameraOutput right = camera_blobs(images[1], extractor);
    ImageCaseResult c;
    c.pose = pose;
    c.blobs = {static_cast<int>(left.blobs.size()), static_cast<int>(right.blobs.size())};
    c.flags = {left.flags, right.flags};
    const auto centres =
        truth.project_centres(blade_rotation(pose.lag_deg, pose.flap_deg, pose.pitch_deg), Eigen::Vector3d::Zero());
    const TrueLabels tl = label_by_truth(left.blobs, centres[0], params, options.blob_match_px);
    const TrueLabels tr = label_by_truth(right.blobs, centres[1], params, options.blob_match_px);
    const std::string& l = tl.problem;
    const std::string& r = tr.problem;
    c.raw_blobs_wrong = !l.empty() || !r.empty();
    if (!l.empty()) c.blob_problem = "left: " + l;
    if (!r.empty()) c.blob_problem += (l.empty() ? "" : "; ") + std::string("right: ") + r;
    c.ideal_error_deg = ideal_error(calibration, target, tl, tr, pose);
    for (std::size_t k = 0; k < 3; ++k) {
      if (std::isfinite(c.ideal_error_deg[k])) {
        sum.ideal_max_abs_error_deg[k] = std::max(sum.ideal_max_abs_error_deg[k], std::abs(c.ideal_error_deg[k]));
      }
    }
    c.estimate = estimator.estimate(left.blobs, right.blobs);
    ++sum.cases;
    const ScoredEstimate scored = score_estimate(c.estimate, pose);
    c.error_deg = scored.error_deg;
    c.wrong = scored.wrong;
    if (!scored.output) {
      ++sum.invalid;
    } else {
      (c.estimate.status == estimation::SampleStatus::kRecovered ? sum.recovered : sum.valid) += 1;
      for (std::size_t k = 0; k < 3; ++k) {
        sum.max_abs_error_deg[k] = std::max(sum.max_abs_error_deg[k], std::abs(c.error_deg[k]));
        sum.min_abs_error_deg[k] = std::min(sum.min_abs_error_deg[k], std::abs(c.error_deg[k]));
        sum.mean_error_deg[k] += c.error_deg[k];
      }
      sum.wrong += c.wrong ? 1 : 0;
    }
    if (c.raw_blobs_wrong) {
      ++sum.raw_blobs_wrong;
      if (c.wrong || c.estimate.status == estimation::SampleStatus::kInvalid) ++sum.wrong_blobs_after_recovery;
    }
    result.cases.push_back(std::move(c));
  }
  const int outputs = sum.valid + sum.recovered;
  for (auto& m : sum.mean_error_deg) m = outputs > 0 ? m / outputs : 0.0;
  if (outputs == 0) sum.min_abs_error_deg.fill(0.0);
  return result;
}

}  // namespace rsms::simulation
