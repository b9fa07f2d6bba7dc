// rsms accuracy: the paper's Table 3 through the virtual rig (issue 3 item 9). Parse into AccuracyOptions, run the
// campaign, report (table, summary, plot, JSON); --mode images goes to cmd_accuracy_images.cpp after parsing.
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <variant>

#include "simulation/accuracy_campaign.hpp"
#include "tools/rsms/accuracy_images.hpp"
#include "tools/rsms/campaign_json.hpp"
#include "tools/rsms/command_line.hpp"
#include "tools/rsms/error_plot.hpp"

namespace po = boost::program_options;

namespace rsms::cli {

namespace {

// What `rsms accuracy --mode centroids` was asked for.
struct CentroidOptions {
  simulation::CampaignOptions campaign;
  std::string fault_name;  // as given: "none", "spurious" or "missing"
  std::string json_path;   // empty: no JSON
  std::string plot_path;   // empty: no plot
  bool quiet = false;
};

po::options_description declare_options() {
  po::options_description options("Options");
  options.add_options()("mode", po::value<std::string>()->required()->value_name("centroids|images"),
                        "centroids (the camera model's centroids) or images (rendered images)")(
      "pattern", po::value<std::string>()->default_value("C")->value_name("A|B|C"),
      "target pattern A, B or C (images: also a list, e.g. A,B,C, compared as in the paper's Table 4)")(
      "noise-px", po::value<double>()->default_value(simulation::kDefaultCentroidNoisePx)->value_name("S"),
      "1-sigma Gaussian centroid noise per image axis, px (default: the repeatability of a thresholded\n"
      "disk centroid; it gives this rig 0.013/0.013/0.030 deg lag/flap/pitch, the order of the paper's type-A\n"
      "scatter 0.02/0.03/0.08 deg; see simulation/docs/README.md)")(
      "fault", po::value<std::string>()->default_value("none")->value_name("none|spurious|missing"),
      "none, spurious or missing (one per frame)")(
      "seed", po::value<std::uint64_t>()->default_value(1)->value_name("N"), "seed of the noise and the faults")(
      "plot", po::value<std::string>()->value_name("FILE"),
      "also plot the error per case (as the paper's Figure 14), FILE.svg or .png")(
      "sun", po::value<std::string>()->default_value("none")->value_name("none|upper|middle|lower"),
      "images: sunlight none, upper, middle or lower")(
      "calib", po::value<std::string>()->value_name("FILE"),
      "images: measure with this calibration file (default: the virtual rig\n"
      "calibrates itself from rendered chessboard and fixture views)")(
      "true-calibration", po::bool_switch(), "images: measure with the rig's true model (comparison only)");
  add_json_option(options, "also write the per-case errors and the summary to FILE");
  add_quiet_option(options, "no table per case (the summary only)");
  return options;
}

AccuracyImagesOptions images_options(const po::variables_map& vm) {
  AccuracyImagesOptions io;
  try {
    std::stringstream list(vm["pattern"].as<std::string>());
    for (std::string p; std::getline(list, p, ',');) io.patterns.push_back(estimation::parse_pattern(p));
    io.sun = simulation::parse_sun_position(vm["sun"].as<std::string>());
  } catch (const std::invalid_argument& e) {
    throw UsageError{std::string("--pattern or --sun: ") + e.what()};
  }
  if (io.patterns.empty()) throw UsageError{"--pattern is empty"};
  if (!vm["noise-px"].defaulted() || !vm["fault"].defaulted()) {
    throw UsageError{
        "--noise-px and --fault belong to --mode centroids (images have the renderer's noise and real blob faults)"};
  }
  io.seed = vm["seed"].as<std::uint64_t>();
  io.true_calibration = vm["true-calibration"].as<bool>();
  if (vm.count("calib")) {
    io.calib_path = vm["calib"].as<std::string>();
    if (io.true_calibration) throw UsageError{"--calib and --true-calibration exclude each other"};
    require_readable_file("--calib", io.calib_path);
  }
  if (vm.count("json")) io.json_path = vm["json"].as<std::string>();
  if (vm.count("plot")) io.plot_path = vm["plot"].as<std::string>();
  io.quiet = given(vm, "quiet");
  return io;
}

CentroidOptions centroid_options(const po::variables_map& vm) {
  if (!vm["sun"].defaulted() || vm.count("calib") || vm["true-calibration"].as<bool>()) {
    throw UsageError{"--sun, --calib and --true-calibration belong to --mode images"};
  }
  CentroidOptions o;
  try {
    o.campaign.pattern = estimation::parse_pattern(vm["pattern"].as<std::string>());
  } catch (const std::invalid_argument& e) {
    throw UsageError{std::string("--pattern: ") + e.what()};
  }
  o.campaign.noise_px = vm["noise-px"].as<double>();
  if (!(o.campaign.noise_px >= 0.0 && o.campaign.noise_px <= 10.0)) {
    throw UsageError{"--noise-px must be in [0, 10] px"};
  }
  o.fault_name = vm["fault"].as<std::string>();
  if (o.fault_name == "none")
    o.campaign.fault = simulation::BlobFault::kNone;
  else if (o.fault_name == "spurious")
    o.campaign.fault = simulation::BlobFault::kSpurious;
  else if (o.fault_name == "missing")
    o.campaign.fault = simulation::BlobFault::kMissing;
  else
    throw UsageError{"--fault must be none, spurious or missing, not '" + o.fault_name + "'"};
  o.campaign.seed = vm["seed"].as<std::uint64_t>();
  if (vm.count("json") != 0) o.json_path = vm["json"].as<std::string>();
  if (vm.count("plot") != 0) o.plot_path = vm["plot"].as<std::string>();
  o.quiet = given(vm, "quiet");
  return o;
}

// The options of one mode, or an exit code when the command stops here (help, usage error).
std::variant<int, CentroidOptions, AccuracyImagesOptions> parse(const std::vector<std::string>& args) {
  const auto parsed = parse_options(
      "accuracy",
      "Runs the 40 poses of the paper's Table 3 through the virtual rig's camera model with Gaussian centroid\n"
      "noise, estimates each sample with the full pipeline (matching, triangulation, SVD fit, 7-of-8 recovery)\n"
      "and with the ideal pipeline (true labels, linear triangulation, SVD fit) on the same centroids, and prints\n"
      "the error per case and a summary. 'wrong' counts outputs not marked INVALID that are off by > 0.5 deg.\n"
      "--mode images renders the target at each pose instead (the strobe's non-uniform light, noise, vibration\n"
      "jitter, --sun), runs each image through the smart-camera model and the camera link, and measures with the\n"
      "calibration the rig estimated from its own rendered chessboard and fixture views; the summary is the\n"
      "paper's Table 4 (max, min, mean error per angle; cases with wrongly detected blobs before and after\n"
      "recovery). --noise-px and --fault belong to --mode centroids.",
      declare_options(), args);
  if (parsed.exit_now) return *parsed.exit_now;
  const auto& vm = parsed.values;
  const std::string mode = vm["mode"].as<std::string>();
  if (mode == "images") return images_options(vm);
  if (mode != "centroids") throw UsageError{"--mode must be 'centroids' or 'images', not '" + mode + "'"};
  return centroid_options(vm);
}

void print_header(const CentroidOptions& o) {
  const auto dims = estimation::pattern_dimensions(o.campaign.pattern);
  std::printf(
      "Table 3 (paper) through the virtual rig: pattern %c (L1 %.0f mm, disks %.0f mm), centroid noise %.3f px "
      "(1 sigma per axis), fault %s, seed %llu\n",
      estimation::pattern_letter(o.campaign.pattern), dims.L1_mm, dims.L2_mm, o.campaign.noise_px, o.fault_name.c_str(),
      static_cast<unsigned long long>(o.campaign.seed));
}

void print_cases(const simulation::CampaignResult& run) {
  std::printf(
      "error = estimate - imposed pose; ideal = same centroids, true labels, linear triangulation, SVD fit\n\n");
  std::printf("%4s | %-17s | %-9s %5s %4s %8s | %-26s | %-26s | %6s\n", "", "pose deg", "", "", "", "residual",
              "error deg", "ideal error deg", "sigma");
  std::printf("%4s | %5s %5s %5s | %-9s %5s %4s %8s | %8s %8s %8s | %8s %8s %8s | %6s\n", "case", "lag", "flap",
              "pitch", "status", "disks", "drop", "mm", "lag", "flap", "pitch", "lag", "flap", "pitch", "pitch");
  for (const auto& c : run.cases) {
    const auto& e = c.estimate;
    const bool out = e.status != estimation::SampleStatus::kInvalid;
    std::printf("%4d | %5.1f %5.1f %5.1f | %-9s %5d %4s %8.4f | ", c.pose.case_number, c.pose.lag_deg, c.pose.flap_deg,
                c.pose.pitch_deg, estimation::to_string(e.status).c_str(), e.disks_used,
                e.dropped ? std::string(1, e.dropped).c_str() : "-", e.residual_mm);
    if (out) {
      std::printf("%+8.4f %+8.4f %+8.4f", c.error_deg[0], c.error_deg[1], c.error_deg[2]);
    } else {
      std::printf("%8s %8s %8s", "-", "-", "-");
    }
    std::printf(" | %+8.4f %+8.4f %+8.4f | %6.4f%s%s%s\n", c.ideal_error_deg[0], c.ideal_error_deg[1],
                c.ideal_error_deg[2], e.sigma.pitch_deg, c.wrong ? "  WRONG (> 0.5 deg, not flagged)" : "",
                c.fault.empty() ? "" : "  fault: ", c.fault.c_str());
    if (!out) std::printf("       INVALID: %s\n", e.reason.c_str());
  }
}

void print_summary(const simulation::CampaignSummary& s) {
  std::printf("\nsummary: %d cases: %d VALID, %d RECOVERED, %d INVALID; wrong (output off by > 0.5 deg): %d\n", s.cases,
              s.valid, s.recovered, s.invalid, s.wrong);
  std::printf("               %10s %10s %10s\n", "lag", "flap", "pitch");
  std::printf("max |error|    %10.4f %10.4f %10.4f  deg (outputs not INVALID)\n", s.max_abs_error_deg[0],
              s.max_abs_error_deg[1], s.max_abs_error_deg[2]);
  std::printf("ideal max      %10.4f %10.4f %10.4f  deg (same centroids, true labels)\n", s.ideal_max_abs_error_deg[0],
              s.ideal_max_abs_error_deg[1], s.ideal_max_abs_error_deg[2]);
  std::printf("mean error     %+10.4f %+10.4f %+10.4f  deg\n", s.mean_error_deg[0], s.mean_error_deg[1],
              s.mean_error_deg[2]);
  std::printf("requirement (paper Table 1): 0.5 deg mandatory %s, 0.1 deg desired %s\n",
              simulation::bound_verdict(s.cases, s.invalid, s.max_abs_error_deg, 0.5).c_str(),
              simulation::bound_verdict(s.cases, s.invalid, s.max_abs_error_deg, 0.1).c_str());
}

void write_plot(const CentroidOptions& o, const simulation::CampaignResult& run) {
  std::vector<PlottedCase> cases;
  for (const auto& c : run.cases) {
    cases.push_back({c.pose.case_number, c.error_deg, c.estimate.status == estimation::SampleStatus::kInvalid,
                     c.estimate.status == estimation::SampleStatus::kRecovered});
  }
  write_error_plot(o.plot_path,
                   std::string("Table 3, centroid model, pattern ") + estimation::pattern_letter(o.campaign.pattern) +
                       ": error per case (deg)",
                   cases);
}

json::Json result_json(const CentroidOptions& o, const simulation::CampaignResult& run) {
  json::Json cases = json::Json::array();
  for (const auto& c : run.cases) {
    json::Json one = case_fields(c.pose, c.estimate, c.error_deg,
                                 json::angles(c.ideal_error_deg[0], c.ideal_error_deg[1], c.ideal_error_deg[2]));
    one["wrong"] = c.wrong;
    one["fault"] = c.fault;
    one["reason"] = c.estimate.reason;
    cases.push_back(std::move(one));
  }
  return json::Json{{"mode", "centroids"},
                    {"pattern", std::string(1, estimation::pattern_letter(o.campaign.pattern))},
                    {"noise_px", o.campaign.noise_px},
                    {"fault", o.fault_name},
                    {"seed", o.campaign.seed},
                    {"cases", std::move(cases)},
                    {"summary", summary_fields(run.summary)}};
}

// Runs the centroid campaign and reports it; exit 1 when it could not run or its plot or JSON not be written.
int run_centroids(const CentroidOptions& o) {
  simulation::CampaignResult run;
  try {
    run = simulation::run_centroid_campaign(simulation::default_virtual_installation(), o.campaign);
  } catch (const std::exception& e) {
    std::cerr << "rsms accuracy: " << e.what() << "\n";
    return kExitFailure;
  }
  print_header(o);
  if (!o.quiet) print_cases(run);
  print_summary(run.summary);
  if (!o.plot_path.empty()) {
    try {
      write_plot(o, run);
    } catch (const std::exception& e) {
      std::cerr << "rsms accuracy: " << e.what() << "\n";
      return kExitFailure;
    }
  }
  if (!o.json_path.empty()) {
    std::ofstream out(o.json_path);
    if (!out) {
      std::cerr << "rsms accuracy: cannot write '" << o.json_path << "'\n";
      return kExitFailure;
    }
    out << json::to_text(result_json(o, run), 1) << "\n";
  }
  return kExitOk;
}

}  // namespace

int run_accuracy(const std::vector<std::string>& args) {
  const auto options = parse(args);
  if (const int* exit_now = std::get_if<int>(&options)) return *exit_now;
  if (const auto* images = std::get_if<AccuracyImagesOptions>(&options)) return run_accuracy_images(*images);
  return run_centroids(std::get<CentroidOptions>(options));
}

}  // namespace rsms::cli
