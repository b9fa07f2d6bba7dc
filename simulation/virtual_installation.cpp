#include "simulation/virtual_installation.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "platform/config/yaml_file.hpp"
#include "platform/runtime/data_paths.hpp"

namespace rsms::simulation {
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& key, const std::string& what) {
  throw std::runtime_error(path + ": " + key + ": " + what);
}

double read_number(const config::YamlFile& fs, const std::string& path, const std::string& key, double lo, double hi) {
  const config::YamlNode node = fs[key];
  if (node.absent() || !node.is_number()) fail(path, key, "missing or not a number");
  const double v = node.number();
  if (!std::isfinite(v) || v < lo || v > hi) {
    fail(path, key, "value " + std::to_string(v) + " outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  return v;
}

std::vector<double> read_vector(const config::YamlFile& fs, const std::string& path, const std::string& key,
                                std::size_t size, double bound) {
  const config::YamlNode node = fs[key];
  if (node.absent() || !node.is_sequence() || node.size() != size) {
    fail(path, key, "missing or not a list of " + std::to_string(size) + " numbers");
  }
  std::vector<double> out;
  for (std::size_t i = 0; i < node.size(); ++i) {
    const double v = node[i].number();
    if (!std::isfinite(v) || std::abs(v) > bound) {
      fail(path, key, "value " + std::to_string(v) + " is not finite or exceeds |" + std::to_string(bound) + "|");
    }
    out.push_back(v);
  }
  return out;
}

Eigen::Vector3d read_vec3(const config::YamlFile& fs, const std::string& path, const std::string& key) {
  const auto v = read_vector(fs, path, key, 3, 1e4);
  return {v[0], v[1], v[2]};
}

Eigen::Vector3d read_unit(const config::YamlFile& fs, const std::string& path, const std::string& key) {
  const Eigen::Vector3d v = read_vec3(fs, path, key);
  if (std::abs(v.norm() - 1.0) > 1e-6) fail(path, key, "not a unit vector (norm " + std::to_string(v.norm()) + ")");
  return v.normalized();
}

estimation::CameraIntrinsics read_camera(const config::YamlFile& fs, const std::string& path, const std::string& side,
                                         double f_px, int width, int height) {
  estimation::CameraIntrinsics cam;
  const auto pp = read_vector(fs, path, "principal_point_offset_px_" + side, 2, 20.0);
  const auto d = read_vector(fs, path, "distortion_" + side, 5, 1.0);
  cam.K << f_px, 0.0, 0.5 * (width - 1) + pp[0], 0.0, f_px, 0.5 * (height - 1) + pp[1], 0.0, 0.0, 1.0;
  for (int i = 0; i < 5; ++i) cam.D(i) = d[static_cast<std::size_t>(i)];
  return cam;
}

}  // namespace

Eigen::Isometry3d camera_pose_looking_at(const Eigen::Vector3d& position_hub, const Eigen::Vector3d& aim_hub,
                                         const Eigen::Vector3d& image_right_hint_hub, double roll_deg) {
  const Eigen::Vector3d z = (aim_hub - position_hub).normalized();
  Eigen::Vector3d x = image_right_hint_hub - image_right_hint_hub.dot(z) * z;
  if (x.norm() < 1e-6) throw std::invalid_argument("camera_pose_looking_at: image-right hint is along the axis");
  x.normalize();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d hub_R_cam;
  hub_R_cam << x, y, z;
  const double roll = roll_deg * std::numbers::pi / 180.0;
  Eigen::Isometry3d hub_T_cam = Eigen::Isometry3d::Identity();
  hub_T_cam.linear() = hub_R_cam * Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  hub_T_cam.translation() = position_hub;
  return hub_T_cam;
}

VirtualInstallation load_virtual_installation(const std::string& path) {
  const config::YamlFile fs = config::read_map_file(path, "the virtual rig keys (simulation/docs)");

  VirtualInstallation rig;
  const int width = static_cast<int>(read_number(fs, path, "image_width", 16, 10000));
  const int height = static_cast<int>(read_number(fs, path, "image_height", 16, 10000));
  rig.focal_length_mm = read_number(fs, path, "focal_length_mm", 0.5, 100.0);
  rig.pixel_pitch_um = read_number(fs, path, "pixel_pitch_um", 0.5, 50.0);
  const double f_px = rig.focal_length_mm * 1000.0 / rig.pixel_pitch_um;
  rig.stereo.image_width = width;
  rig.stereo.image_height = height;
  rig.stereo.left = read_camera(fs, path, "left", f_px, width, height);
  rig.stereo.right = read_camera(fs, path, "right", f_px, width, height);

  const Eigen::Vector3d rig_centre_hub = read_vec3(fs, path, "rig_centre_hub_mm");
  const Eigen::Vector3d aim_hub = read_vec3(fs, path, "aim_point_hub_mm");
  const Eigen::Vector3d baseline_dir_hub = read_unit(fs, path, "baseline_direction_hub");
  rig.baseline_mm = read_number(fs, path, "baseline_mm", 10.0, 1000.0);
  const double roll_left_deg = read_number(fs, path, "image_roll_deg_left", -180.0, 180.0);
  const double roll_right_deg = read_number(fs, path, "image_roll_deg_right", -180.0, 180.0);
  const double mirror = read_number(fs, path, "image_right_sign", -1.0, 1.0);
  if (mirror != 1.0 && mirror != -1.0) fail(path, "image_right_sign", "must be 1 or -1");
  rig.standoff_mm = (aim_hub - rig_centre_hub).norm();
  if (rig.standoff_mm < 50.0) fail(path, "aim_point_hub_mm", "closer than 50 mm to the rig centre");

  const Eigen::Vector3d left_hub = rig_centre_hub - 0.5 * rig.baseline_mm * baseline_dir_hub;
  const Eigen::Vector3d right_hub = rig_centre_hub + 0.5 * rig.baseline_mm * baseline_dir_hub;
  // image_right_sign = -1 mounts both cameras so that the image x axis runs against the baseline: the
  // pair then sees a left/right mirrored scene, which is how the installation-independence of the
  // matcher is tested. The left camera stays the one at -baseline.
  const Eigen::Vector3d right_hint = mirror * baseline_dir_hub;
  const Eigen::Isometry3d hub_T_left = camera_pose_looking_at(left_hub, aim_hub, right_hint, roll_left_deg);
  const Eigen::Isometry3d hub_T_right = camera_pose_looking_at(right_hub, aim_hub, right_hint, roll_right_deg);
  rig.stereo.hub_T_left = hub_T_left;
  rig.stereo.left_T_right = hub_T_left.inverse() * hub_T_right;

  rig.placement.center_hub = read_vec3(fs, path, "target_centre_hub_mm");
  rig.placement.row_dir_hub = read_unit(fs, path, "target_row_direction_hub");
  rig.placement.col_dir_hub = read_unit(fs, path, "target_column_direction_hub");
  if (std::abs(rig.placement.row_dir_hub.dot(rig.placement.col_dir_hub)) > 1e-9) {
    fail(path, "target_column_direction_hub", "not orthogonal to target_row_direction_hub");
  }
  return rig;
}

std::string default_virtual_rig_path() { return platform::data_file("simulation/virtual_rig.yaml").string(); }

VirtualInstallation default_virtual_installation() { return load_virtual_installation(default_virtual_rig_path()); }

estimation::TargetModel target_for(const VirtualInstallation& rig, estimation::Pattern pattern) {
  return estimation::make_target_model(pattern, rig.placement);
}

}  // namespace rsms::simulation
