#include "simulation/image_renderer.hpp"

#include <opencv2/core.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>

#include "platform/config/config_error.hpp"
#include "platform/config/parameter_table.hpp"
#include "platform/config/yaml_file.hpp"
#include "platform/runtime/data_paths.hpp"
#include "simulation/centroid_projector.hpp"

namespace rsms::simulation {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kFootprintSafety = 1.05;  // a pixel's footprint radius is taken 5 % larger than its corners say
constexpr float kSaturatedDn = 1000.0F;    // the sun's core: far above full scale, clamps to 255

// ---- config/render.yaml -----------------------------------------------------------------------------------

using config::ConfigError;
using config::format_number;
using config::list_parameter;
using config::Parameter;

constexpr std::array kLedPositions{20.0, -50.0, -150.0, 20.0, 50.0, -150.0, 35.0, -50.0, -160.0, 35.0, 50.0, -160.0};
constexpr std::array kLedAim{90.0, 0.0, -30.0};
constexpr std::array kSunUpperShadowPoint{62.0, 0.0, -30.0};
constexpr std::array kSunUpperLitDirection{0.8, 0.6, 0.0};
constexpr std::array kSunMiddleSourceRight{700.0, 250.0};
constexpr std::array kSunMiddleSourceLeft{700.0, 240.0};
constexpr std::array kSunLowerCentreLeft{470.0, 60.0};
constexpr std::array kSunLowerCentreRight{170.0, 60.0};
constexpr std::array kSunLowerSilhouetteOffset{-45.0, 20.0};
constexpr std::array kSunLowerSilhouetteAxes{12.0, 7.0};
// A unit vector's elements: within 1 and the rounding of a file's decimals.
constexpr double kUnitBound = 1.0 + 1e-9;

// Every key of render.yaml: the one declaration (simulation/docs/rendering.md shows it, a test keeps the two equal).
// The defaults are the shipped file's values; what each does and why: the file's comments and the docs. Every key
// is required in a file (render.yaml has always been read so: a render configuration is one whole scene).
constexpr std::array kParameters{
    list_parameter("led_positions_hub_mm", "mm", kLedPositions, 3, 48, 3, -1000.0, 1000.0,
                   "strobe LED positions, hub frame: a flat list of x y z triples (1 to 16 LEDs)"),
    list_parameter("led_aim_hub_mm", "mm", kLedAim, -1000.0, 1000.0,
                   "where the LED axes point, hub frame; at least 1 mm from every LED"),
    Parameter{"led_beam_exponent", "-", 1.0, 0.0, 50.0, "beam profile exponent m: 1 Lambertian, larger narrower"},
    Parameter{"white_peak_dn", "DN", 220.0, 50.0, 255.0,
              "the brightest point of the white plate at zero blade angles (sets the camera gain)"},
    Parameter{"reflectance_disk", "-", 0.05, 0.0, 1.0, "diffuse reflectance of the black disks"},
    Parameter{"reflectance_plate", "-", 0.85, 0.0, 1.0,
              "diffuse reflectance of the white plate; above reflectance_disk"},
    Parameter{"background_dn", "DN", 150.0, 0.0, 255.0, "uniform level of the hub and blade-root structure"},
    Parameter{"plate_margin_mm", "mm", 6.0, 0.0, 100.0, "white border of the plate beyond the outermost disk edges"},
    Parameter{"psf_sigma_px", "px", 0.5, 0.0, 5.0, "Gaussian point-spread function of the lens"},
    Parameter{"read_noise_dn", "DN", 1.5, 0.0, 50.0, "read noise, 1-sigma"},
    Parameter{"dn_per_electron", "DN/e-", 0.022, 0.0, 1.0, "conversion gain (shot noise)"},
    Parameter{"exposure_us", "us", 10.0, 0.0, 10000.0, "the strobed exposure"},
    Parameter{"time_samples", "-", 4.0, 1.0, 64.0,
              "instants within the exposure at which the blade pose is sampled; a whole number", true},
    Parameter{"jitter_translation_mm", "mm", 0.05, 0.0, 5.0,
              "1-sigma per axis, random rigid offset of the camera pair per frame"},
    Parameter{"jitter_rotation_deg", "deg", 0.01, 0.0, 5.0, "1-sigma per axis, rotation of the pair per frame"},
    Parameter{"sun_upper_irradiance", "-", 12.0, 0.0, 100.0,
              "upper sun: irradiance on the sunlit side, relative to the strobe at the target centre"},
    list_parameter("sun_upper_shadow_point_hub_mm", "mm", kSunUpperShadowPoint, -1000.0, 1000.0,
                   "upper sun: a point on the shadow line, hub frame"),
    list_parameter("sun_upper_lit_direction_hub", "-", kSunUpperLitDirection, -kUnitBound, kUnitBound,
                   "upper sun: unit vector from the shadow into the sunlit side, hub frame"),
    Parameter{"sun_upper_penumbra_mm", "mm", 1.0, 0.01, 50.0, "upper sun: width of the shadow edge"},
    Parameter{"sun_middle_glare_dn", "DN", 800.0, 0.0, 1000.0, "middle sun: veiling glare at its source point"},
    list_parameter("sun_middle_source_px_right", "px", kSunMiddleSourceRight, -5000.0, 5000.0,
                   "middle sun: the glare source's image point, right camera"),
    list_parameter("sun_middle_source_px_left", "px", kSunMiddleSourceLeft, -5000.0, 5000.0,
                   "middle sun: the same, left camera"),
    Parameter{"sun_middle_radius_px", "px", 160.0, 1.0, 5000.0, "middle sun: e-folding distance of the glare"},
    Parameter{"sun_middle_left_fraction", "-", 0.35, 0.0, 1.0, "middle sun: the left lens's share of the glare"},
    list_parameter("sun_lower_centre_px_left", "px", kSunLowerCentreLeft, -5000.0, 5000.0,
                   "lower sun: image point of the source, left camera"),
    list_parameter("sun_lower_centre_px_right", "px", kSunLowerCentreRight, -5000.0, 5000.0,
                   "lower sun: the same, right camera"),
    Parameter{"sun_lower_core_radius_px", "px", 22.0, 0.0, 1000.0, "lower sun: saturated core"},
    Parameter{"sun_lower_halo_dn", "DN", 400.0, 0.0, 5000.0, "lower sun: halo at the core's edge"},
    Parameter{"sun_lower_halo_radius_px", "px", 60.0, 1.0, 5000.0, "lower sun: e-folding distance of the halo"},
    list_parameter("sun_lower_silhouette_offset_px", "px", kSunLowerSilhouetteOffset, -1000.0, 1000.0,
                   "lower sun: silhouette centre from the source centre"),
    list_parameter("sun_lower_silhouette_axes_px", "px", kSunLowerSilhouetteAxes, 0.5, 500.0,
                   "lower sun: the silhouette's semi-axes"),
    Parameter{"sun_lower_silhouette_dn", "DN", 25.0, 0.0, 255.0, "lower sun: the silhouette's own (unlit) level"},
};

constexpr config::ParameterWording kWording{"is not a key of the render configuration"};

Eigen::Vector3d vec3(const config::ParameterValues& v, std::string_view key) {
  const auto l = v.list(key);
  return {l[0], l[1], l[2]};
}

Eigen::Vector2d vec2(const config::ParameterValues& v, std::string_view key) {
  const auto l = v.list(key);
  return {l[0], l[1]};
}

// ---- scene helpers ----------------------------------------------------------------------------------------

std::uint64_t mix(std::uint64_t seed, std::uint64_t frame, std::uint64_t stream) {
  // splitmix64 over the three: equal inputs, equal draws; neighbouring frames decorrelated.
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (frame + 1) + 0xBF58476D1CE4E5B9ULL * (stream + 1);
  z = (z ^ (z >> 30U)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27U)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31U);
}

