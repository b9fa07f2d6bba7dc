#pragma once
// The stereo calibration file: OpenCV FileStorage YAML with exactly these keys (issue 3, ARCHITECTURE §1):
//   image_width, image_height   int, pixels
//   K_left, K_right             3x3 camera matrix [fx 0 cx; 0 fy cy; 0 0 1], pixels
//   D_left, D_right             1x5 distortion k1 k2 p1 p2 k3 (OpenCV model)
//   left_T_right                4x4 homogeneous, mm: maps right-camera coordinates into the left frame
//   hub_T_left                  4x4 homogeneous, mm: maps left-camera coordinates into the hub frame
// Loading validates every value and throws ConfigError naming the file, key, value and bound; no other
// key is accepted (a misspelt key must not be silently ignored).
#include <string>
#include <string_view>

#include "components/estimation/stereo_model.hpp"

namespace rsms::estimation {

// Validation bounds (stated here because the error messages quote them).
inline constexpr int kMinImageSidePx = 16;
inline constexpr int kMaxImageSidePx = 16384;
inline constexpr double kMaxFocalPx = 1e6;
inline constexpr double kRotationTolerance = 1e-6;        // |det - 1| and max |R^T R - I|
inline constexpr double kHomogeneousRowTolerance = 1e-9;  // last row of a 4x4 must be 0 0 0 1
inline constexpr double kMaxTranslationMm = 10000.0;      // nothing in the rig is 10 m away
inline constexpr double kMinBaselineMm = 1.0;             // below this triangulation is meaningless

StereoModel load_calibration(const std::string& path);
// Validates first (same checks as load, file = path) and throws ConfigError rather than write a bad model.
void save_calibration(const std::string& path, const StereoModel& model);

// The load-time checks on a model built in memory; `source` names it in the ConfigError.
void validate_stereo_model(const StereoModel& model, std::string_view source);

}  // namespace rsms::estimation
