// rsms estimate: offline estimation of frames given as centroid lists (issue 3 item 10).
#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "components/estimation/calibration_file.hpp"
#include "components/estimation/sample_estimator.hpp"
#include "components/estimation/target_file.hpp"
#include "simulation/camera_blobs.hpp"
#include "tools/json/json.hpp"
#include "tools/rsms/command_line.hpp"

namespace po = boost::program_options;

namespace rsms::cli {
namespace {

struct Frame {
  long long number = 0;
  std::vector<estimation::Blob> left, right;
};

// Splits a CSV line on commas (the file has no quoted fields).
std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string field;
  while (std::getline(ss, field, ',')) out.push_back(field);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

bool parse_double(const std::string& s, double& v) {
  try {
    std::size_t used = 0;
    v = std::stod(s, &used);
    return used == s.size() && std::isfinite(v);
  } catch (const std::exception&) {
    return false;
  }
}

json::Json estimate_json(long long frame, const estimation::SampleEstimate& e) {
  return json::Json{{"frame", frame},
                    {"status", estimation::to_string(e.status)},
                    {"lag_deg", e.angles.lag_deg},
                    {"flap_deg", e.angles.flap_deg},
                    {"pitch_deg", e.angles.pitch_deg},
                    {"t_mm", {e.t_mm.x(), e.t_mm.y(), e.t_mm.z()}},
                    {"sigma_deg", json::angles(e.sigma.lag_deg, e.sigma.flap_deg, e.sigma.pitch_deg)},
                    {"disks_used", e.disks_used},
                    {"dropped", e.dropped ? std::string(1, e.dropped) : std::string()},
                    {"residual_mm", e.residual_mm},
                    {"reason", e.reason}};
}

// `--json` was a switch that did nothing (the lines are JSON anyway); now it takes the FILE the lines also go to.
// The old switch, last or before another option, is dropped with a deprecation line, so scripts keep working.
std::vector<std::string> without_bare_json(const std::vector<std::string>& args) {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--json" && (i + 1 == args.size() || args[i + 1].starts_with("--"))) {
      std::cerr << "rsms estimate: --json without FILE is deprecated (the lines on standard output are JSON), use "
                   "--json FILE to also write them to FILE\n";
      continue;
    }
    out.push_back(args[i]);
  }
  return out;
}

// Where the JSON lines go: standard output unless --quiet, and FILE with --json FILE.
class JsonLines {
 public:
  JsonLines(bool quiet, const std::string& path) : quiet_(quiet) {
    if (!path.empty()) file_.open(path);
    if (!path.empty() && !file_) throw std::runtime_error(path + ": cannot write (--json)");
  }
  void emit(const json::Json& line) {
    const std::string text = json::to_text(line);
    if (!quiet_) std::cout << text << "\n";
    if (file_.is_open()) file_ << text << "\n";
  }

 private:
  bool quiet_;
  std::ofstream file_;
};

}  // namespace

