#pragma once
// The options of `rsms accuracy --mode images` (parsed in cmd_accuracy.cpp, run in cmd_accuracy_images.cpp).
#include <cstdint>
#include <string>
#include <vector>

#include "components/estimation/target_model.hpp"
#include "simulation/image_renderer.hpp"
#include "tools/rsms/command_line.hpp"

namespace rsms::cli {

struct AccuracyImagesOptions {
  std::vector<estimation::Pattern> patterns;  // one run each, one calibration for all
  simulation::SunPosition sun = simulation::SunPosition::kNone;
  std::uint64_t seed = 1;
  std::string calib_path;         // use this calibration file instead of calibrating the virtual rig
  bool true_calibration = false;  // use the rig's true model (for comparison only)
  std::string json_path;
  std::string plot_path;  // .svg or .png
  bool quiet = false;     // no table per case
};

int run_accuracy_images(const AccuracyImagesOptions& options);

}  // namespace rsms::cli
