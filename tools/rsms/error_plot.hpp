#pragma once
// Per-case error plot of an accuracy campaign, like the paper's Figure 14: lag, flap and pitch error (deg)
// against the Table 3 case number, one panel per angle, with the 0.1 deg (desired) and 0.5 deg (mandatory)
// bounds; RECOVERED cases ringed, INVALID cases marked on the axis. SVG (text, for reports) or PNG (OpenCV).
#include <array>
#include <string>
#include <vector>

namespace rsms::cli {

struct PlottedCase {
  int case_number = 0;
  std::array<double, 3> error_deg{};  // lag, flap, pitch
  bool invalid = false;
  bool recovered = false;
};

// The format follows the extension of `path` (.svg or .png). Throws std::runtime_error naming the file when
// the extension is neither or the file cannot be written.
void write_error_plot(const std::string& path, const std::string& title, const std::vector<PlottedCase>& cases);

}  // namespace rsms::cli