int run_estimate(const std::vector<std::string>& args) {
  po::options_description options("Options");
  options.add_options()("calib", po::value<std::string>()->required()->value_name("FILE"),
                        "stereo calibration file (YAML)")(
      "target", po::value<std::string>()->required()->value_name("FILE"), "target file (YAML)")(
      "centroids", po::value<std::string>()->value_name("FILE.csv"), "CSV: frame,camera,x,y,area (camera L or R)")(
      "left", po::value<std::string>()->value_name("IMG"),
      "left image (PNG, JPEG, ...; 8-bit gray), with --right instead of --centroids")(
      "right", po::value<std::string>()->value_name("IMG"), "right image, taken at the same trigger")(
      "threshold", po::value<int>()->default_value(smart_camera::BlobExtractorConfig{}.threshold)->value_name("T"),
      "images: the smart cameras' binarisation threshold, 1..255");
  add_json_option(options, "also write the JSON lines to FILE");
  add_quiet_option(options, "no JSON lines on standard output (with --json FILE: the file only)");
  const auto parsed = parse_options(
      "estimate",
      "Estimates lag, flap and pitch of each frame of a centroid list: blobs in distorted pixels (origin at the\n"
      "top-left pixel centre, x right, y down), area in pixels, frames in increasing order. Prints one JSON\n"
      "object per frame and line. Malformed rows are reported on stderr with their line number and skipped.\n"
      "With --left and --right, one stereo pair of images instead: each image goes through the smart-camera\n"
      "model (fixed threshold, connected components, area selection, centroids in the camera link's 1/64 px),\n"
      "and one JSON line (frame 0) is printed, with the blobs each camera found.",
      options, without_bare_json(args));
  if (parsed.exit_now) return *parsed.exit_now;
  const auto& vm = parsed.values;
  const std::string calib = vm["calib"].as<std::string>(), target_path = vm["target"].as<std::string>();
  const bool images = vm.count("left") || vm.count("right");
  try {
    require_readable_file("--calib", calib);
    require_readable_file("--target", target_path);
    if (images == (vm.count("centroids") != 0)) {
      throw UsageError{"give either --centroids FILE.csv or --left IMG and --right IMG"};
    }
    if (images) {
      if (!vm.count("left") || !vm.count("right")) throw UsageError{"--left and --right go together"};
      require_readable_file("--left", vm["left"].as<std::string>());
      require_readable_file("--right", vm["right"].as<std::string>());
      const int t = vm["threshold"].as<int>();
      if (t < 1 || t > 255) throw UsageError{"--threshold " + std::to_string(t) + " is outside 1..255"};
    } else {
      require_readable_file("--centroids", vm["centroids"].as<std::string>());
    }
  } catch (const UsageError& e) {
    return report_usage_error("estimate", e.message);
  }
  std::optional<estimation::SampleEstimator> estimator;
  std::optional<JsonLines> out;
  try {
    estimator.emplace(estimation::load_calibration(calib), estimation::load_target(target_path));
    out.emplace(given(vm, "quiet"), vm.count("json") != 0 ? vm["json"].as<std::string>() : std::string());
  } catch (const std::exception& e) {
    std::cerr << "rsms estimate: " << e.what() << "\n";
    return kExitFailure;
  }

  if (images) {
    smart_camera::BlobExtractorConfig camera;
    camera.threshold = vm["threshold"].as<int>();
    try {
      smart_camera::BlobExtractor extractor(camera);
      std::array<simulation::SmartCameraOutput, 2> seen;
      for (int side = 0; side < 2; ++side) {
        const std::string path = vm[side == 0 ? "left" : "right"].as<std::string>();
        const cv::Mat image = cv::imread(path, cv::IMREAD_GRAYSCALE);
        if (image.empty()) throw std::runtime_error(path + ": cannot read the image");
        if (image.cols > camera.max_width_px || image.rows > camera.max_height_px) {
          throw std::runtime_error(path + ": image is " + std::to_string(image.cols) + "x" +
                                   std::to_string(image.rows) + ", the smart camera takes at most " +
                                   std::to_string(camera.max_width_px) + "x" + std::to_string(camera.max_height_px));
        }
        seen[static_cast<std::size_t>(side)] = simulation::camera_blobs(image, extractor);
      }
      json::Json line = estimate_json(0, estimator->estimate(seen[0].blobs, seen[1].blobs));
      line["blobs"] = {seen[0].blobs.size(), seen[1].blobs.size()};
      line["frame_flags"] = {int{seen[0].flags}, int{seen[1].flags}};
      out->emit(line);
      return kExitOk;
    } catch (const std::exception& e) {
      std::cerr << "rsms estimate: " << e.what() << "\n";
      return kExitFailure;
    }
  }
  const std::string csv = vm["centroids"].as<std::string>();
  std::ifstream in(csv);
  std::string line;
  int line_number = 0, bad_rows = 0;
  std::vector<Frame> frames;
  if (!std::getline(in, line) || (++line_number, line.rfind("frame,camera,x,y,area", 0) != 0)) {
    std::cerr << "rsms estimate: " << csv << ":1: header must be 'frame,camera,x,y,area'\n";
    return kExitFailure;
  }
  while (std::getline(in, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    const auto f = split(line);
    double frame_d = 0, x = 0, y = 0, area = 0;
    std::string problem;
    if (f.size() != 5)
      problem = "expected 5 fields, got " + std::to_string(f.size());
    else if (!parse_double(f[0], frame_d) || frame_d < 0 || frame_d != std::floor(frame_d))
      problem = "frame '" + f[0] + "' is not a non-negative integer";
    else if (f[1] != "L" && f[1] != "R")
      problem = "camera '" + f[1] + "' is not L or R";
    else if (!parse_double(f[2], x) || !parse_double(f[3], y))
      problem = "x or y is not a number";
    else if (!parse_double(f[4], area) || area < 0)
      problem = "area '" + f[4] + "' is not a non-negative number";
    const auto frame = static_cast<long long>(frame_d);
    if (problem.empty() && !frames.empty() && frame < frames.back().number) {
      problem = "frame " + std::to_string(frame) + " after frame " + std::to_string(frames.back().number) +
                " (frames must be in increasing order)";
    }
    if (!problem.empty()) {
      std::cerr << "rsms estimate: " << csv << ":" << line_number << ": " << problem << "; row skipped\n";
      ++bad_rows;
      continue;
    }
    if (frames.empty() || frames.back().number != frame) frames.push_back({frame, {}, {}});
    (f[1] == "L" ? frames.back().left : frames.back().right).push_back({{x, y}, area});
  }
  for (const Frame& fr : frames) {
    out->emit(estimate_json(fr.number, estimator->estimate(fr.left, fr.right)));
  }
  if (bad_rows > 0) std::cerr << "rsms estimate: " << bad_rows << " malformed row(s) skipped\n";
  return kExitOk;
}

}  // namespace rsms::cli
