#pragma once
// The 40 blade poses of the paper's accuracy tests (Table 3, §5.2.1): every combination of the extreme
// lag, flap and pitch values measured in flight up to 160 kn. Ground-side data for the virtual rig.
#include <array>

namespace rsms::simulation {

struct Table3Pose {
  int case_number = 0;  // the paper's Test# (1..40)
  double lag_deg = 0.0;
  double flap_deg = 0.0;
  double pitch_deg = 0.0;
};

inline constexpr int kTable3CaseCount = 40;

// The poses in the paper's order: element i is Test# i + 1.
const std::array<Table3Pose, kTable3CaseCount>& table3_poses();

// Test# `case_number` (1..40); throws std::out_of_range otherwise.
const Table3Pose& table3_pose(int case_number);

}  // namespace rsms::simulation
