// Target model: pattern dimensions, letters and the zero-angle disk positions from the installation.
#include "components/estimation/target_model.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>
#include <string>

#include "tests/support/requirement_tag.hpp"

namespace rsms::estimation {
namespace {

TEST(TargetModel, PatternDimensionsAreThePapers) {
  RSMS_VERIFIES("LLR-EST-001");
  EXPECT_DOUBLE_EQ(pattern_dimensions(Pattern::A).L1_mm, 25.0);
  EXPECT_DOUBLE_EQ(pattern_dimensions(Pattern::A).L2_mm, 12.0);
  EXPECT_DOUBLE_EQ(pattern_dimensions(Pattern::B).L1_mm, 20.0);
  EXPECT_DOUBLE_EQ(pattern_dimensions(Pattern::B).L2_mm, 12.0);
  EXPECT_DOUBLE_EQ(pattern_dimensions(Pattern::C).L1_mm, 15.0);
  EXPECT_DOUBLE_EQ(pattern_dimensions(Pattern::C).L2_mm, 10.0);
}

TEST(TargetModel, ParsesPatternLettersAndRejectsOthers) {
  RSMS_VERIFIES("LLR-EST-001");
  EXPECT_EQ(parse_pattern("A"), Pattern::A);
  EXPECT_EQ(parse_pattern("B"), Pattern::B);
  EXPECT_EQ(parse_pattern("C"), Pattern::C);
  for (const char* bad : {"", "c", "D", "AB", " C"}) {
    EXPECT_THROW(parse_pattern(bad), std::invalid_argument) << "'" << bad << "'";
  }
  try {
    parse_pattern("Q");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "unknown target pattern 'Q' (expected A, B or C)");
  }
  EXPECT_EQ(pattern_letter(Pattern::B), 'B');
}

TEST(TargetModel, DiskLettersIndexInFixedOrder) {
  RSMS_VERIFIES("LLR-EST-001");
  const char letters[] = {'E', 'A', 'D', 'H', 'F', 'B', 'C', 'G'};
  for (int i = 0; i < kDiskCount; ++i) EXPECT_EQ(disk_index(letters[i]), i);
  EXPECT_FALSE(disk_index('Z').has_value());
  EXPECT_FALSE(disk_index('e').has_value());
}

TEST(TargetModel, DisksSitOnTheTwoByFourGridOfThePlacement) {
  RSMS_VERIFIES("LLR-EST-001");
  TargetPlacement placement;
  placement.center_hub = Eigen::Vector3d(140.0, 5.0, -45.0);
  placement.row_dir_hub = -Eigen::Vector3d::UnitX();
  placement.col_dir_hub = Eigen::Vector3d::UnitY();
  const TargetModel t = make_target_model(Pattern::A, placement);
  EXPECT_EQ(t.pattern, Pattern::A);
  EXPECT_DOUBLE_EQ(t.L1_mm, 25.0);
  EXPECT_DOUBLE_EQ(t.L2_mm, 12.0);
  // E: row 0, E column -> centre - 1.5 L1 row - 0.5 L1 col; G: row 3, F column.
  EXPECT_TRUE(t.p_f0_hub[0].isApprox(Eigen::Vector3d(140.0 + 37.5, 5.0 - 12.5, -45.0)));
  EXPECT_TRUE(t.p_f0_hub[7].isApprox(Eigen::Vector3d(140.0 - 37.5, 5.0 + 12.5, -45.0)));
  // E and F share the first row, one pitch apart along col_dir.
  EXPECT_TRUE((t.p_f0_hub[4] - t.p_f0_hub[0]).isApprox(25.0 * placement.col_dir_hub));
  // E -> A -> D -> H advance along row_dir by L1.
  for (int r = 1; r < 4; ++r) {
    EXPECT_TRUE((t.p_f0_hub[r] - t.p_f0_hub[r - 1]).isApprox(25.0 * placement.row_dir_hub));
    EXPECT_TRUE((t.p_f0_hub[4 + r] - t.p_f0_hub[3 + r]).isApprox(25.0 * placement.row_dir_hub));
  }
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : t.p_f0_hub) mean += p / 8.0;
  EXPECT_TRUE(mean.isApprox(placement.center_hub));
  for (int i = 0; i < kDiskCount; ++i) {
    for (int j = 0; j < kDiskCount; ++j) {
      EXPECT_NEAR((t.p_f0_hub[i] - t.p_f0_hub[j]).norm(), nominal_disk_distance_mm(i, j, 25.0), 1e-12);
    }
  }
}

TEST(TargetModel, RejectsDirectionsThatAreNotOrthonormal) {
  RSMS_VERIFIES("LLR-EST-001");
  TargetPlacement p;
  p.row_dir_hub = Eigen::Vector3d(2.0, 0.0, 0.0);
  EXPECT_THROW(make_target_model(Pattern::C, p), std::invalid_argument);
  p.row_dir_hub = Eigen::Vector3d(1.0, 1.0, 0.0).normalized();
  EXPECT_THROW(make_target_model(Pattern::C, p), std::invalid_argument);
  p.row_dir_hub = Eigen::Vector3d::UnitX();
  p.center_hub.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(make_target_model(Pattern::C, p), std::invalid_argument);
}

// MC/DC (certification/docs/README.md): each operand of the placement checks acts alone.
TEST(TargetModel, EachPlacementValueAloneNonFiniteOrNotUnitIsRefused) {
  RSMS_VERIFIES("LLR-EST-001");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto refused = [](const TargetPlacement& p) {
    try {
      (void)make_target_model(Pattern::C, p);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("(nothing thrown)");
  };
  TargetPlacement good;
  good.center_hub = Eigen::Vector3d(140.0, 5.0, -45.0);
  good.row_dir_hub = -Eigen::Vector3d::UnitX();
  good.col_dir_hub = Eigen::Vector3d::UnitY();
  EXPECT_EQ(refused(good), "(nothing thrown)");
  TargetPlacement p = good;
  p.row_dir_hub.y() = nan;  // the centre and the column finite
  EXPECT_EQ(refused(p), "make_target_model: placement has a non-finite value");
  p = good;
  p.col_dir_hub.z() = nan;  // the centre and the row finite
  EXPECT_EQ(refused(p), "make_target_model: placement has a non-finite value");
  p = good;
  p.col_dir_hub = Eigen::Vector3d(0.0, 1.5, 0.0);  // the row a unit vector, the column not
  EXPECT_EQ(refused(p), "make_target_model: row_dir_hub and col_dir_hub must be unit vectors");
}

}  // namespace
}  // namespace rsms::estimation