// The target plane at one instant, in a camera frame.
struct Plane {
  Eigen::Vector3d centre;  // plate centre
  Eigen::Vector3d row;     // plate a axis (E -> H)
  Eigen::Vector3d col;     // plate b axis (E column -> F column)
  Eigen::Vector3d normal;
  double n_dot_c = 0.0;

  // Plate coordinates (a, b) and the camera-frame point of the ray (x/z, y/z); false if it misses.
  bool hit(const Eigen::Vector2d& xy, Eigen::Vector2d& ab, Eigen::Vector3d* p = nullptr) const {
    const Eigen::Vector3d d(xy.x(), xy.y(), 1.0);
    const double nd = normal.dot(d);
    if (std::abs(nd) < 1e-12) return false;
    const double s = n_dot_c / nd;
    if (s <= 0.0) return false;
    const Eigen::Vector3d q = s * d - centre;
    ab = {q.dot(row), q.dot(col)};
    if (p != nullptr) *p = s * d;
    return true;
  }
};

}  // namespace

SunPosition parse_sun_position(std::string_view text) {
  if (text == "none") return SunPosition::kNone;
  if (text == "upper") return SunPosition::kUpper;
  if (text == "middle") return SunPosition::kMiddle;
  if (text == "lower") return SunPosition::kLower;
  throw std::invalid_argument("sun position '" + std::string(text) + "' is not none, upper, middle or lower");
}

