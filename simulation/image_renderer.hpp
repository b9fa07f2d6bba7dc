#pragma once
// 8-bit images of the target at any blade pose through the virtual rig's true camera pair (issue 4 item 2):
// perspective-correct, anti-aliased black disks on the white plate, the strobe's non-uniform illumination,
// sensor noise, motion blur within the exposure, vibration jitter of the pair and sunlight in the paper's
// three positions (§5.1.4). Ground-side. The model, its configuration (config/render.yaml) and the measured
// numbers: simulation/docs/rendering.md.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "components/estimation/target_model.hpp"
#include "platform/config/parameter_table.hpp"
#include "simulation/image_sensor.hpp"
#include "simulation/pixel_ray_map.hpp"
#include "simulation/virtual_installation.hpp"

namespace rsms::simulation {

// The paper's three sunlight positions (§5.1.4), or none.
enum class SunPosition { kNone, kUpper, kMiddle, kLower };
// "none", "upper", "middle", "lower"; anything else throws std::invalid_argument naming the text.
SunPosition parse_sun_position(std::string_view text);
std::string_view sun_position_name(SunPosition sun);

// config/render.yaml's values, as load_render_config() reads them. No defaults here: they are the table's alone
// (render_parameters(); the shipped file holds them), and every field is set by the loader. The initialisers here
// once differed from the file (sun_middle_glare_dn 200 against 800, sun_middle_radius_px 140 against 160).
struct RenderConfig {
  std::vector<Eigen::Vector3d> led_positions_hub_mm;
  Eigen::Vector3d led_aim_hub_mm = Eigen::Vector3d::Zero();
  double led_beam_exponent{};
  double white_peak_dn{};
  double reflectance_disk{};
  double reflectance_plate{};
  double background_dn{};
  double plate_margin_mm{};
  SensorOptions sensor;  // seed unused here (RenderOptions::seed)
  double exposure_us{};
  int time_samples{};
  double jitter_translation_mm{};
  double jitter_rotation_deg{};
  double sun_upper_irradiance{};
  Eigen::Vector3d sun_upper_shadow_point_hub_mm = Eigen::Vector3d::Zero();
  Eigen::Vector3d sun_upper_lit_direction_hub = Eigen::Vector3d::Zero();
  double sun_upper_penumbra_mm{};
  double sun_middle_glare_dn{};
  std::array<Eigen::Vector2d, 2> sun_middle_source_px{Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()};  // left, right
  double sun_middle_radius_px{};
  double sun_middle_left_fraction{};
  std::array<Eigen::Vector2d, 2> sun_lower_centre_px{Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()};  // left, right
  double sun_lower_core_radius_px{};
  double sun_lower_halo_dn{};
  double sun_lower_halo_radius_px{};
  Eigen::Vector2d sun_lower_silhouette_offset_px = Eigen::Vector2d::Zero();
  Eigen::Vector2d sun_lower_silhouette_axes_px = Eigen::Vector2d::Zero();
  double sun_lower_silhouette_dn{};
};

// Every key of render.yaml with unit, default (the shipped file's value), bounds and meaning: the one declaration
// (platform/config's parameter table; simulation/docs/rendering.md shows it).
std::span<const config::Parameter> render_parameters();
// Reads `path`, which must name every key of the table; throws config::ConfigError (a std::runtime_error) naming
// the file, the key, the value and the bound it breaks.
RenderConfig load_render_config(const std::string& path);
// The shipped render.yaml (share/rsms/simulation/, found beside the executable: platform/runtime/data_paths.hpp).
std::string default_render_config_path();
RenderConfig default_render_config();

struct RenderOptions {
  bool uniform_lighting = false;  // true: every surface lit as the brightest point of the plate (no falloff)
  bool noise = true;              // shot and read noise per the config (false: none)
  bool jitter = true;             // vibration jitter of the pair per the config (false: none)
  SunPosition sun = SunPosition::kNone;
  std::uint64_t seed = 1;  // noise and jitter are a function of (seed, frame) only
  // Blade angle rates during the exposure (lag, flap, pitch), deg/s: motion blur. The rotor model's trimmed
  // flight reaches about 190 deg/s in pitch (1/rev cyclic 6 deg at 293 rpm).
  Eigen::Vector3d rates_deg_s = Eigen::Vector3d::Zero();
  int samples_per_edge_pixel = 256;  // pixel_sample_offsets in pixels an edge crosses (1..4096)
};

class StereoRenderer {
 public:
  // Builds both cameras' ray maps (about 30 ms each). Throws std::invalid_argument on bad options.
  StereoRenderer(const VirtualInstallation& rig, const estimation::TargetModel& target, RenderOptions options = {},
                 RenderConfig config = default_render_config());

  // Both images (index 0 left, 1 right; CV_8UC1, the rig's size) at blade angles (deg, ARCHITECTURE §1) and
  // bearing deformation t_mm (hub frame). `frame` selects the noise and jitter draw for this seed.
  std::array<cv::Mat, 2> render(double lag_deg, double flap_deg, double pitch_deg,
                                const Eigen::Vector3d& t_mm = Eigen::Vector3d::Zero(), std::uint64_t frame = 0) const;

  // The strobe's irradiance at a hub point on the target plane with normal n_hub, relative to the brightest
  // point of the plate at zero angles (1.0 there).
  double relative_irradiance(const Eigen::Vector3d& p_hub, const Eigen::Vector3d& n_hub) const;

  const RenderOptions& options() const { return options_; }
  const RenderConfig& config() const { return config_; }

 private:
  struct Frame;
  cv::Mat render_camera(int side, const Frame& frame) const;
  double strobe_irradiance(const Eigen::Vector3d& p_hub, const Eigen::Vector3d& n_hub) const;

  VirtualInstallation rig_;
  estimation::TargetModel target_;
  RenderOptions options_;
  RenderConfig config_;
  std::array<PixelRayMap, 2> rays_;
  std::vector<Eigen::Vector2d> samples_;
  std::array<Eigen::Vector2d, estimation::kDiskCount> disk_ab_{};  // disk centres in plate coordinates, mm
  Eigen::Vector3d row0_hub_, col0_hub_, normal0_hub_, centre0_hub_;
  double plate_half_a_ = 0.0, plate_half_b_ = 0.0;  // plate half sizes along row and column, mm
  double irradiance_peak_ = 1.0;                    // strobe irradiance at the brightest plate point, zero angles
};

}  // namespace rsms::simulation
