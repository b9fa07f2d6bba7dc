#include "simulation/virtual_installation.hpp"

#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "platform/config/config_error.hpp"
#include "platform/config/parameter_table.hpp"
#include "platform/config/yaml_file.hpp"
#include "platform/runtime/data_paths.hpp"

namespace rsms::simulation {
namespace {

using config::ConfigError;
using config::format_number;
using config::list_parameter;
using config::Parameter;

constexpr std::array kPrincipalPointLeft{3.2, -2.1};
constexpr std::array kPrincipalPointRight{-1.8, 2.6};
constexpr std::array kDistortionLeft{-0.24, 0.11, 0.0006, -0.0004, -0.02};
constexpr std::array kDistortionRight{-0.23, 0.10, -0.0005, 0.0007, -0.02};
constexpr std::array kRigCentre{-38.1, 0.0, -103.9};
constexpr std::array kAimPoint{50.0, 0.0, -30.0};
constexpr std::array kBaselineDirection{0.0, 1.0, 0.0};
constexpr std::array kTargetCentre{50.0, 0.0, -30.0};
constexpr std::array kTargetRowDirection{-1.0, 0.0, 0.0};
constexpr std::array kTargetColumnDirection{0.0, 1.0, 0.0};

// Every key of virtual_rig.yaml: the one declaration (simulation/docs/README.md shows it, a test keeps the two
// equal). The defaults are the shipped file's values; why these numbers: the file's comments and the docs.
constexpr std::array kParameters{
    Parameter{"image_width", "px", 640.0, 16.0, 10000.0, "image width of both cameras; a whole number", true},
    Parameter{"image_height", "px", 480.0, 16.0, 10000.0, "image height of both cameras; a whole number", true},
    Parameter{"focal_length_mm", "mm", 4.5, 0.5, 100.0, "lens focal length"},
    Parameter{"pixel_pitch_um", "um", 7.4, 0.5, 50.0, "sensor pixel pitch (square pixels)"},
    list_parameter("principal_point_offset_px_left", "px", kPrincipalPointLeft, -20.0, 20.0,
                   "left camera: principal point minus the image centre ((w-1)/2, (h-1)/2)"),
    list_parameter("principal_point_offset_px_right", "px", kPrincipalPointRight, -20.0, 20.0,
                   "right camera: the same"),
    list_parameter("distortion_left", "-", kDistortionLeft, -1.0, 1.0, "left camera: OpenCV distortion k1 k2 p1 p2 k3"),
    list_parameter("distortion_right", "-", kDistortionRight, -1.0, 1.0, "right camera: the same"),
    list_parameter("rig_centre_hub_mm", "mm", kRigCentre, -10000.0, 10000.0,
                   "midpoint between the two optical centres, hub frame"),
    list_parameter("aim_point_hub_mm", "mm", kAimPoint, -10000.0, 10000.0,
                   "the point both optical axes pass through, hub frame; at least 50 mm from the rig centre"),
    list_parameter("baseline_direction_hub", "-", kBaselineDirection, -10000.0, 10000.0,
                   "unit vector from the left to the right camera, hub frame"),
    Parameter{"baseline_mm", "mm", 200.0, 10.0, 1000.0, "distance between the optical centres"},
    Parameter{"image_roll_deg_left", "deg", -28.5, -180.0, 180.0, "left camera's roll about its optical axis"},
    Parameter{"image_roll_deg_right", "deg", 12.0, -180.0, 180.0, "right camera's roll about its optical axis"},
    Parameter{"image_right_sign", "-", 1.0, -1.0, 1.0,
              "1: image x along the baseline direction; -1: against it (a mirrored pair); 1 or -1"},
    list_parameter("target_centre_hub_mm", "mm", kTargetCentre, -10000.0, 10000.0,
                   "target centre at zero blade angles, hub frame"),
    list_parameter("target_row_direction_hub", "-", kTargetRowDirection, -10000.0, 10000.0,
                   "unit vector from row to row (E/F row first), hub frame"),
    list_parameter("target_column_direction_hub", "-", kTargetColumnDirection, -10000.0, 10000.0,
                   "unit vector from column to column (E column first), hub frame; orthogonal to the rows"),
};

constexpr config::ParameterWording kWording{"is not a key of the virtual rig"};

Eigen::Vector3d vec3(const config::ParameterValues& v, std::string_view key) {
  const auto l = v.list(key);
  return {l[0], l[1], l[2]};
}

// A direction key: a unit vector within 1e-6, returned normalised.
Eigen::Vector3d unit(const config::ParameterValues& v, const std::string& path, std::string_view key) {
  const Eigen::Vector3d d = vec3(v, key);
  if (std::abs(d.norm() - 1.0) > 1e-6) {
    throw ConfigError(path, std::string(key), "is not a unit vector", "norm " + format_number(d.norm()), "1 +/- 1e-06");
  }
  return d.normalized();
}

estimation::CameraIntrinsics camera(const config::ParameterValues& v, const std::string& side, double f_px, int width,
                                    int height) {
  estimation::CameraIntrinsics cam;
  const auto pp = v.list("principal_point_offset_px_" + side);
  const auto d = v.list("distortion_" + side);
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

std::span<const config::Parameter> virtual_rig_parameters() { return kParameters; }

VirtualInstallation load_virtual_installation(const std::string& path) {
  config::ParameterValues v(kParameters, kWording);
  v.load(config::read_map_file(path, "the virtual rig keys (simulation/docs/README.md)"));

  VirtualInstallation rig;
  const int width = static_cast<int>(v.get("image_width"));
  const int height = static_cast<int>(v.get("image_height"));
  rig.focal_length_mm = v.get("focal_length_mm");
  rig.pixel_pitch_um = v.get("pixel_pitch_um");
  const double f_px = rig.focal_length_mm * 1000.0 / rig.pixel_pitch_um;
  rig.stereo.image_width = width;
  rig.stereo.image_height = height;
  rig.stereo.left = camera(v, "left", f_px, width, height);
  rig.stereo.right = camera(v, "right", f_px, width, height);

  const Eigen::Vector3d rig_centre_hub = vec3(v, "rig_centre_hub_mm");
  const Eigen::Vector3d aim_hub = vec3(v, "aim_point_hub_mm");
  const Eigen::Vector3d baseline_dir_hub = unit(v, path, "baseline_direction_hub");
  rig.baseline_mm = v.get("baseline_mm");
  const double roll_left_deg = v.get("image_roll_deg_left");
  const double roll_right_deg = v.get("image_roll_deg_right");
  const double mirror = v.get("image_right_sign");
  if (mirror != 1.0 && mirror != -1.0)
    throw ConfigError(path, "image_right_sign", "is neither 1 nor -1", format_number(mirror), "1 or -1");
  rig.standoff_mm = (aim_hub - rig_centre_hub).norm();
  if (rig.standoff_mm < 50.0) {
    throw ConfigError(path, "aim_point_hub_mm", "is closer than 50 mm to rig_centre_hub_mm",
                      format_number(rig.standoff_mm) + " mm", ">= 50 mm");
  }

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

  rig.placement.center_hub = vec3(v, "target_centre_hub_mm");
  rig.placement.row_dir_hub = unit(v, path, "target_row_direction_hub");
  rig.placement.col_dir_hub = unit(v, path, "target_column_direction_hub");
  const double dot = rig.placement.row_dir_hub.dot(rig.placement.col_dir_hub);
  if (std::abs(dot) > 1e-9) {
    throw ConfigError(path, "target_column_direction_hub", "is not orthogonal to target_row_direction_hub",
                      "dot " + format_number(dot), "|dot| <= 1e-09");
  }
  return rig;
}

std::string default_virtual_rig_path() { return platform::data_file("simulation/virtual_rig.yaml").string(); }

VirtualInstallation default_virtual_installation() { return load_virtual_installation(default_virtual_rig_path()); }

estimation::TargetModel target_for(const VirtualInstallation& rig, estimation::Pattern pattern) {
  return estimation::make_target_model(pattern, rig.placement);
}

}  // namespace rsms::simulation
