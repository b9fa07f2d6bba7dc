#pragma once
// The optical target on the blade root: eight disks in two columns of four (paper §3, ARCHITECTURE §1).
// Disk order everywhere (arrays, files, messages): E, A, D, H (left group, row order), F, B, C, G (right
// group, row order); E and F share the first row.
#include <Eigen/Core>

#include <array>
#include <optional>
#include <string>
#include <string_view>

namespace rsms::estimation {

inline constexpr int kDiskCount = 8;
inline constexpr std::array<char, kDiskCount> kDiskLetters{'E', 'A', 'D', 'H', 'F', 'B', 'C', 'G'};
// Disks per column; index i in kDiskLetters is column i / 4 (0: E column, 1: F column), row i % 4.
inline constexpr int kRowsPerColumn = 4;

enum class Pattern { A, B, C };

struct TargetModel {
  Pattern pattern = Pattern::C;
  double L1_mm = 15.0;  // column and row pitch
  double L2_mm = 10.0;  // disk diameter
  // Disk centres in the hub frame at zero blade angles (the paper's P_f0), in kDiskLetters order, mm.
  std::array<Eigen::Vector3d, kDiskCount> p_f0_hub{};
};

// Nominal dimensions of each pattern (paper §5.2.2): A 25/12, B 20/12, C 15/10 mm (pitch L1 / diameter L2).
struct PatternDimensions {
  double L1_mm;
  double L2_mm;
};
PatternDimensions pattern_dimensions(Pattern pattern);

// "A", "B" or "C" (exactly one capital letter); anything else throws std::invalid_argument naming the text.
Pattern parse_pattern(std::string_view text);
char pattern_letter(Pattern pattern);

// Index of a disk letter in kDiskLetters order, or nothing for a letter that names no disk.
std::optional<int> disk_index(char letter);

// Where the target sits on the blade at zero angles, in the hub frame (mm). Both directions are unit
// vectors and orthogonal: row_dir_hub is the direction in which E -> A -> D -> H (and F -> B -> C -> G)
// advance; col_dir_hub points from the E column to the F column.
struct TargetPlacement {
  Eigen::Vector3d center_hub = Eigen::Vector3d::Zero();
  Eigen::Vector3d row_dir_hub = Eigen::Vector3d::UnitX();
  Eigen::Vector3d col_dir_hub = Eigen::Vector3d::UnitY();
};

// The zero-angle disk centres of a nominal pattern: disk (row r, column c) at
//   center + (r - 1.5) * L1 * row_dir + (c - 0.5) * L1 * col_dir     (c = 0: E column, c = 1: F column).
// Throws std::invalid_argument when the directions are not unit (1e-9) or not orthogonal (1e-9).
TargetModel make_target_model(Pattern pattern, const TargetPlacement& placement);

// Nominal distance between the centres of disks i and j (kDiskLetters order) for pitch L1, mm. Used to
// check measured target geometry.
double nominal_disk_distance_mm(int i, int j, double L1_mm);

}  // namespace rsms::estimation
