#pragma once
// The optical target on the blade root: eight disks in two columns of four (paper §3, ARCHITECTURE §1).
// Disk order everywhere (arrays, files, messages): E, A, D, H (left group, row order), F, B, C, G (right
// group, row order); E and F share the first row.
#include <Eigen/Core>

#include <array>
#include <string>

namespace rsms::estimation {

inline constexpr int kDiskCount = 8;
inline constexpr std::array<char, kDiskCount> kDiskLetters{'E', 'A', 'D', 'H', 'F', 'B', 'C', 'G'};

enum class Pattern { A, B, C };

struct TargetModel {
  Pattern pattern = Pattern::C;
  double L1_mm = 15.0;  // column and row pitch
  double L2_mm = 10.0;  // disk diameter
  // Disk centres in the hub frame at zero blade angles (the paper's P_f0), in kDiskLetters order, mm.
  std::array<Eigen::Vector3d, kDiskCount> p_f0_hub{};
};
}  // namespace rsms::estimation
