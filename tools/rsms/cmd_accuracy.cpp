// rsms accuracy: the paper's Table 3 through the virtual rig (issue 3 item 9).
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include "simulation/accuracy_campaign.hpp"
#include "tools/rsms/accuracy_images.hpp"
#include "tools/rsms/campaign_json.hpp"
#include "tools/rsms/command_line.hpp"
#include "tools/rsms/error_plot.hpp"

namespace po = boost::program_options;

namespace rsms::cli {

int run_accuracy(const std::vector<std::string>& args) {
  po::options_description options("Options");
  options.add_options()("mode", po::value<std::string>()->required(),
                        "centroids (the camera model's centroids) or images (rendered images)")(
      "pattern", po::value<std::string>()->default_value("C"),
      "target pattern A, B or C (images: also a list, e.g. A,B,C, compared as in the paper's Table 4)")(
      "noise-px", po::value<double>()->default_value(simulation::kDefaultCentroidNoisePx),
      "1-sigma Gaussian centroid noise per image axis, px (default: the repeatability of a thresholded\n"
      "disk centroid; it gives this rig 0.013/0.013/0.030 deg lag/flap/pitch, the order of the paper's type-A\n"
      "scatter 0.02/0.03/0.08 deg; see simulation/docs/README.md)")(
      "fault", po::value<std::string>()->default_value("none"), "none, spurious or missing (one per frame)")(
      "seed", po::value<std::uint64_t>()->default_value(1), "seed of the noise and the faults")(
      "json", po::value<std::string>(), "also write the per-case errors and the summary to this JSON file")(
      "plot", po::value<std::string>(), "also plot the error per case (as the paper's Figure 14), FILE.svg or .png")(
      "sun", po::value<std::string>()->default_value("none"), "images: sunlight none, upper, middle or lower")(
      "calib", po::value<std::string>(),
      "images: measure with this calibration file (default: the virtual rig\n"
      "calibrates itself from rendered chessboard and fixture views)")(
      "true-calibration", po::bool_switch(), "images: measure with the rig's true model (comparison only)");
  const auto parsed = parse_options(
      "accuracy",
      "--mode centroids|images --pattern A|B|C [--noise-px S] [--fault none|spurious|missing] [--sun "
      "none|upper|middle|lower] [--calib FILE | --true-calibration] [--seed N] [--json FILE] [--plot FILE.png|svg]",
      "Runs the 40 poses of the paper's Table 3 through the virtual rig's camera model with Gaussian centroid\n"
      "noise, estimates each sample with the full pipeline (matching, triangulation, SVD fit, 7-of-8 recovery)\n"
      "and with the ideal pipeline (true labels, linear triangulation, SVD fit) on the same centroids, and prints\n"
      "the error per case and a summary. 'wrong' counts outputs not marked INVALID that are off by > 0.5 deg.\n"
      "--mode images renders the target at each pose instead (the strobe's non-uniform light, noise, vibration\n"
      "jitter, --sun), runs each image through the smart-camera model and the camera link, and measures with the\n"
      "calibration the rig estimated from its own rendered chessboard and fixture views; the summary is the\n"
      "paper's Table 4 (max, min, mean error per angle; cases with wrongly detected blobs before and after\n"
      "recovery). --noise-px and --fault belong to --mode centroids.",
      options, args);
  if (parsed.exit_now) return *parsed.exit_now;
  const auto& vm = parsed.values;
  simulation::CampaignOptions opt;
  const std::string mode = vm["mode"].as<std::string>();
  if (mode == "images") {
    AccuracyImagesOptions io;
    try {
      std::stringstream list(vm["pattern"].as<std::string>());
      for (std::string p; std::getline(list, p, ',');) io.patterns.push_back(estimation::parse_pattern(p));
      io.sun = simulation::parse_sun_position(vm["sun"].as<std::string>());
    } catch (const std::invalid_argument& e) {
      return report_usage_error("accuracy", std::string("--pattern or --sun: ") + e.what());
    }
    if (io.patterns.empty()) return report_usage_error("accuracy", "--pattern is empty");
    if (!vm["noise-px"].defaulted() || !vm["fault"].defaulted()) {
      return report_usage_error("accuracy",
                                "--noise-px and --fault belong to --mode centroids (images have the "
                                "renderer's noise and real blob faults)");
    }
    io.seed = vm["seed"].as<std::uint64_t>();
    io.true_calibration = vm["true-calibration"].as<bool>();
    if (vm.count("calib")) {
      io.calib_path = vm["calib"].as<std::string>();
      if (io.true_calibration)
        return report_usage_error("accuracy", "--calib and --true-calibration exclude each other");
      try {
        require_readable_file("--calib", io.calib_path);
      } catch (const UsageError& e) {
        return report_usage_error("accuracy", e.message);
      }
    }
    if (vm.count("json")) io.json_path = vm["json"].as<std::string>();
    if (vm.count("plot")) io.plot_path = vm["plot"].as<std::string>();
    return run_accuracy_images(io);
  }
  if (mode != "centroids") {
    return report_usage_error("accuracy", "--mode must be 'centroids' or 'images', not '" + mode + "'");
  }
  if (!vm["sun"].defaulted() || vm.count("calib") || vm["true-calibration"].as<bool>()) {
    return report_usage_error("accuracy", "--sun, --calib and --true-calibration belong to --mode images");
  }
  try {
    opt.pattern = estimation::parse_pattern(vm["pattern"].as<std::string>());
  } catch (const std::invalid_argument& e) {
    return report_usage_error("accuracy", std::string("--pattern: ") + e.what());
  }
  opt.noise_px = vm["noise-px"].as<double>();
  if (!(opt.noise_px >= 0.0 && opt.noise_px <= 10.0)) {
    return report_usage_error("accuracy", "--noise-px must be in [0, 10] px");
  }
  const std::string fault = vm["fault"].as<std::string>();
  if (fault == "none")
    opt.fault = simulation::BlobFault::kNone;
  else if (fault == "spurious")
    opt.fault = simulation::BlobFault::kSpurious;
  else if (fault == "missing")
    opt.fault = simulation::BlobFault::kMissing;
  else
    return report_usage_error("accuracy", "--fault must be none, spurious or missing, not '" + fault + "'");
  opt.seed = vm["seed"].as<std::uint64_t>();

  simulation::CampaignResult run;
  try {
    run = simulation::run_centroid_campaign(simulation::default_virtual_installation(), opt);
  } catch (const std::exception& e) {
    std::cerr << "rsms accuracy: " << e.what() << "\n";
    return kExitFailure;
  }

  const auto dims = estimation::pattern_dimensions(opt.pattern);
  std::printf(
      "Table 3 (paper) through the virtual rig: pattern %c (L1 %.0f mm, disks %.0f mm), centroid noise %.3f px "
      "(1 sigma per axis), fault %s, seed %llu\n",
      estimation::pattern_letter(opt.pattern), dims.L1_mm, dims.L2_mm, opt.noise_px, fault.c_str(),
      static_cast<unsigned long long>(opt.seed));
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
  const auto& s = run.summary;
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

  if (vm.count("plot") != 0) {
    std::vector<PlottedCase> cases;
    for (const auto& c : run.cases) {
      cases.push_back({c.pose.case_number, c.error_deg, c.estimate.status == estimation::SampleStatus::kInvalid,
                       c.estimate.status == estimation::SampleStatus::kRecovered});
    }
    try {
      write_error_plot(vm["plot"].as<std::string>(),
                       std::string("Table 3, centroid model, pattern ") + estimation::pattern_letter(opt.pattern) +
                           ": error per case (deg)",
                       cases);
    } catch (const std::exception& e) {
      std::cerr << "rsms accuracy: " << e.what() << "\n";
      return kExitFailure;
    }
  }
  if (vm.count("json") != 0) {
    const std::string path = vm["json"].as<std::string>();
    std::ofstream out(path);
    if (!out) {
      std::cerr << "rsms accuracy: cannot write '" << path << "'\n";
      return kExitFailure;
    }
    json::Json cases = json::Json::array();
    for (const auto& c : run.cases) {
      json::Json one = case_fields(c.pose, c.estimate, c.error_deg,
                                   json::angles(c.ideal_error_deg[0], c.ideal_error_deg[1], c.ideal_error_deg[2]));
      one["wrong"] = c.wrong;
      one["fault"] = c.fault;
      one["reason"] = c.estimate.reason;
      cases.push_back(std::move(one));
    }
    const json::Json doc{{"mode", "centroids"},
                         {"pattern", std::string(1, estimation::pattern_letter(opt.pattern))},
                         {"noise_px", opt.noise_px},
                         {"fault", fault},
                         {"seed", opt.seed},
                         {"cases", std::move(cases)},
                         {"summary", summary_fields(s)}};
    out << json::to_text(doc, 1) << "\n";
  }
  return kExitOk;
}

}  // namespace rsms::cli
