// rsms calibrate: Zhang calibration of each camera and of the pair from chessboard images on disk, then the
// hub registration from fixture views of the target (issue 4 item 4). Writes the measurement core's
// calibration file.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "components/estimation/calibration_file.hpp"
#include "components/estimation/target_file.hpp"
#include "tools/calibration/fixture_file.hpp"
#include "tools/calibration/hub_registration.hpp"
#include "tools/calibration/stereo_calibration.hpp"
#include "tools/calibration/virtual_rig_calibration.hpp"
#include "tools/json/json.hpp"
#include "tools/rsms/command_line.hpp"

namespace po = boost::program_options;

namespace rsms::cli {
namespace {

// `quiet`: the counts without a line per rejected view.
void print_stereo(const calibration::StereoCalibrationResult& r, bool quiet) {
  std::printf("stereo calibration: %d view(s) used, %zu rejected\n", r.views_used, r.rejected.size());
  for (const auto& v : r.rejected) {
    if (!quiet) std::printf("  rejected: %s + %s: %s\n", v.left_name.c_str(), v.right_name.c_str(), v.reason.c_str());
  }
  std::printf("  RMS reprojection error: left %.4f px, right %.4f px, stereo %.4f px\n", r.rms_left_px, r.rms_right_px,
              r.rms_stereo_px);
  const auto& m = r.model;
  std::printf("  left:  fx %.2f fy %.2f cx %.2f cy %.2f px; right: fx %.2f fy %.2f cx %.2f cy %.2f px\n",
              m.left.K(0, 0), m.left.K(1, 1), m.left.K(0, 2), m.left.K(1, 2), m.right.K(0, 0), m.right.K(1, 1),
              m.right.K(0, 2), m.right.K(1, 2));
  std::printf("  baseline %.3f mm\n", r.baseline_mm());
}

void print_registration(const calibration::HubRegistrationResult& r, bool quiet) {
  std::printf("hub registration: %d fixture view(s) used, %zu rejected; residual RMS %.4f mm, max %.4f mm\n",
              r.views_used, r.rejected.size(), r.rms_residual_mm, r.max_residual_mm);
  if (quiet) return;
  for (const auto& v : r.rejected) std::printf("  rejected: %s: %s\n", v.name.c_str(), v.reason.c_str());
}

std::string result_json(const calibration::StereoCalibrationResult& s,
                        const std::optional<calibration::HubRegistrationResult>& h, const std::string& out) {
  json::Json rejected = json::Json::array();
  for (const auto& r : s.rejected) {
    rejected.push_back(json::Json{{"left", r.left_name}, {"right", r.right_name}, {"reason", r.reason}});
  }
  json::Json hub = nullptr;
  if (h) {
    hub = json::Json{{"views_used", h->views_used},
                     {"rejected", h->rejected.size()},
                     {"rms_residual_mm", h->rms_residual_mm},
                     {"max_residual_mm", h->max_residual_mm}};
  }
  const json::Json result{{"calibration_file", out},         {"views_used", s.views_used},
                          {"rejected", std::move(rejected)}, {"rms_left_px", s.rms_left_px},
                          {"rms_right_px", s.rms_right_px},  {"rms_stereo_px", s.rms_stereo_px},
                          {"baseline_mm", s.baseline_mm()},  {"hub_registration", std::move(hub)}};
  return json::to_text(result, 1) + "\n";
}

int write_json(const std::string& path, const std::string& text) {
  if (path.empty()) return kExitOk;
  std::ofstream j(path);
  if (!(j << text)) {
    std::cerr << "rsms calibrate: cannot write '" << path << "'\n";
    return kExitFailure;
  }
  return kExitOk;
}

int calibrate_virtual(const std::string& out, const std::string& save_dir, std::uint64_t seed, const std::string& json,
                      bool quiet) {
  try {
    calibration::VirtualCalibrationOptions o;
    o.seed = seed;
    o.save_images_dir = save_dir;
    if (!quiet)
      std::printf("rendering %d chessboard views and %zu x %d fixture views of the virtual rig ...\n", o.board_views,
                  calibration::default_fixture_poses().size(), o.frames_per_fixture_pose);
    std::fflush(stdout);
    const auto r = calibration::calibrate_virtual_rig(simulation::default_virtual_installation(), o);
    print_stereo(r.stereo, quiet);
    print_registration(r.hub, quiet);
    std::printf(
        "against the rig's truth: baseline %+.4f %%, focal lengths within %.4f %%, hub_T_left %.4f deg and "
        "%.4f mm\n",
        r.baseline_error_percent, r.focal_error_percent_max, r.hub_rotation_error_deg, r.hub_translation_error_mm);
    estimation::save_calibration(out, r.estimated);
    std::printf("wrote %s\n", out.c_str());
    if (!save_dir.empty()) {
      std::printf(
          "images, target.yaml and fixture.yaml in %s: rsms calibrate --left '%s/board-*-left.png' --right "
          "'%s/board-*-right.png' --board %dx%d --square %g --fixture %s/fixture.yaml --out FILE redoes it\n",
          save_dir.c_str(), save_dir.c_str(), save_dir.c_str(), o.board.cols, o.board.rows, o.board.square_mm,
          save_dir.c_str());
    }
    return write_json(json, result_json(r.stereo, r.hub, out));
  } catch (const std::exception& e) {
    std::cerr << "rsms calibrate: " << e.what() << "\n";
    return kExitFailure;
  }
}

}  // namespace

int run_calibrate(const std::vector<std::string>& args) {
  po::options_description options("Options");
  double square_mm = 0.0;
  options.add_options()("left", po::value<std::string>()->value_name("GLOB"), "glob of the left chessboard images")(
      "right", po::value<std::string>()->value_name("GLOB"),
      "glob of the right chessboard images (paired in name order)")(
      "board", po::value<std::string>()->value_name("COLSxROWS"), "inner corners COLSxROWS, e.g. 9x6")(
      "square", po::value<double>(&square_mm)->value_name("MM"), "side of one square, mm")(
      "virtual", po::bool_switch(), "calibrate the virtual rig from its own rendered chessboard and fixture views")(
      "save-images", po::value<std::string>()->value_name("DIR"),
      "--virtual: also write every rendered image, target.yaml and\n"
      "fixture.yaml into this folder (to redo the calibration from files)")(
      "seed", po::value<std::uint64_t>()->default_value(1)->value_name("N"), "--virtual: seed of the rendered noise")(
      "out", po::value<std::string>()->required()->value_name("FILE"), "calibration file to write (YAML)")(
      "fixture", po::value<std::string>()->value_name("FILE"),
      "fixture file: target views at known poses, for hub_T_left")(
      "unregistered", po::bool_switch(), "write the file without hub registration (hub_T_left = identity)");
  add_json_option(options, "also write the results to FILE");
  add_force_option(options, "overwrite --out if it exists");
  add_quiet_option(options, "no progress lines and no line per rejected view (the counts and errors remain)");
  const auto parsed = parse_options(
      "calibrate",
      "Zhang calibration of each camera and of the pair with OpenCV (5-term distortion k1 k2 p1 p2 k3) from\n"
      "chessboard images on disk (PNG, JPEG, ...; quote the globs), then the registration of the pair in the hub\n"
      "frame (hub_T_left) from views of the target at known fixture poses (--fixture; format in\n"
      "tools/docs/calibration.md). Prints the per-camera and stereo RMS reprojection errors, the views used and\n"
      "each view rejected with the reason, and writes the calibration file of the measurement core. Without a\n"
      "fixture the file can only be written with --unregistered: its hub_T_left is then the identity and its\n"
      "angles are meaningless until registered. --virtual renders 20 chessboard views and 27 fixture views of\n"
      "the virtual rig, calibrates from them the same way, and also prints the errors against the rig's truth.\n"
      "From files: --left, --right, --board, --square and --out, with --fixture or --unregistered. Virtual:\n"
      "--virtual --out, with --save-images and --seed.",
      options, args);
  if (parsed.exit_now) return *parsed.exit_now;
  const auto& vm = parsed.values;
  const std::string out = vm["out"].as<std::string>();
  if (vm["virtual"].as<bool>()) {
    for (const char* o : {"left", "right", "board", "square", "fixture"}) {
      if (vm.count(o)) return report_usage_error("calibrate", std::string("--") + o + " does not go with --virtual");
    }
    refuse_to_overwrite("--out", out, given(vm, "force"));
    return calibrate_virtual(out, vm.count("save-images") ? vm["save-images"].as<std::string>() : std::string(),
                             vm["seed"].as<std::uint64_t>(),
                             vm.count("json") ? vm["json"].as<std::string>() : std::string(), given(vm, "quiet"));
  }
  for (const char* o : {"left", "right", "board", "square"}) {
    if (!vm.count(o)) return report_usage_error("calibrate", std::string("--") + o + " is required (or --virtual)");
  }
  const bool unregistered = vm["unregistered"].as<bool>();
  const std::optional<std::string> fixture =
      vm.count("fixture") ? std::optional(vm["fixture"].as<std::string>()) : std::nullopt;
  calibration::BoardSpec board;
  try {
    board = calibration::parse_board(vm["board"].as<std::string>(), square_mm);
    if (fixture && unregistered) throw UsageError{"--fixture and --unregistered exclude each other"};
    if (!fixture && !unregistered) {
      throw UsageError{
          "hub_T_left needs --fixture FILE (target views at known poses); --unregistered writes the "
          "file without it"};
    }
    if (fixture) require_readable_file("--fixture", *fixture);
    refuse_to_overwrite("--out", out, given(vm, "force"));
  } catch (const std::invalid_argument& e) {
    return report_usage_error("calibrate", e.what());
  } catch (const UsageError& e) {
    return report_usage_error("calibrate", e.message);
  }
  try {
    const auto views = calibration::load_stereo_views(vm["left"].as<std::string>(), vm["right"].as<std::string>());
    if (!given(vm, "quiet"))
      std::printf("calibrating from %zu view(s), board %dx%d, square %g mm\n", views.size(), board.cols, board.rows,
                  board.square_mm);
    std::fflush(stdout);
    const auto stereo = calibration::calibrate_stereo(views, board);
    print_stereo(stereo, given(vm, "quiet"));
    estimation::StereoModel model = stereo.model;
    std::optional<calibration::HubRegistrationResult> hub;
    if (fixture) {
      const auto spec = calibration::load_fixture(*fixture);
      hub = calibration::register_hub(model, spec.nominal_hub_T_left, estimation::load_target(spec.target_path),
                                      calibration::fixture_views_from_images(spec));
      print_registration(*hub, given(vm, "quiet"));
      model.hub_T_left = hub->hub_T_left;
    } else {
      std::printf("hub_T_left NOT registered: the identity is written (--unregistered)\n");
    }
    estimation::save_calibration(out, model);
    std::printf("wrote %s\n", out.c_str());
    return write_json(vm.count("json") ? vm["json"].as<std::string>() : std::string(), result_json(stereo, hub, out));
  } catch (const std::exception& e) {
    std::cerr << "rsms calibrate: " << e.what() << "\n";
    return kExitFailure;
  }
}

}  // namespace rsms::cli
