#pragma once
// The target file: OpenCV FileStorage YAML with exactly these keys (issue 3):
//   pattern   string A, B or C (names the design; L1_mm and L2_mm are the authoritative dimensions)
//   L1_mm     column and row pitch, mm
//   L2_mm     disk diameter, mm
//   p_f0      8x3, disk centres in the hub frame at zero blade angles, mm, rows E, A, D, H, F, B, C, G
// Loading validates every value and throws ConfigError naming the file, key, value and bound.
#include <string>
#include <string_view>

#include "components/estimation/target_model.hpp"

namespace rsms::estimation {

inline constexpr double kMaxPitchMm = 1000.0;            // sanity bound on L1
inline constexpr double kMaxTargetDistanceMm = 10000.0;  // a disk 10 m from the hub is a unit error
// Every pairwise disk distance in p_f0 must match the 2x4 grid of pitch L1 within this (mm): tight enough
// to catch a swapped row or a wrong pattern, loose enough for a measured (not nominal) target.
inline constexpr double kTargetGeometryToleranceMm = 0.2;

TargetModel load_target(const std::string& path);
// Validates first (same checks as load) and throws ConfigError rather than write a bad target.
void save_target(const std::string& path, const TargetModel& target);

// The load-time checks on a target built in memory; `source` names it in the ConfigError.
void validate_target_model(const TargetModel& target, std::string_view source);

}  // namespace rsms::estimation
