#pragma once
// The virtual rig calibrates itself the way a real installation is calibrated, from images only (issue 4
// item 4): rendered chessboard views -> Zhang stereo calibration; rendered views of the target at known
// fixture poses, through the smart-camera model -> hub registration. The estimated model, not the true one,
// is what the image-level accuracy campaign measures with. Ground side.
#include <Eigen/Geometry>

#include <cstdint>
#include <string>
#include <vector>

#include "components/estimation/blade_angles.hpp"
#include "simulation/chessboard_renderer.hpp"
#include "simulation/virtual_installation.hpp"
#include "tools/calibration/hub_registration.hpp"
#include "tools/calibration/stereo_calibration.hpp"

namespace rsms::calibration {

struct VirtualCalibrationOptions {
  int board_views = 20;  // chessboard view pairs rendered
  simulation::ChessboardSpec board{9, 6, 8.0, 1.0};
  // Fixture poses (the default: zero and the extremes of a box inside Table 1) and frames per pose (each
  // frame its own noise draw; the registration averages them).
  std::vector<estimation::BladeAngles> fixture_poses;  // empty: default_fixture_poses()
  int frames_per_fixture_pose = 3;
  // The installation drawing's error: the nominal hub_T_left is the true one turned by this angle about a
  // fixed oblique axis and moved by this distance (it only labels the disks).
  double nominal_error_deg = 2.0;
  double nominal_error_mm = 3.0;
  RegistrationParameters registration;
  std::uint64_t seed = 1;
  std::string save_images_dir;  // not empty: every rendered image is written there as PNG, with fixture.yaml
};

std::vector<estimation::BladeAngles> default_fixture_poses();

struct VirtualCalibrationResult {
  StereoCalibrationResult stereo;
  HubRegistrationResult hub;
  estimation::StereoModel estimated;  // stereo.model with hub_T_left = hub.hub_T_left
  // Against the rig's truth:
  double baseline_error_percent = 0.0;
  double focal_error_percent_max = 0.0;  // worst of fx, fy of both cameras
  double hub_rotation_error_deg = 0.0;
  double hub_translation_error_mm = 0.0;
};

// Throws what calibrate_stereo and register_hub throw.
VirtualCalibrationResult calibrate_virtual_rig(const simulation::VirtualInstallation& rig,
                                               const VirtualCalibrationOptions& options = {});

}  // namespace rsms::calibration
