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

TEST(WindowHealth, ALevelIsLeftOnlyBelowTheHysteresisBand) {
  RSMS_VERIFIES("LLR-HLT-004");
  using rsms::health::level_with_hysteresis;
  // Thresholds 1 % and 50 %, hysteresis 0.5: DEGRADED is left at 0.5 %, FAILED at 25 %.
  EXPECT_EQ(level_with_hysteresis(0.008, 0.01, 0.5, 0.5, HealthLevel::kOk), HealthLevel::kOk);
  EXPECT_EQ(level_with_hysteresis(0.011, 0.01, 0.5, 0.5, HealthLevel::kOk), HealthLevel::kDegraded);
  EXPECT_EQ(level_with_hysteresis(0.008, 0.01, 0.5, 0.5, HealthLevel::kDegraded), HealthLevel::kDegraded);
  EXPECT_EQ(level_with_hysteresis(0.005, 0.01, 0.5, 0.5, HealthLevel::kDegraded), HealthLevel::kOk);
  EXPECT_EQ(level_with_hysteresis(0.3, 0.01, 0.5, 0.5, HealthLevel::kFailed), HealthLevel::kFailed);
  EXPECT_EQ(level_with_hysteresis(0.2, 0.01, 0.5, 0.5, HealthLevel::kFailed), HealthLevel::kDegraded);
  EXPECT_EQ(level_with_hysteresis(0.004, 0.01, 0.5, 0.5, HealthLevel::kFailed), HealthLevel::kOk);
  EXPECT_EQ(level_with_hysteresis(0.6, 0.01, 0.5, 0.5, HealthLevel::kOk), HealthLevel::kFailed);
  // STALE carries no level: judged as from OK.
  EXPECT_EQ(level_with_hysteresis(0.008, 0.01, 0.5, 0.5, HealthLevel::kStale), HealthLevel::kOk);
  // Without hysteresis the thresholds alone decide.
  EXPECT_EQ(level_with_hysteresis(0.008, 0.01, 0.5, 0.0, HealthLevel::kDegraded), HealthLevel::kOk);
}

TEST(WindowHealth, AWindowHeldByHysteresisSaysSoAndABadHysteresisIsRefused) {
  RSMS_VERIFIES("LLR-HLT-004");
  rsms::health::WindowThresholds t;
  t.hysteresis_fraction = 0.5;
  // 1 of 125 lost (0.8 %): below the 1 % threshold, above the 0.5 % band.
  const auto held = assess_window({125, 124, 1, 0}, t, HealthLevel::kDegraded);
  EXPECT_EQ(held.level, HealthLevel::kDegraded);
  EXPECT_EQ(held.reason, "0.8 % of 125 samples lost (1 missing, 0 invalid); held DEGRADED until 0.50 % or less");
  EXPECT_EQ(assess_window({125, 124, 1, 0}, t, HealthLevel::kOk).level, HealthLevel::kOk);
  EXPECT_EQ(assess_window({200, 200, 0, 0}, t, HealthLevel::kDegraded).level, HealthLevel::kOk);
  t.hysteresis_fraction = 1.0;
  EXPECT_THROW(assess_window({35, 35, 0, 0}, t), std::invalid_argument);
  t.hysteresis_fraction = -0.1;
  EXPECT_THROW(assess_window({35, 35, 0, 0}, t), std::invalid_argument);
}
