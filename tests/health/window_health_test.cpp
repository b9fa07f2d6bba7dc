#include <gtest/gtest.h>

#include "health/window_health.hpp"
#include "tests/support/requirement_tag.hpp"

using rsms::health::assess_window;
using rsms::health::HealthLevel;

TEST(WindowHealth, LevelsFollowTheLossFraction) {
  RSMS_VERIFIES("LLR-HLT-001");
  EXPECT_EQ(assess_window({0, 0, 0, 0}).level, HealthLevel::kStale);
  EXPECT_EQ(assess_window({35, 35, 0, 0}).level, HealthLevel::kOk);
  EXPECT_TRUE(assess_window({35, 35, 0, 0}).reason.empty());
  EXPECT_EQ(assess_window({1000, 990, 10, 0}).level, HealthLevel::kOk);  // exactly 1 %: not above
  const auto degraded = assess_window({35, 33, 1, 1});
  EXPECT_EQ(degraded.level, HealthLevel::kDegraded);
  EXPECT_EQ(degraded.reason, "5.7 % of 35 samples lost (1 missing, 1 invalid)");
  EXPECT_EQ(assess_window({35, 10, 25, 0}).level, HealthLevel::kFailed);
}

TEST(WindowHealth, InconsistentThresholdsAreRefused) {
  RSMS_VERIFIES("LLR-HLT-001");
  rsms::health::WindowThresholds t;
  t.degraded_loss_fraction = 0.6;
  t.failed_loss_fraction = 0.5;
  EXPECT_THROW(assess_window({35, 35, 0, 0}, t), std::invalid_argument);
}
