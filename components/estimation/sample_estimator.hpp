#pragma once
// The estimation of one stereo sample, top to bottom (ARCHITECTURE §2): blobs of both images -> selection
// by area -> disk matching -> triangulation -> rigid fit -> 7-of-8 recovery when the fit is inconsistent ->
// quality (status, disks used, dropped disk, residual, 1-sigma per angle) -> SampleEstimate.
// Pure core: values in, a value out; no I/O, no clock, no DDS.
#include <Eigen/Core>

#include <span>
#include <string>

#include "components/estimation/blob.hpp"
#include "components/estimation/disk_matcher.hpp"
#include "components/estimation/outlier_recovery.hpp"
#include "components/estimation/pose_uncertainty.hpp"
#include "components/estimation/stereo_model.hpp"
#include "components/estimation/target_model.hpp"

namespace rsms::estimation {

// What became of a sample (ARCHITECTURE §4). The estimator itself yields kValid, kRecovered or kInvalid;
// kDegraded (one camera, monocular pose) and kMissing (no frame) are set by the components around it.
enum class SampleStatus { kValid, kRecovered, kDegraded, kInvalid, kMissing };

std::string to_string(SampleStatus status);  // "VALID", "RECOVERED", "DEGRADED", "INVALID", "MISSING"

struct EstimatorParameters {
  // Blob selection: blobs outside [min_area_px, max_area_px] are not disks (noise specks, sun glare).
  // The virtual rig's disks span 100..3000 px (pattern A at the extreme poses); see docs.
  double min_area_px = 30.0;
  double max_area_px = 6000.0;
  // 1-sigma centroid noise per image axis assumed for the reported uncertainty, px (docs: why 0.05).
  double centroid_sigma_px = 0.05;
  // Recovery and the acceptance of any fit: min disks, residual bound, ambiguity ratio, gates, methods.
  RecoveryParameters recovery;
};

struct SampleEstimate {
  SampleStatus status = SampleStatus::kInvalid;
  BladeAngles angles;                              // degrees (meaningless when INVALID)
  Eigen::Vector3d t_mm = Eigen::Vector3d::Zero();  // bearing deformation, hub frame, mm
  AngleSigma sigma;                                // 1-sigma per angle, degrees
  int disks_used = 0;
  char dropped = '\0';       // the disk left out by recovery, '\0' when none
  double residual_mm = 0.0;  // rigid-fit RMS residual of the disks used, mm
  std::string reason;        // why INVALID, or what recovery did; empty when VALID
};

class SampleEstimator {
 public:
  // Derives the matching layout from the model and target (throws std::invalid_argument if the columns do
  // not appear side by side in both images) and checks the parameters (throws std::invalid_argument).
  SampleEstimator(const StereoModel& model, const TargetModel& target, const EstimatorParameters& params = {});

  // left, right: every blob each camera reported, any order.
  SampleEstimate estimate(std::span<const Blob> left, std::span<const Blob> right) const;

  const MatchingLayout& layout() const { return layout_; }
  // Out of line so that the core's own tests measure them: an inline accessor's coverage is counted where an
  // airborne .cpp instantiates it, here the shells, which the core tests do not run (certification/docs).
  const EstimatorParameters& parameters() const;
  const StereoModel& model() const;
  const TargetModel& target() const;

 private:
  StereoModel model_;
  TargetModel target_;
  EstimatorParameters params_;
  MatchingLayout layout_;
};

}  // namespace rsms::estimation
