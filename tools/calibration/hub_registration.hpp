#pragma once
// Registration of the stereo pair in the hub frame, hub_T_left (issue 4 item 4; paper §3: "the
// transformation relationship, which is obtained through a calibration procedure"). The blade is held by a
// fixture at known angles (and known bearing offset, normally zero) while the pair takes a view of the
// target: each disk is triangulated in the left-camera frame with the stereo calibration, its hub position
// is known from the target geometry and the fixture pose, and hub_T_left is the rigid transform that maps
// the first onto the second over every disk of every view, by least squares (Umeyama/Kabsch via SVD, no
// scale). Ground tool; pure function on values.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <span>
#include <string>
#include <vector>

#include "components/estimation/blade_angles.hpp"
#include "components/estimation/blob.hpp"
#include "components/estimation/stereo_model.hpp"
#include "components/estimation/target_model.hpp"

namespace rsms::calibration {

// One view of the target at a known fixture pose.
struct FixtureView {
  std::string name;                    // for messages, e.g. the image file names
  std::vector<estimation::Blob> left;  // every blob each camera reported
  std::vector<estimation::Blob> right;
  estimation::BladeAngles pose;                    // the fixture's angles, degrees
  Eigen::Vector3d t_mm = Eigen::Vector3d::Zero();  // the fixture's bearing offset, hub frame, mm
};

struct RegistrationParameters {
  double min_area_px = 30.0;  // blob selection, as the estimator's (EstimatorParameters)
  double max_area_px = 6000.0;
  // The registration is refused when the RMS distance between triangulated and known disk positions
  // exceeds this: a wrong fixture pose, a mislabelled disk or a bad stereo calibration, never a result.
  double max_rms_residual_mm = 0.2;
};

struct RejectedFixtureView {
  std::string name;
  std::string reason;
};

struct HubRegistrationResult {
  Eigen::Isometry3d hub_T_left = Eigen::Isometry3d::Identity();
  double rms_residual_mm = 0.0;  // over every disk used
  double max_residual_mm = 0.0;
  int views_used = 0;
  std::vector<double> view_rms_mm;  // per view used, in order
  std::vector<RejectedFixtureView> rejected;
};

// `calibrated`: the stereo calibration (its hub_T_left is ignored). `nominal_hub_T_left`: the installation
// drawing's value, only used to tell which blob is which disk (predicted at the fixture pose); a few degrees and
// millimetres off is fine. Views without exactly eight blobs within the area bounds in each image, or whose
// blobs do not fit the disks predicted at the fixture pose, or cannot be triangulated, are rejected with the reason.
// Throws std::runtime_error when no view is usable or when the residual exceeds the bound (naming the value, the bound
// and the worst view).
HubRegistrationResult register_hub(const estimation::StereoModel& calibrated,
                                   const Eigen::Isometry3d& nominal_hub_T_left, const estimation::TargetModel& target,
                                   std::span<const FixtureView> views, const RegistrationParameters& params = {});

}  // namespace rsms::calibration