std::string_view sun_position_name(SunPosition sun) {
  switch (sun) {
    case SunPosition::kNone:
      return "none";
    case SunPosition::kUpper:
      return "upper";
    case SunPosition::kMiddle:
      return "middle";
    case SunPosition::kLower:
      return "lower";
  }
  return "?";
}

std::span<const config::Parameter> render_parameters() { return kParameters; }

RenderConfig load_render_config(const std::string& path) {
  const config::YamlFile file = config::read_map_file(path, "the render configuration keys (simulation/docs)");
  for (const auto& p : kParameters) {
    if (file[p.key].absent()) {
      throw ConfigError(path, std::string(p.key), "is missing", "",
                        "every key of the render configuration (simulation/docs/rendering.md)");
    }
  }
  config::ParameterValues v(kParameters, kWording);
  v.load(file);
  RenderConfig c;
  const auto leds = v.list("led_positions_hub_mm");
  for (std::size_t i = 0; i < leds.size(); i += 3)
    c.led_positions_hub_mm.emplace_back(leds[i], leds[i + 1], leds[i + 2]);
  c.led_aim_hub_mm = vec3(v, "led_aim_hub_mm");
  for (const auto& q : c.led_positions_hub_mm) {
    if ((q - c.led_aim_hub_mm).norm() < 1.0) {
      throw ConfigError(path, "led_aim_hub_mm", "is closer than 1 mm to an LED",
                        format_number((q - c.led_aim_hub_mm).norm()) + " mm", ">= 1 mm");
    }
  }
  c.led_beam_exponent = v.get("led_beam_exponent");
  c.white_peak_dn = v.get("white_peak_dn");
  c.reflectance_disk = v.get("reflectance_disk");
  c.reflectance_plate = v.get("reflectance_plate");
  if (c.reflectance_plate <= c.reflectance_disk) {
    throw ConfigError(path, "reflectance_plate", "is not above reflectance_disk", format_number(c.reflectance_plate),
                      "> " + format_number(c.reflectance_disk));
  }
  c.background_dn = v.get("background_dn");
  c.plate_margin_mm = v.get("plate_margin_mm");
  c.sensor.psf_sigma_px = v.get("psf_sigma_px");
  c.sensor.read_noise_dn = v.get("read_noise_dn");
  c.sensor.dn_per_electron = v.get("dn_per_electron");
  c.exposure_us = v.get("exposure_us");
  c.time_samples = static_cast<int>(v.get("time_samples"));
  c.jitter_translation_mm = v.get("jitter_translation_mm");
  c.jitter_rotation_deg = v.get("jitter_rotation_deg");
  c.sun_upper_irradiance = v.get("sun_upper_irradiance");
  c.sun_upper_shadow_point_hub_mm = vec3(v, "sun_upper_shadow_point_hub_mm");
  c.sun_upper_lit_direction_hub = vec3(v, "sun_upper_lit_direction_hub");
  if (std::abs(c.sun_upper_lit_direction_hub.norm() - 1.0) > 1e-6) {
    throw ConfigError(path, "sun_upper_lit_direction_hub", "is not a unit vector",
                      "norm " + format_number(c.sun_upper_lit_direction_hub.norm()), "1 +/- 1e-06");
  }
  c.sun_upper_penumbra_mm = v.get("sun_upper_penumbra_mm");
  c.sun_middle_glare_dn = v.get("sun_middle_glare_dn");
  c.sun_middle_source_px[0] = vec2(v, "sun_middle_source_px_left");
  c.sun_middle_source_px[1] = vec2(v, "sun_middle_source_px_right");
  c.sun_middle_radius_px = v.get("sun_middle_radius_px");
  c.sun_middle_left_fraction = v.get("sun_middle_left_fraction");
  c.sun_lower_centre_px[0] = vec2(v, "sun_lower_centre_px_left");
  c.sun_lower_centre_px[1] = vec2(v, "sun_lower_centre_px_right");
  c.sun_lower_core_radius_px = v.get("sun_lower_core_radius_px");
  c.sun_lower_halo_dn = v.get("sun_lower_halo_dn");
  c.sun_lower_halo_radius_px = v.get("sun_lower_halo_radius_px");
  c.sun_lower_silhouette_offset_px = vec2(v, "sun_lower_silhouette_offset_px");
  c.sun_lower_silhouette_axes_px = vec2(v, "sun_lower_silhouette_axes_px");
  c.sun_lower_silhouette_dn = v.get("sun_lower_silhouette_dn");
  return c;
}

