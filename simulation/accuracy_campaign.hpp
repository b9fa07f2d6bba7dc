#pragma once
// The centroid-level accuracy campaign of issue 3 item 9: the 40 poses of the paper's Table 3 through the
// virtual rig with Gaussian centroid noise and optional blob faults, estimated by the full sample estimator
// and by the ideal pipeline (true labels, linear triangulation, SVD fit) on the same noisy centroids.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "components/estimation/sample_estimator.hpp"
#include "simulation/centroid_projector.hpp"
#include "simulation/table3_poses.hpp"
#include "simulation/virtual_installation.hpp"

namespace rsms::simulation {

// Default centroid noise of the campaign, px (1 sigma per axis): simulation/docs/README.md says why.
inline constexpr double kDefaultCentroidNoisePx = 0.05;
// An output not marked INVALID whose error exceeds this on any angle is `wrong` (HLR-REC-002), deg.
inline constexpr double kWrongThresholdDeg = 0.5;

struct CampaignOptions {
  estimation::Pattern pattern = estimation::Pattern::C;
  double noise_px = kDefaultCentroidNoisePx;
  BlobFault fault = BlobFault::kNone;
  std::uint64_t seed = 1;  // case i uses seed * 1000 + i
};

// An estimate against the pose it should have found: the error of each angle (estimate - truth; zero when
// INVALID) and whether it is `wrong` (an output not marked INVALID off by more than kWrongThresholdDeg).
struct ScoredEstimate {
  bool output = false;  // not INVALID
  std::array<double, 3> error_deg{};
  bool wrong = false;
};
ScoredEstimate score_estimate(const estimation::SampleEstimate& estimate, const Table3Pose& pose);

struct CaseResult {
  Table3Pose pose;
  estimation::SampleEstimate estimate;
  std::array<double, 3> error_deg{};        // estimate - truth: lag, flap, pitch (0 when INVALID)
  std::array<double, 3> ideal_error_deg{};  // the ideal pipeline's error on the same centroids
  std::string fault;                        // what was injected
  bool wrong = false;
};

struct CampaignSummary {
  int cases = 0, valid = 0, recovered = 0, invalid = 0, wrong = 0;
  std::array<double, 3> max_abs_error_deg{};  // over outputs not marked INVALID
  std::array<double, 3> mean_error_deg{};
  std::array<double, 3> ideal_max_abs_error_deg{};
};

struct CampaignResult {
  std::vector<CaseResult> cases;
  CampaignSummary summary;
};

// The verdict on one accuracy bound (deg) over a campaign: "met" only when every case gave an output (none
// INVALID) and the largest |error| of any angle is within the bound. An INVALID case is a pose for which the
// bound was not shown, so leaving it out of the verdict would let a campaign pass on the cases it managed.
// Otherwise "NOT met" with why ("NOT met: 2 of 40 cases INVALID", "NOT met: max |error| 0.132 deg > 0.1").
std::string bound_verdict(int cases, int invalid, const std::array<double, 3>& max_abs_error_deg, double bound_deg);

CampaignResult run_centroid_campaign(const VirtualInstallation& rig, const CampaignOptions& options,
                                     const estimation::EstimatorParameters& params = {});

}  // namespace rsms::simulation
