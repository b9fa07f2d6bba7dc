#include "simulation/accuracy_campaign.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "components/estimation/attitude_solver.hpp"
#include "components/estimation/triangulator.hpp"

namespace rsms::simulation {
namespace {

// The ideal pipeline: the true label of every blob, linear triangulation, the SVD fit.
std::array<double, 3> ideal_error(const estimation::StereoModel& model, const estimation::TargetModel& target,
                                  const SimulatedSample& s, const Table3Pose& pose) {
  std::array<int, estimation::kDiskCount> l{}, r{};
  l.fill(-1);
  r.fill(-1);
  for (std::size_t b = 0; b < s.left.blobs.size(); ++b)
    if (s.left.disk_of_blob[b] >= 0) l[static_cast<std::size_t>(s.left.disk_of_blob[b])] = static_cast<int>(b);
  for (std::size_t b = 0; b < s.right.blobs.size(); ++b)
    if (s.right.disk_of_blob[b] >= 0) r[static_cast<std::size_t>(s.right.disk_of_blob[b])] = static_cast<int>(b);
  std::vector<Eigen::Vector3d> p0, p;
  for (std::size_t i = 0; i < estimation::kDiskCount; ++i) {
    if (l[i] < 0 || r[i] < 0) continue;
    p0.push_back(target.p_f0_hub[i]);
    p.push_back(estimation::triangulate_hub(model, s.left.blobs[static_cast<std::size_t>(l[i])].uv,
                                            s.right.blobs[static_cast<std::size_t>(r[i])].uv,
                                            estimation::TriangulationMethod::kLinear));
  }
  const auto fit = estimation::fit_attitude_svd(p0, p);
  return {fit.angles.lag_deg - pose.lag_deg, fit.angles.flap_deg - pose.flap_deg,
          fit.angles.pitch_deg - pose.pitch_deg};
}

}  // namespace

std::string bound_verdict(int cases, int invalid, const std::array<double, 3>& max_abs_error_deg, double bound_deg) {
  char why[96];
  if (cases == 0) return "NOT met: no case";
  if (invalid > 0) {
    std::snprintf(why, sizeof why, "NOT met: %d of %d cases INVALID", invalid, cases);
    return why;
  }
  double worst = 0.0;
  for (const double e : max_abs_error_deg) worst = std::isnan(e) ? e : std::max(worst, e);  // NaN is never within
  if (!(worst <= bound_deg)) {
    std::snprintf(why, sizeof why, "NOT met: max |error| %.3f deg > %g", worst, bound_deg);
    return why;
  }
  return "met";
}

ScoredEstimate score_estimate(const estimation::SampleEstimate& e, const Table3Pose& pose) {
  ScoredEstimate s;
  s.output = e.status != estimation::SampleStatus::kInvalid;
  if (!s.output) return s;
  s.error_deg = {e.angles.lag_deg - pose.lag_deg, e.angles.flap_deg - pose.flap_deg,
                 e.angles.pitch_deg - pose.pitch_deg};
  for (double v : s.error_deg) s.wrong = s.wrong || std::abs(v) > kWrongThresholdDeg;
  return s;
}

CampaignResult run_centroid_campaign(const VirtualInstallation& rig, const CampaignOptions& options,
                                     const estimation::EstimatorParameters& params) {
  const estimation::TargetModel target = target_for(rig, options.pattern);
  const CentroidProjector projector(rig.stereo, target);
  const estimation::SampleEstimator estimator(rig.stereo, target, params);
  CampaignResult result;
  CampaignSummary& sum = result.summary;
  for (const Table3Pose& pose : table3_poses()) {
    ProjectionOptions po;
    po.noise_sigma_px = options.noise_px;
    po.fault = options.fault;
    po.seed = options.seed * 1000 + static_cast<std::uint64_t>(pose.case_number);
    const SimulatedSample s =
        projector.project(blade_rotation(pose.lag_deg, pose.flap_deg, pose.pitch_deg), Eigen::Vector3d::Zero(), po);
    CaseResult c;
    c.pose = pose;
    c.fault = s.fault_description;
    c.estimate = estimator.estimate(s.left.blobs, s.right.blobs);
    c.ideal_error_deg = ideal_error(rig.stereo, target, s, pose);
    ++sum.cases;
    for (int k = 0; k < 3; ++k) {
      sum.ideal_max_abs_error_deg[static_cast<std::size_t>(k)] =
          std::max(sum.ideal_max_abs_error_deg[static_cast<std::size_t>(k)],
                   std::abs(c.ideal_error_deg[static_cast<std::size_t>(k)]));
    }
    const ScoredEstimate scored = score_estimate(c.estimate, pose);
    c.error_deg = scored.error_deg;
    c.wrong = scored.wrong;
    if (!scored.output) {
      ++sum.invalid;
    } else {
      (c.estimate.status == estimation::SampleStatus::kRecovered ? sum.recovered : sum.valid) += 1;
      for (std::size_t k = 0; k < 3; ++k) {
        sum.max_abs_error_deg[k] = std::max(sum.max_abs_error_deg[k], std::abs(c.error_deg[k]));
        sum.mean_error_deg[k] += c.error_deg[k];
      }
      sum.wrong += c.wrong ? 1 : 0;
    }
    result.cases.push_back(std::move(c));
  }
  const int outputs = sum.valid + sum.recovered;
  for (auto& m : sum.mean_error_deg) m = outputs > 0 ? m / outputs : 0.0;
  return result;
}

}  // namespace rsms::simulation