std::string default_render_config_path() { return platform::data_file("simulation/render.yaml").string(); }

RenderConfig default_render_config() { return load_render_config(default_render_config_path()); }

// One frame: the jittered camera poses and the target plane at each instant of the exposure.
struct StereoRenderer::Frame {
  std::array<Eigen::Isometry3d, 2> hub_T_cam;
  std::array<Plane, 2> plane0;                      // at mid-exposure, per camera
  std::array<std::vector<Plane>, 2> plane_at;       // at each time sample, per camera
  Eigen::Vector3d normal0_hub;                      // plate normal at mid-exposure (towards the pair)
  Eigen::Vector3d centre0_hub, row0_hub, col0_hub;  // plate centre and axes at mid-exposure
  double blur_mm = 0.0;                             // largest displacement of a plate point from mid-exposure
  std::uint64_t frame = 0;
};

StereoRenderer::StereoRenderer(const VirtualInstallation& rig, const estimation::TargetModel& target,
                               RenderOptions options, RenderConfig config)
    : rig_(rig),
      target_(target),
      options_(options),
      config_(std::move(config)),
      rays_{PixelRayMap(rig.stereo.left, rig.stereo.image_width, rig.stereo.image_height),
            PixelRayMap(rig.stereo.right, rig.stereo.image_width, rig.stereo.image_height)} {
  if (options_.samples_per_edge_pixel < 1 || options_.samples_per_edge_pixel > 4096) {
    throw std::invalid_argument("render: samples_per_edge_pixel = " + std::to_string(options_.samples_per_edge_pixel) +
                                " outside [1, 4096]");
  }
  if (!options_.rates_deg_s.allFinite() || options_.rates_deg_s.cwiseAbs().maxCoeff() > 1e6) {
    throw std::invalid_argument("render: blade angle rates not finite or beyond 1e6 deg/s");
  }
  if (config_.led_positions_hub_mm.empty()) throw std::invalid_argument("render: no LED in the configuration");
  samples_ = pixel_sample_offsets(options_.samples_per_edge_pixel);

  centre0_hub_ = Eigen::Vector3d::Zero();
  for (const auto& p : target_.p_f0_hub) centre0_hub_ += p / estimation::kDiskCount;
  row0_hub_ = (target_.p_f0_hub[3] - target_.p_f0_hub[0]).normalized();
  col0_hub_ = (target_.p_f0_hub[4] - target_.p_f0_hub[0]).normalized();
  normal0_hub_ = row0_hub_.cross(col0_hub_);
  const Eigen::Vector3d rig_centre_hub = rig_.stereo.hub_T_left * (0.5 * rig_.stereo.left_T_right.translation());
  if (normal0_hub_.dot(rig_centre_hub - centre0_hub_) < 0.0) normal0_hub_ = -normal0_hub_;
  double max_a = 0.0, max_b = 0.0;
  for (std::size_t i = 0; i < estimation::kDiskCount; ++i) {
    const Eigen::Vector3d q = target_.p_f0_hub[i] - centre0_hub_;
    disk_ab_[i] = {q.dot(row0_hub_), q.dot(col0_hub_)};
    max_a = std::max(max_a, std::abs(disk_ab_[i].x()));
    max_b = std::max(max_b, std::abs(disk_ab_[i].y()));
  }
  plate_half_a_ = max_a + 0.5 * target_.L2_mm + config_.plate_margin_mm;
  plate_half_b_ = max_b + 0.5 * target_.L2_mm + config_.plate_margin_mm;

  // The camera gain: the brightest point of the plate at zero angles reads white_peak_dn.
  irradiance_peak_ = 0.0;
  constexpr int kGrid = 60;
  for (int i = 0; i <= kGrid; ++i) {
    for (int j = 0; j <= kGrid; ++j) {
      const Eigen::Vector3d p = centre0_hub_ + (2.0 * i / kGrid - 1.0) * plate_half_a_ * row0_hub_ +
                                (2.0 * j / kGrid - 1.0) * plate_half_b_ * col0_hub_;
      irradiance_peak_ = std::max(irradiance_peak_, strobe_irradiance(p, normal0_hub_));
    }
  }
  if (!(irradiance_peak_ > 0.0)) throw std::invalid_argument("render: the LEDs do not light the target plate");
}

