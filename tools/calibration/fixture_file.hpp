#pragma once
// The fixture file of the hub registration: which image pairs show the target at which known fixture pose.
// OpenCV FileStorage YAML (the format of the calibration and target files):
//   target: "target.yaml"                 the target file (components/estimation/target_file.hpp)
//   nominal_hub_T_left: !!opencv-matrix   4x4, mm: the installation drawing's hub_T_left (labels the disks)
//   threshold: 110                        optional: the smart cameras' binarisation threshold, 1..255
//   views:                                one entry per image pair, at least one
//     - { left: "fix-00-left.png", right: "fix-00-right.png", lag_deg: 0, flap_deg: 0, pitch_deg: 0,
//         t_mm: [0, 0, 0] }               t_mm optional (bearing offset of the fixture, hub frame)
// Relative paths are taken from the fixture file's folder. Every error names the file, the key (views[i].key
// for a view) and the value or bound.
#include <Eigen/Geometry>

#include <string>
#include <vector>

#include "components/estimation/blade_angles.hpp"
#include "components/smart_camera/blob_extractor.hpp"
#include "tools/calibration/hub_registration.hpp"

namespace rsms::calibration {

struct FixtureImagePair {
  std::string left_path;
  std::string right_path;
  estimation::BladeAngles pose;
  Eigen::Vector3d t_mm = Eigen::Vector3d::Zero();
};

struct FixtureSpec {
  std::string path;         // of the fixture file itself
  std::string target_path;  // resolved
  Eigen::Isometry3d nominal_hub_T_left = Eigen::Isometry3d::Identity();
  int threshold = smart_camera::BlobExtractorConfig{}.threshold;
  std::vector<FixtureImagePair> views;
};

// Throws config::ConfigError naming the file, key and value.
FixtureSpec load_fixture(const std::string& path);

// Writes `spec` (paths as given) so that load_fixture reads it back; throws ConfigError naming the file.
void save_fixture(const std::string& path, const FixtureSpec& spec);

// Reads each pair of images and runs them through the smart-camera model (simulation/camera_blobs.hpp) with
// the spec's threshold: the blobs the cameras would send. Throws std::runtime_error naming an unreadable file.
std::vector<FixtureView> fixture_views_from_images(const FixtureSpec& spec);

}  // namespace rsms::calibration
