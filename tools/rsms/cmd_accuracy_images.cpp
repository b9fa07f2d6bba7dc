// rsms accuracy --mode images: Table 3 on rendered images (issue 4 item 5), measured with the calibration the
// virtual rig estimated from its own rendered chessboard and fixture views (or --calib FILE, or the truth).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "components/estimation/calibration_file.hpp"
#include "simulation/accuracy_campaign.hpp"
#include "simulation/image_campaign.hpp"
#include "tools/calibration/virtual_rig_calibration.hpp"
#include "tools/rsms/accuracy_images.hpp"
#include "tools/rsms/campaign_json.hpp"
#include "tools/rsms/error_plot.hpp"

namespace rsms::cli {
namespace {

json::Json angles_or_null(const std::array<double, 3>& v) {
  if (!std::isfinite(v[0] + v[1] + v[2])) return nullptr;
  return json::angles(v[0], v[1], v[2]);
}

json::Json summary_json(const simulation::ImageCampaignSummary& s) {
  json::Json j = summary_fields(s);
  j["min_abs_error_deg"] = json::angles(s.min_abs_error_deg[0], s.min_abs_error_deg[1], s.min_abs_error_deg[2]);
  j["raw_blobs_wrong"] = s.raw_blobs_wrong;
  j["wrong_blobs_after_recovery"] = s.wrong_blobs_after_recovery;
  return j;
}

void print_cases(const simulation::ImageCampaignResult& run) {
  std::printf("%4s | %5s %5s %5s | %-9s %5s %4s %5s | %8s %8s %8s | %8s %8s %8s | %s\n", "case", "lag", "flap", "pitch",
              "status", "disks", "drop", "blobs", "err lag", "flap", "pitch", "ideal", "flap", "pitch",
              "blobs before recovery");
  for (const auto& c : run.cases) {
    const auto& e = c.estimate;
    std::printf("%4d | %5.1f %5.1f %5.1f | %-9s %5d %4s %2d/%-2d | ", c.pose.case_number, c.pose.lag_deg,
                c.pose.flap_deg, c.pose.pitch_deg, estimation::to_string(e.status).c_str(), e.disks_used,
                e.dropped ? std::string(1, e.dropped).c_str() : "-", c.blobs[0], c.blobs[1]);
    if (e.status != estimation::SampleStatus::kInvalid) {
      std::printf("%+8.4f %+8.4f %+8.4f | ", c.error_deg[0], c.error_deg[1], c.error_deg[2]);
    } else {
      std::printf("%8s %8s %8s | ", "-", "-", "-");
    }
    if (std::isfinite(c.ideal_error_deg[0])) {
      std::printf("%+8.4f %+8.4f %+8.4f | ", c.ideal_error_deg[0], c.ideal_error_deg[1], c.ideal_error_deg[2]);
    } else {
      std::printf("%8s %8s %8s | ", "-", "-", "-");
    }
    std::printf("%s%s\n", c.raw_blobs_wrong ? c.blob_problem.c_str() : "ok", c.wrong ? "  WRONG (> 0.5 deg)" : "");
    if (e.status == estimation::SampleStatus::kInvalid) std::printf("       INVALID: %s\n", e.reason.c_str());
  }
}

}  // namespace

int run_accuracy_images(const AccuracyImagesOptions& o) {
  const auto rig = simulation::default_virtual_installation();
  estimation::StereoModel calibration;
  std::string calibration_text;
  json::Json calibration_json;
  try {
    if (!o.calib_path.empty()) {
      calibration = estimation::load_calibration(o.calib_path);
      calibration_text = "calibration file " + o.calib_path;
      calibration_json = json::Json{{"source", "file"}, {"path", o.calib_path}};
    } else if (o.true_calibration) {
      calibration = rig.stereo;
      calibration_text = "the rig's TRUE calibration (--true-calibration)";
      calibration_json = json::Json{{"source", "truth"}};
    } else {
      std::printf("calibrating the virtual rig from rendered chessboard and fixture views ...\n");
      std::fflush(stdout);
      calibration::VirtualCalibrationOptions vo;
      vo.seed = o.seed;
      const auto v = calibration::calibrate_virtual_rig(rig, vo);
      calibration = v.estimated;
      char text[400];
      std::snprintf(text, sizeof text,
                    "calibration estimated from %d rendered chessboard views (stereo RMS %.3f px, baseline error "
                    "%+.3f %%) and %d fixture views (residual %.3f mm; hub_T_left off by %.4f deg, %.3f mm)",
                    v.stereo.views_used, v.stereo.rms_stereo_px, v.baseline_error_percent, v.hub.views_used,
                    v.hub.rms_residual_mm, v.hub_rotation_error_deg, v.hub_translation_error_mm);
      calibration_text = text;
      calibration_json = json::Json{{"source", "estimated"},
                                    {"board_views", v.stereo.views_used},
                                    {"rms_stereo_px", v.stereo.rms_stereo_px},
                                    {"baseline_error_percent", v.baseline_error_percent},
                                    {"fixture_views", v.hub.views_used},
                                    {"hub_rms_residual_mm", v.hub.rms_residual_mm},
                                    {"hub_rotation_error_deg", v.hub_rotation_error_deg},
                                    {"hub_translation_error_mm", v.hub_translation_error_mm}};
    }
  } catch (const std::exception& e) {
    std::cerr << "rsms accuracy: " << e.what() << "\n";
    return kExitFailure;
  }

  std::vector<std::pair<estimation::Pattern, simulation::ImageCampaignResult>> runs;
  for (estimation::Pattern p : o.patterns) {
    simulation::ImageCampaignOptions io;
    io.pattern = p;
    io.sun = o.sun;
    io.seed = o.seed;
    const auto dims = estimation::pattern_dimensions(p);
    std::printf("\nTable 3 on rendered images: pattern %c (L1 %.0f mm, disks %.0f mm), sun %s, seed %llu;\n%s\n",
                estimation::pattern_letter(p), dims.L1_mm, dims.L2_mm,
                std::string(simulation::sun_position_name(o.sun)).c_str(), static_cast<unsigned long long>(o.seed),
                calibration_text.c_str());
    std::printf(
        "error = estimate - imposed pose; ideal = the same blobs with their true labels, linear\n"
        "triangulation, SVD fit\n\n");
    std::fflush(stdout);
    try {
      runs.emplace_back(p, simulation::run_image_campaign(rig, calibration, io));
    } catch (const std::exception& e) {
      std::cerr << "rsms accuracy: " << e.what() << "\n";
      return kExitFailure;
    }
    if (!o.quiet) print_cases(runs.back().second);
  }

  // The paper's Table 4: max, min and mean error per angle and the cases with wrongly detected blobs.
  std::printf("\nsummary (as the paper's Table 4), deg; outputs not INVALID\n");
  std::printf("%-7s | %8s %8s %8s | %8s %8s %8s | %8s %8s %8s | %5s %7s %5s | %s\n", "pattern", "max lag", "flap",
              "pitch", "min lag", "flap", "pitch", "mean lag", "flap", "pitch", "valid", "recov.", "inval",
              "wrong / blobs wrong before, after recovery");
  for (const auto& [p, run] : runs) {
    const auto& s = run.summary;
    std::printf("%-7c | %8.4f %8.4f %8.4f | %8.4f %8.4f %8.4f | %+8.4f %+8.4f %+8.4f | %5d %7d %5d | %d / %d, %d\n",
                estimation::pattern_letter(p), s.max_abs_error_deg[0], s.max_abs_error_deg[1], s.max_abs_error_deg[2],
                s.min_abs_error_deg[0], s.min_abs_error_deg[1], s.min_abs_error_deg[2], s.mean_error_deg[0],
                s.mean_error_deg[1], s.mean_error_deg[2], s.valid, s.recovered, s.invalid, s.wrong, s.raw_blobs_wrong,
                s.wrong_blobs_after_recovery);
  }
  for (const auto& [p, run] : runs) {
    const auto& s = run.summary;
    std::printf("pattern %c: 0.5 deg mandatory %s, 0.1 deg desired %s; %d INVALID, %d wrong\n",
                estimation::pattern_letter(p),
                simulation::bound_verdict(s.cases, s.invalid, s.max_abs_error_deg, 0.5).c_str(),
                simulation::bound_verdict(s.cases, s.invalid, s.max_abs_error_deg, 0.1).c_str(), s.invalid, s.wrong);
  }

  if (!o.plot_path.empty()) {
    try {
      for (std::size_t r = 0; r < runs.size(); ++r) {
        std::vector<PlottedCase> cases;
        for (const auto& c : runs[r].second.cases) {
          cases.push_back({c.pose.case_number, c.error_deg, c.estimate.status == estimation::SampleStatus::kInvalid,
                           c.estimate.status == estimation::SampleStatus::kRecovered});
        }
        std::string path = o.plot_path;
        if (runs.size() > 1) {  // one file per pattern: name.A.svg, name.B.svg, ...
          const auto dot = path.rfind('.');
          path.insert(dot == std::string::npos ? path.size() : dot,
                      std::string(".") + estimation::pattern_letter(runs[r].first));
        }
        write_error_plot(path,
                         std::string("Table 3 on rendered images, pattern ") +
                             estimation::pattern_letter(runs[r].first) + ", sun " +
                             std::string(simulation::sun_position_name(o.sun)) + ": error per case (deg)",
                         cases);
        std::printf("plot: %s\n", path.c_str());
      }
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
    // One pattern: the centroid mode's layout (cases + summary); several: one such object per pattern.
    auto pattern_json = [&](estimation::Pattern p, const simulation::ImageCampaignResult& run) {
      json::Json cases = json::Json::array();
      for (const auto& c : run.cases) {
        json::Json one = case_fields(c.pose, c.estimate, c.error_deg, angles_or_null(c.ideal_error_deg));
        one["wrong"] = c.wrong;
        one["blobs"] = {c.blobs[0], c.blobs[1]};
        one["flags"] = {int{c.flags[0]}, int{c.flags[1]}};
        one["raw_blobs_wrong"] = c.raw_blobs_wrong;
        one["blob_problem"] = c.blob_problem;
        one["reason"] = c.estimate.reason;
        cases.push_back(std::move(one));
      }
      return json::Json{{"mode", "images"},
                        {"pattern", std::string(1, estimation::pattern_letter(p))},
                        {"sun", std::string(simulation::sun_position_name(o.sun))},
                        {"seed", o.seed},
                        {"calibration", calibration_json},
                        {"cases", std::move(cases)},
                        {"summary", summary_json(run.summary)}};
    };
    json::Json doc;
    if (runs.size() == 1) {
      doc = pattern_json(runs[0].first, runs[0].second);
    } else {
      json::Json patterns = json::Json::array();
      for (const auto& [pattern, run] : runs) patterns.push_back(pattern_json(pattern, run));
      doc = json::Json{{"mode", "images"}, {"patterns", std::move(patterns)}};
    }
    out << json::to_text(doc, 1) << "\n";
  }
  return kExitOk;
}

}  // namespace rsms::cli
