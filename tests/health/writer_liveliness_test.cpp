// The redundant-writer view of health: a primary/backup pair of BladeState writers, one lost, one back, a
// restarted process, and the severity order used to combine it with the window assessment.
#include "health/writer_liveliness.hpp"

#include <gtest/gtest.h>

#include "tests/support/requirement_tag.hpp"

using rsms::health::HealthLevel;
using rsms::health::WriterLiveliness;

TEST(WriterLiveliness, LosingOneOfTwoWritersIsDegradedAndNamesItLosingBothIsFailed) {
  RSMS_VERIFIES("LLR-HLT-003");
  WriterLiveliness w("BladeState");
  EXPECT_EQ(w.assessment().level, HealthLevel::kOk);  // nothing seen yet: the window reports silence
  ASSERT_TRUE(w.alive("g1", "rsms-estimation-primary"));
  ASSERT_TRUE(w.alive("g2", "rsms-estimation-backup"));
  EXPECT_FALSE(w.alive("g1", "rsms-estimation-primary"));  // no change, no line
  EXPECT_EQ(w.assessment().level, HealthLevel::kOk);
  EXPECT_EQ(w.expected_count(), 2u);

  const auto line = w.lost("g1", "rsms-estimation-primary");
  ASSERT_TRUE(line);
  EXPECT_EQ(*line, "BladeState writer rsms-estimation-primary (g1) lost liveliness; 1 of 2 alive");
  const auto degraded = w.assessment();
  EXPECT_EQ(degraded.level, HealthLevel::kDegraded);
  EXPECT_NE(degraded.reason.find("rsms-estimation-primary"), std::string::npos) << degraded.reason;
  EXPECT_FALSE(w.left("g1", "rsms-estimation-primary"));  // already counted as lost
  EXPECT_EQ(w.losses(), 1u);

  ASSERT_TRUE(w.left("g2", "rsms-estimation-backup"));
  const auto failed = w.assessment();
  EXPECT_EQ(failed.level, HealthLevel::kFailed);
  EXPECT_NE(failed.reason.find("rsms-estimation-backup"), std::string::npos) << failed.reason;
  EXPECT_EQ(w.losses(), 2u);
}

TEST(WriterLiveliness, AWriterBackOrARestartedProcessRestoresOk) {
  RSMS_VERIFIES("LLR-HLT-003");
  WriterLiveliness w("BladeState");
  w.alive("g1", "primary");
  w.alive("g2", "backup");
  w.lost("g1", "primary");
  ASSERT_TRUE(w.alive("g1", "primary"));  // a stalled primary writes again
  EXPECT_EQ(w.assessment().level, HealthLevel::kOk);
  w.lost("g1", "primary");
  ASSERT_TRUE(w.alive("g3", "primary"));  // restarted: a new writer
  EXPECT_EQ(w.assessment().level, HealthLevel::kOk);
  EXPECT_EQ(w.expected_count(), 2u);
  // A writer first heard of by its loss was never alive here: nothing lost.
  EXPECT_FALSE(w.lost("g9", ""));
  EXPECT_EQ(w.losses(), 2u);
  // Without a name the GUID alone labels it.
  EXPECT_EQ(*w.lost("g2", ""), "BladeState writer g2 lost liveliness; 1 of 2 alive");
}

TEST(WriterLiveliness, TheWorseOfTwoAssessmentsWinsAndTiesKeepBothReasons) {
  RSMS_VERIFIES("LLR-HLT-003");
  using rsms::health::Assessment;
  using rsms::health::worse_of;
  const Assessment ok{HealthLevel::kOk, ""}, degraded{HealthLevel::kDegraded, "a"}, stale{HealthLevel::kStale, "s"},
      failed{HealthLevel::kFailed, "f"};
  EXPECT_EQ(worse_of(ok, degraded).reason, "a");
  EXPECT_EQ(worse_of(degraded, stale).level, HealthLevel::kStale);
  EXPECT_EQ(worse_of(failed, stale).level, HealthLevel::kFailed);
  EXPECT_EQ(worse_of(stale, failed).reason, "f");
  EXPECT_EQ(worse_of(degraded, Assessment{HealthLevel::kDegraded, "b"}).reason, "a; b");
  EXPECT_EQ(worse_of(ok, ok).level, HealthLevel::kOk);
}
