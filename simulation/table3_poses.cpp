#include "simulation/table3_poses.hpp"

#include <stdexcept>
#include <string>

namespace rsms::simulation {

// Transcribed from the paper's Table 3. The text of the paper prints the table in two columns (Test# 1-5 and
// 21-25 side by side, then 6-20 and 26-40); the rows here are in Test# order.
const std::array<Table3Pose, kTable3CaseCount>& table3_poses() {
  static const std::array<Table3Pose, kTable3CaseCount> poses{{
      {1, 3, 0, 0},     {2, -3, 0, 0},    {3, 0, -2, 0},    {4, 0, 8, 0},     {5, 0, 0, -8},   {6, 0, 0, 21},
      {7, 3, -2, 0},    {8, 3, 8, 0},     {9, -3, 8, 0},    {10, -3, -2, 0},  {11, 3, 0, -8},  {12, 3, 0, 21},
      {13, -3, 0, -8},  {14, -3, 0, 21},  {15, 0, -2, -8},  {16, 0, -2, 21},  {17, 0, 8, -8},  {18, 0, 8, 21},
      {19, -3, -2, -8}, {20, -3, -2, 21}, {21, -3, 8, -8},  {22, -3, 8, 21},  {23, 3, -2, -8}, {24, 3, -2, 21},
      {25, 3, 8, -8},   {26, 3, 8, 21},   {27, 0, -4, -8},  {28, 0, -4, 21},  {29, 0, 12, -8}, {30, 0, 12, 21},
      {31, -6, -4, -8}, {32, -6, -4, 21}, {33, -6, 12, -8}, {34, -6, 12, 21}, {35, 6, -4, -8}, {36, 6, -4, 21},
      {37, 6, 12, -8},  {38, 6, 12, 21},  {39, 0, 12, 0},   {40, 0, -4, 0},
  }};
  return poses;
}

const Table3Pose& table3_pose(int case_number) {
  if (case_number < 1 || case_number > kTable3CaseCount) {
    throw std::out_of_range("Table 3 case " + std::to_string(case_number) + " is not in 1.." +
                            std::to_string(kTable3CaseCount));
  }
  return table3_poses()[static_cast<std::size_t>(case_number - 1)];
}

}  // namespace rsms::simulation
