// The accuracy verdict of rsms accuracy (issue 20 item 4): "met" only on every case.
#include <gtest/gtest.h>

#include <array>
#include <limits>

#include "simulation/accuracy_campaign.hpp"
#include "tests/support/requirement_tag.hpp"

namespace rsms::simulation {
namespace {

TEST(AccuracyVerdict, MetOnlyWhenEveryCaseIsUsableAndWithinTheBound) {
  RSMS_VERIFIES("LLR-CLI-030");
  const std::array<double, 3> small{0.01, 0.02, 0.03};
  EXPECT_EQ(bound_verdict(40, 0, small, 0.1), "met");
  EXPECT_EQ(bound_verdict(40, 0, {0.01, 0.1, 0.03}, 0.1), "met");  // the bound itself is within it
  // The outputs there are were good: with one case INVALID the bound is still not shown for every pose.
  EXPECT_EQ(bound_verdict(40, 1, small, 0.1), "NOT met: 1 of 40 cases INVALID");
  EXPECT_EQ(bound_verdict(40, 0, {0.01, 0.132, 0.03}, 0.1), "NOT met: max |error| 0.132 deg > 0.1");
  EXPECT_EQ(bound_verdict(40, 0, {0.01, 0.02, 0.6}, 0.5), "NOT met: max |error| 0.600 deg > 0.5");
  EXPECT_EQ(bound_verdict(0, 0, {0.0, 0.0, 0.0}, 0.5), "NOT met: no case");
  EXPECT_EQ(bound_verdict(40, 0, {0.01, std::numeric_limits<double>::quiet_NaN(), 0.0}, 0.5).rfind("NOT met", 0), 0u);
}

}  // namespace
}  // namespace rsms::simulation