double StereoRenderer::strobe_irradiance(const Eigen::Vector3d& p_hub, const Eigen::Vector3d& n_hub) const {
  double e = 0.0;
  for (const auto& q : config_.led_positions_hub_mm) {
    const Eigen::Vector3d v = p_hub - q;
    const double d2 = v.squaredNorm();
    const Eigen::Vector3d dir = v / std::sqrt(d2);
    const double cos_beam = dir.dot((config_.led_aim_hub_mm - q).normalized());
    const double cos_incidence = -dir.dot(n_hub);
    if (cos_beam <= 0.0 || cos_incidence <= 0.0) continue;
    const double beam = config_.led_beam_exponent == 1.0 ? cos_beam : std::pow(cos_beam, config_.led_beam_exponent);
    e += beam * cos_incidence / d2;
  }
  return e;
}

double StereoRenderer::relative_irradiance(const Eigen::Vector3d& p_hub, const Eigen::Vector3d& n_hub) const {
  return strobe_irradiance(p_hub, n_hub) / irradiance_peak_;
}

std::array<cv::Mat, 2> StereoRenderer::render(double lag_deg, double flap_deg, double pitch_deg,
                                              const Eigen::Vector3d& t_mm, std::uint64_t frame_index) const {
  Frame f;
  f.frame = frame_index;
  // Vibration: one rigid offset of the whole pair (cameras and strobe) about its centre.
  const Eigen::Isometry3d hub_T_right = rig_.stereo.hub_T_left * rig_.stereo.left_T_right;
  Eigen::Isometry3d jitter = Eigen::Isometry3d::Identity();
  if (options_.jitter) {
    std::mt19937_64 rng(mix(options_.seed, frame_index, 7));
    std::normal_distribution<double> g(0.0, 1.0);
    const Eigen::Vector3d rot(g(rng), g(rng), g(rng)), tr(g(rng), g(rng), g(rng));
    const Eigen::Vector3d m = 0.5 * (rig_.stereo.hub_T_left.translation() + hub_T_right.translation());
    const Eigen::Vector3d w = rot * config_.jitter_rotation_deg * kDeg;
    const Eigen::Matrix3d R =
        w.norm() > 0.0 ? Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix() : Eigen::Matrix3d::Identity();
    jitter.linear() = R;
    jitter.translation() = m - R * m + tr * config_.jitter_translation_mm;
  }
  f.hub_T_cam = {jitter * rig_.stereo.hub_T_left, jitter * hub_T_right};

  auto plane_hub = [&](double t_s) {
    const Eigen::Vector3d a = Eigen::Vector3d(lag_deg, flap_deg, pitch_deg) + options_.rates_deg_s * t_s;
    const Eigen::Matrix3d R = blade_rotation(a.x(), a.y(), a.z());
    return std::array<Eigen::Vector3d, 4>{R * centre0_hub_ + t_mm, R * row0_hub_, R * col0_hub_, R * normal0_hub_};
  };
  auto in_camera = [&](const std::array<Eigen::Vector3d, 4>& h, int side) {
    const Eigen::Isometry3d cam_T_hub = f.hub_T_cam[static_cast<std::size_t>(side)].inverse();
    Plane p;
    p.centre = cam_T_hub * h[0];
    p.row = cam_T_hub.linear() * h[1];
    p.col = cam_T_hub.linear() * h[2];
    p.normal = cam_T_hub.linear() * h[3];
    p.n_dot_c = p.normal.dot(p.centre);
    return p;
  };
  const auto h0 = plane_hub(0.0);
  f.centre0_hub = h0[0];
  f.row0_hub = h0[1];
  f.col0_hub = h0[2];
  f.normal0_hub = h0[3];
  const int n_t = config_.time_samples;
  const double exposure_s = config_.exposure_us * 1e-6;
  for (int side = 0; side < 2; ++side) {
    f.plane0[static_cast<std::size_t>(side)] = in_camera(h0, side);
    for (int k = 0; k < n_t; ++k) {
      const double t_s = ((k + 0.5) / n_t - 0.5) * exposure_s;
      const auto hk = plane_hub(t_s);
      f.plane_at[static_cast<std::size_t>(side)].push_back(in_camera(hk, side));
      if (side == 0) {
        // Largest displacement of a plate corner from mid-exposure (the plate is rigid: corners bound it).
        for (const double sa : {-1.0, 1.0}) {
          for (const double sb : {-1.0, 1.0}) {
            const Eigen::Vector3d d0 = h0[0] + sa * plate_half_a_ * h0[1] + sb * plate_half_b_ * h0[2];
            const Eigen::Vector3d dk = hk[0] + sa * plate_half_a_ * hk[1] + sb * plate_half_b_ * hk[2];
            f.blur_mm = std::max(f.blur_mm, (dk - d0).norm());
          }
        }
      }
    }
  }
  return {render_camera(0, f), render_camera(1, f)};
}

