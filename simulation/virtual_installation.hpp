#pragma once
// The virtual installation: an AW139-like hub with the stereo pair on the beanie looking down at the
// target on the tension link (paper §3, §4; issue 4 item 1). Ground-side only: airborne code never
// includes this file. The geometry and why it was chosen are in simulation/docs/README.md.
#include <Eigen/Core>

#include <span>
#include <string>

#include "components/estimation/stereo_model.hpp"
#include "components/estimation/target_model.hpp"
#include "platform/config/parameter_table.hpp"

namespace rsms::simulation {

// The installation as designed: the true camera model and where the target sits. `stereo` is what a
// perfect calibration of this rig would find.
struct VirtualInstallation {
  estimation::StereoModel stereo;
  estimation::TargetPlacement placement;
  double focal_length_mm = 0.0;  // lens focal length
  double pixel_pitch_um = 0.0;   // sensor pixel pitch (square pixels)
  double baseline_mm = 0.0;      // distance between the optical centres
  double standoff_mm = 0.0;      // distance from the rig centre to the aim point
};

// Every key of virtual_rig.yaml with unit, default, bounds and meaning: the one declaration (platform/config's
// parameter table; simulation/docs/README.md shows it).
std::span<const config::Parameter> virtual_rig_parameters();

// Reads the YAML at `path` (platform/config) on top of the table's defaults (the shipped file's values): a key the
// file does not name keeps its default. Throws config::ConfigError (a std::runtime_error) naming the file, the
// key, the value and the bound for an unknown key, a value out of bounds, a direction that is not a unit vector,
// crossed directions or an aim point closer than 50 mm to the rig centre.
VirtualInstallation load_virtual_installation(const std::string& path);

// The rig of the shipped virtual_rig.yaml (share/rsms/simulation/, found beside the executable:
// platform/runtime/data_paths.hpp).
VirtualInstallation default_virtual_installation();
std::string default_virtual_rig_path();

// The target of `pattern` at this installation's placement.
estimation::TargetModel target_for(const VirtualInstallation& rig, estimation::Pattern pattern);

// Camera axes for a camera at `position_hub` whose optical axis passes through `aim_hub`, with image x
// along `image_right_hint_hub` (projected perpendicular to the axis) and then rolled by `roll_deg` about
// the optical axis. Returns hub_T_camera (camera x right, y down, z forward; mm).
Eigen::Isometry3d camera_pose_looking_at(const Eigen::Vector3d& position_hub, const Eigen::Vector3d& aim_hub,
                                         const Eigen::Vector3d& image_right_hint_hub, double roll_deg);

}  // namespace rsms::simulation
