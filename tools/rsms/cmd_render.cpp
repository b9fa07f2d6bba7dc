// rsms render: one rendered stereo pair of the target at a blade pose, written as PNG files (issue 4 item 2).
#include <opencv2/imgcodecs.hpp>

#include <array>
#include <cmath>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "components/estimation/target_model.hpp"
#include "simulation/image_renderer.hpp"
#include "simulation/virtual_installation.hpp"
#include "tools/rsms/command_line.hpp"

namespace po = boost::program_options;

namespace rsms::cli {
namespace {

// "LAG,FLAP,PITCH" in degrees, each finite and within +/-90; anything else is a usage error naming the text.
std::array<double, 3> parse_pose(const std::string& text) {
  std::array<double, 3> out{};
  std::stringstream ss(text);
  std::string field;
  std::size_t n = 0;
  while (std::getline(ss, field, ',')) {
    if (n == 3) throw UsageError{"--pose '" + text + "': expected LAG,FLAP,PITCH (three numbers, degrees)"};
    try {
      std::size_t used = 0;
      const double v = std::stod(field, &used);
      if (used != field.size() || !std::isfinite(v) || std::abs(v) > 90.0) throw std::invalid_argument(field);
      out[n++] = v;
    } catch (const std::exception&) {
      std::string why = "--pose '" + text;
      why.append("': '").append(field).append("' is not an angle in degrees within [-90, 90]");
      throw UsageError{why};
    }
  }
  if (n != 3 || (!text.empty() && text.back() == ',')) {
    throw UsageError{"--pose '" + text + "': expected LAG,FLAP,PITCH (three numbers, degrees)"};
  }
  return out;
}

}  // namespace

int run_render(const std::vector<std::string>& args) {
  po::options_description options("Options");
  options.add_options()("pose", po::value<std::string>()->required()->value_name("LAG,FLAP,PITCH"),
                        "blade angles LAG,FLAP,PITCH, degrees")(
      "out-left", po::value<std::string>()->required()->value_name("FILE.png"), "PNG file for the left image")(
      "out-right", po::value<std::string>()->required()->value_name("FILE.png"), "PNG file for the right image")(
      "pattern", po::value<std::string>()->default_value("C")->value_name("A|B|C"), "target pattern A, B or C")(
      "sun", po::value<std::string>()->default_value("none")->value_name("none|upper|middle|lower"),
      "sunlight: none, upper, middle or lower (paper §5.1.4)")(
      "seed", po::value<unsigned long long>()->default_value(1)->value_name("N"),
      "seed of the noise and the vibration jitter")(
      "noise", po::value<double>()->value_name("SIGMA"),
      "read noise, 1-sigma DN (default: render.yaml; 0: no noise at all)")(
      "rig", po::value<std::string>()->value_name("FILE"),
      "virtual rig file (default: simulation/config/virtual_rig.yaml)")(
      "render-config", po::value<std::string>()->value_name("FILE"),
      "render file (default: simulation/config/render.yaml)");
  add_force_option(options, "overwrite --out-left and --out-right if they exist");
  add_quiet_option(options, "no line naming the images written");
  const auto parsed = parse_options(
      "render",
      "Renders the target at the blade pose through the virtual rig's two cameras (8-bit 640x480 PNG each):\n"
      "perspective-exact anti-aliased disks, the strobe's uneven light, sensor noise, motion blur, vibration\n"
      "jitter of the pair and optionally sunlight. The model: simulation/docs/rendering.md.",
      options, args);
  if (parsed.exit_now) return *parsed.exit_now;
  const auto& vm = parsed.values;
  simulation::RenderOptions render_options;
  std::array<double, 3> pose{};
  estimation::Pattern pattern = estimation::Pattern::C;
  try {
    pose = parse_pose(vm["pose"].as<std::string>());
    try {
      pattern = estimation::parse_pattern(vm["pattern"].as<std::string>());
    } catch (const std::invalid_argument& e) {
      throw UsageError{std::string("--pattern: ") + e.what()};
    }
    try {
      render_options.sun = simulation::parse_sun_position(vm["sun"].as<std::string>());
    } catch (const std::invalid_argument& e) {
      throw UsageError{std::string("--sun: ") + e.what()};
    }
    if (vm.count("noise") != 0U) {
      const double sigma = vm["noise"].as<double>();
      if (!std::isfinite(sigma) || sigma < 0.0 || sigma > 50.0) {
        throw UsageError{"--noise " + std::to_string(sigma) + ": not within [0, 50] DN"};
      }
    }
    refuse_to_overwrite("--out-left", vm["out-left"].as<std::string>(), given(vm, "force"));
    refuse_to_overwrite("--out-right", vm["out-right"].as<std::string>(), given(vm, "force"));
    if (vm.count("rig") != 0U) require_readable_file("--rig", vm["rig"].as<std::string>());
    if (vm.count("render-config") != 0U)
      require_readable_file("--render-config", vm["render-config"].as<std::string>());
  } catch (const UsageError& e) {
    return report_usage_error("render", e.message);
  }
  render_options.seed = vm["seed"].as<unsigned long long>();
  try {
    const auto rig = vm.count("rig") != 0U ? simulation::load_virtual_installation(vm["rig"].as<std::string>())
                                           : simulation::default_virtual_installation();
    auto config = vm.count("render-config") != 0U
                      ? simulation::load_render_config(vm["render-config"].as<std::string>())
                      : simulation::default_render_config();
    if (vm.count("noise") != 0U) {
      config.sensor.read_noise_dn = vm["noise"].as<double>();
      if (config.sensor.read_noise_dn == 0.0) render_options.noise = false;
    }
    const simulation::StereoRenderer renderer(rig, simulation::target_for(rig, pattern), render_options, config);
    const auto images = renderer.render(pose[0], pose[1], pose[2]);
    for (const auto& [image, key] : {std::pair{&images[0], "out-left"}, std::pair{&images[1], "out-right"}}) {
      const std::string path = vm[key].as<std::string>();
      bool written = false;
      try {
        written = cv::imwrite(path, *image);
      } catch (const cv::Exception& e) {
        std::cerr << "rsms render: --" << key << " " << path << ": " << e.what() << "\n";
        return kExitFailure;
      }
      if (!written) {
        std::cerr << "rsms render: --" << key << " " << path << ": cannot write the image\n";
        return kExitFailure;
      }
    }
  } catch (const std::exception& e) {
    std::cerr << "rsms render: " << e.what() << "\n";
    return kExitFailure;
  }
  if (given(vm, "quiet")) return kExitOk;
  std::cout << "rsms render: pattern " << estimation::pattern_letter(pattern) << " at lag " << pose[0] << " flap "
            << pose[1] << " pitch " << pose[2] << " deg, sun " << simulation::sun_position_name(render_options.sun)
            << ": " << vm["out-left"].as<std::string>() << ", " << vm["out-right"].as<std::string>() << "\n";
  return kExitOk;
}

}  // namespace rsms::cli