cv::Mat StereoRenderer::render_camera(int side, const Frame& f) const {
  const auto s = static_cast<std::size_t>(side);
  const PixelRayMap& rays = rays_[s];
  const Plane& plane0 = f.plane0[s];
  const std::vector<Plane>& planes = f.plane_at[s];
  const Eigen::Isometry3d& hub_T_cam = f.hub_T_cam[s];
  const int w = rays.width(), h = rays.height();
  const double r = 0.5 * target_.L2_mm;
  const double dn_per_reflectance = config_.white_peak_dn / config_.reflectance_plate;
  const double sun_upper = options_.sun == SunPosition::kUpper
                               ? config_.sun_upper_irradiance * relative_irradiance(centre0_hub_, normal0_hub_)
                               : 0.0;

  // Sunlit side of the shadow line (upper sun): (p_hub - shadow point) . lit direction, p_hub = c + a row + b col.
  const Eigen::Vector3d& lit_dir = config_.sun_upper_lit_direction_hub;
  const double sun_x0 = (f.centre0_hub - config_.sun_upper_shadow_point_hub_mm).dot(lit_dir);
  const double sun_da = f.row0_hub.dot(lit_dir), sun_db = f.col0_hub.dot(lit_dir);
  const double plate_dn = dn_per_reflectance * config_.reflectance_plate;  // per unit relative irradiance
  const double disk_dn = dn_per_reflectance * config_.reflectance_disk;
  const double background_dn = config_.background_dn;

  // Plate coordinates of every node at mid-exposure; a node whose ray misses the plane sees the structure.
  std::vector<Eigen::Vector2d> node_ab(static_cast<std::size_t>((w + 1) * (h + 1)));
  std::vector<unsigned char> node_ok(node_ab.size());
  for (int j = 0; j <= h; ++j) {
    for (int i = 0; i <= w; ++i) {
      const auto k = static_cast<std::size_t>(j * (w + 1) + i);
      node_ok[k] = rays.valid(i, j) && plane0.hit(rays.node(i, j), node_ab[k]);
    }
  }
  // The irradiance is smooth over the plate: computed every kIrradianceStride nodes, interpolated between.
  constexpr int kStride = 8;
  const int gw = w / kStride + 2, gh = h / kStride + 2;
  std::vector<double> irradiance(static_cast<std::size_t>(gw * gh), 1.0);
  const bool lit_by_strobe_model = !options_.uniform_lighting;
  if (lit_by_strobe_model) {
    for (int gj = 0; gj < gh; ++gj) {
      for (int gi = 0; gi < gw; ++gi) {
        const int i = std::min(gi * kStride, w), j = std::min(gj * kStride, h);
        Eigen::Vector2d ab;
        Eigen::Vector3d p_cam;
        double e = 0.0;
        if (rays.valid(i, j) && plane0.hit(rays.node(i, j), ab, &p_cam)) {
          const Eigen::Vector3d p_hub = hub_T_cam * p_cam;
          e = relative_irradiance(p_hub, f.normal0_hub);
        }
        irradiance[static_cast<std::size_t>(gj * gw + gi)] = e;
      }
    }
  }
  auto irradiance_at = [&](int u, int v) {
    if (!lit_by_strobe_model) return 1.0;
    const double x = (u + 0.5) / kStride, y = (v + 0.5) / kStride;  // node (u + 0.5, v + 0.5): the pixel centre
    const int gi = std::min(static_cast<int>(x), gw - 2), gj = std::min(static_cast<int>(y), gh - 2);
    const double a = x - gi, b = y - gj;
    const auto at = [&](int di, int dj) { return irradiance[static_cast<std::size_t>((gj + dj) * gw + gi + di)]; };
    return (1 - b) * ((1 - a) * at(0, 0) + a * at(1, 0)) + b * ((1 - a) * at(0, 1) + a * at(1, 1));
  };

  const auto n_t = planes.size();
  std::vector<int> near_disks;
  std::vector<std::array<Eigen::Vector2d, 4>> corners_at(n_t);
  cv::Mat signal(h, w, CV_32FC1);
  for (int v = 0; v < h; ++v) {
    float* row = signal.ptr<float>(v);
    for (int u = 0; u < w; ++u) {
      const std::size_t k00 = static_cast<std::size_t>(v * (w + 1) + u), k10 = k00 + 1;
      const std::size_t k01 = k00 + static_cast<std::size_t>(w + 1), k11 = k01 + 1;
      if (!(node_ok[k00] && node_ok[k10] && node_ok[k01] && node_ok[k11])) {
        row[u] = static_cast<float>(background_dn);
        continue;
      }
      const Eigen::Vector2d centre = 0.25 * (node_ab[k00] + node_ab[k10] + node_ab[k01] + node_ab[k11]);
      double footprint = 0.0;
      for (const std::size_t k : {k00, k10, k01, k11}) footprint = std::max(footprint, (node_ab[k] - centre).norm());
      footprint = footprint * kFootprintSafety + f.blur_mm;
      // The disks whose rim (or inside) lies within the footprint: only they can cover part of this pixel.
      near_disks.clear();
      for (std::size_t i = 0; i < disk_ab_.size(); ++i) {
        if ((centre - disk_ab_[i]).norm() - r <= footprint) near_disks.push_back(static_cast<int>(i));
      }
      const bool near_plate_edge = std::abs(std::abs(centre.x()) - plate_half_a_) <= footprint ||
                                   std::abs(std::abs(centre.y()) - plate_half_b_) <= footprint;
      bool crosses_rim = false;
      for (const int i : near_disks) {
        crosses_rim = crosses_rim || std::abs((centre - disk_ab_[static_cast<std::size_t>(i)]).norm() - r) <= footprint;
      }
      double n_plate = 0.0, n_disk = 0.0, n_background = 0.0;
      auto classify = [&](const Eigen::Vector2d& ab, double weight) {
        if (std::abs(ab.x()) > plate_half_a_ || std::abs(ab.y()) > plate_half_b_) {
          n_background += weight;
          return;
        }
        for (const int i : near_disks) {
          if ((ab - disk_ab_[static_cast<std::size_t>(i)]).squaredNorm() <= r * r) {
            n_disk += weight;
            return;
          }
        }
        n_plate += weight;
      };
      if (!crosses_rim && !near_plate_edge) {
        classify(centre, 1.0);
      } else {
        // Each sample at its own instant of the exposure; within one pixel the plate coordinates are the
        // bilinear interpolation of the corners' (the plane-induced map is affine to 1e-6 over a pixel).
        const std::array<Eigen::Vector2d, 4> nodes0{node_ab[k00], node_ab[k10], node_ab[k01], node_ab[k11]};
        for (std::size_t t = 0; t < n_t; ++t) {
          if (f.blur_mm == 0.0) {
            corners_at[t] = nodes0;
            continue;
          }
          const std::array<std::pair<int, int>, 4> ij{{{u, v}, {u + 1, v}, {u, v + 1}, {u + 1, v + 1}}};
          for (std::size_t c = 0; c < 4; ++c) {
            if (!planes[t].hit(rays.node(ij[c].first, ij[c].second), corners_at[t][c])) corners_at[t][c] = nodes0[c];
          }
        }
        const double weight = 1.0 / static_cast<double>(samples_.size());
        for (std::size_t k = 0; k < samples_.size(); ++k) {
          const auto& c = corners_at[k % n_t];
          const double a = samples_[k].x() + 0.5, b = samples_[k].y() + 0.5;
          classify((1 - b) * ((1 - a) * c[0] + a * c[1]) + b * ((1 - a) * c[2] + a * c[3]), weight);
        }
      }
      double e = (n_plate + n_disk) > 0.0 ? irradiance_at(u, v) : 0.0;
      if (sun_upper > 0.0 && e > 0.0) {
        // The shadow line is sharp (a 1 mm penumbra): evaluated per pixel, linear in plate coordinates.
        const double x = (sun_x0 + centre.x() * sun_da + centre.y() * sun_db) / config_.sun_upper_penumbra_mm + 0.5;
        const double lit = std::clamp(x, 0.0, 1.0);
        e += sun_upper * lit * lit * (3.0 - 2.0 * lit);  // smoothstep across the penumbra
      }
      row[u] = static_cast<float>(e * (plate_dn * n_plate + disk_dn * n_disk) + background_dn * n_background);
    }
  }

  // Sunlight in the lens (image-space effects).
  if (options_.sun == SunPosition::kMiddle) {
    const double amplitude = config_.sun_middle_glare_dn * (side == 0 ? config_.sun_middle_left_fraction : 1.0);
    const Eigen::Vector2d src = config_.sun_middle_source_px[s];
    for (int v = 0; v < h; ++v) {
      float* row = signal.ptr<float>(v);
      for (int u = 0; u < w; ++u) {
        const double d = (Eigen::Vector2d(u, v) - src).norm();
        row[u] += static_cast<float>(amplitude * std::exp(-d / config_.sun_middle_radius_px));
      }
    }
  } else if (options_.sun == SunPosition::kLower) {
    const Eigen::Vector2d src = config_.sun_lower_centre_px[s];
    const Eigen::Vector2d sil = src + config_.sun_lower_silhouette_offset_px;
    const Eigen::Vector2d ax = config_.sun_lower_silhouette_axes_px;
    for (int v = 0; v < h; ++v) {
      float* row = signal.ptr<float>(v);
      for (int u = 0; u < w; ++u) {
        const double d = (Eigen::Vector2d(u, v) - src).norm();
        float value = row[u];
        if (d <= config_.sun_lower_core_radius_px) {
          value = kSaturatedDn;
        } else {
          value += static_cast<float>(config_.sun_lower_halo_dn * std::exp(-(d - config_.sun_lower_core_radius_px) /
                                                                           config_.sun_lower_halo_radius_px));
        }
        // The silhouette: an unlit hub part in front of the source; a one-pixel anti-aliased rim.
        const Eigen::Vector2d q((u - sil.x()) / ax.x(), (v - sil.y()) / ax.y());
        const double cover = std::clamp((1.0 - q.norm()) * ax.minCoeff() + 0.5, 0.0, 1.0);
        row[u] = static_cast<float>(cover * config_.sun_lower_silhouette_dn + (1.0 - cover) * value);
      }
    }
  }

  SensorOptions sensor = config_.sensor;
  if (!options_.noise) sensor.read_noise_dn = sensor.dn_per_electron = 0.0;
  sensor.seed = mix(options_.seed, f.frame, s);
  return expose_to_8bit(signal, sensor);
}

}  // namespace rsms::simulation
