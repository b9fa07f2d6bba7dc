#include "components/estimation/target_model.hpp"

#include <cmath>
#include <stdexcept>

namespace rsms::estimation {

PatternDimensions pattern_dimensions(Pattern pattern) {
  switch (pattern) {
    case Pattern::A:
      return {25.0, 12.0};
    case Pattern::B:
      return {20.0, 12.0};
    case Pattern::C:
      return {15.0, 10.0};
  }
  throw std::invalid_argument("pattern_dimensions: not a pattern");
}

Pattern parse_pattern(std::string_view text) {
  if (text == "A") return Pattern::A;
  if (text == "B") return Pattern::B;
  if (text == "C") return Pattern::C;
  throw std::invalid_argument("unknown target pattern '" + std::string(text) + "' (expected A, B or C)");
}

char pattern_letter(Pattern pattern) {
  switch (pattern) {
    case Pattern::A:
      return 'A';
    case Pattern::B:
      return 'B';
    case Pattern::C:
      return 'C';
  }
  throw std::invalid_argument("pattern_letter: not a pattern");
}

std::optional<int> disk_index(char letter) {
  for (int i = 0; i < kDiskCount; ++i) {
    if (kDiskLetters[static_cast<std::size_t>(i)] == letter) return i;
  }
  return std::nullopt;
}

TargetModel make_target_model(Pattern pattern, const TargetPlacement& placement) {
  constexpr double kTol = 1e-9;
  const Eigen::Vector3d& row = placement.row_dir_hub;
  const Eigen::Vector3d& col = placement.col_dir_hub;
  if (!placement.center_hub.allFinite() || !row.allFinite() || !col.allFinite()) {
    throw std::invalid_argument("make_target_model: placement has a non-finite value");
  }
  if (std::abs(row.norm() - 1.0) > kTol || std::abs(col.norm() - 1.0) > kTol) {
    throw std::invalid_argument("make_target_model: row_dir_hub and col_dir_hub must be unit vectors");
  }
  if (std::abs(row.dot(col)) > kTol) {
    throw std::invalid_argument("make_target_model: row_dir_hub and col_dir_hub must be orthogonal");
  }
  const PatternDimensions dims = pattern_dimensions(pattern);
  TargetModel model;
  model.pattern = pattern;
  model.L1_mm = dims.L1_mm;
  model.L2_mm = dims.L2_mm;
  for (int i = 0; i < kDiskCount; ++i) {
    const double r = static_cast<double>(i % kRowsPerColumn);
    const double c = static_cast<double>(i / kRowsPerColumn);
    model.p_f0_hub[static_cast<std::size_t>(i)] =
        placement.center_hub + (r - 1.5) * dims.L1_mm * row + (c - 0.5) * dims.L1_mm * col;
  }
  return model;
}

double nominal_disk_distance_mm(int i, int j, double L1_mm) {
  const double dr = static_cast<double>(i % kRowsPerColumn - j % kRowsPerColumn);
  const double dc = static_cast<double>(i / kRowsPerColumn - j / kRowsPerColumn);
  return L1_mm * std::sqrt(dr * dr + dc * dc);
}

}  // namespace rsms::estimation
