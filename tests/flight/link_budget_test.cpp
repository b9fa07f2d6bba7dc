// The link budget (flight/link_budget.hpp): frame bytes x 10 bits x trigger rate against the baud rate.
#include "flight/link_budget.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdio>

#include "tests/support/requirement_tag.hpp"

namespace rsms::deployment {
namespace {

TEST(LinkBudget, AFrameOfNBlobsIs8Plus6NPlus5BytesOfTenBitsPerTrigger) {
  RSMS_VERIFIES("LLR-DEP-005");
  EXPECT_DOUBLE_EQ(trigger_rate_hz(300.0, 7), 35.0);
  const LinkLoad paper = camera_link_load(8, 35.0, 115200);
  EXPECT_EQ(paper.frame_bytes, 8u + 6u * 8u + 5u);
  EXPECT_DOUBLE_EQ(paper.needed_bit_rate, 61.0 * 10.0 * 35.0);  // ~21 kbit/s (issue 17)
  EXPECT_TRUE(paper.fits());
  EXPECT_NEAR(paper.load_fraction(), 21350.0 / 115200.0, 1e-12);
  const LinkLoad rsf = camera_link_load(8, 263.0, 115200);
  EXPECT_DOUBLE_EQ(rsf.needed_bit_rate, 160430.0);  // ~160 kbit/s: more than the line carries
  EXPECT_FALSE(rsf.fits());
  EXPECT_TRUE(camera_link_load(8, 263.0, 230400).fits());
  EXPECT_FALSE(paper.fits(0.1));  // a margin asked for is a margin kept: 18.5 % of the line is more than 10 %
  EXPECT_EQ(camera_link_load(0, 35.0, 9600).frame_bytes, 13u);
  EXPECT_EQ(camera_link_load(32, 35.0, 9600).frame_bytes, 205u);
  const LinkLoad trigger = trigger_link_load(263.0, 115200);
  EXPECT_EQ(trigger.frame_bytes, 25u);
  EXPECT_DOUBLE_EQ(trigger.needed_bit_rate, 65750.0);
  EXPECT_TRUE(trigger.fits());
  EXPECT_EQ(describe(rsf), "61-byte frames x 10 bits x 263 Hz = 160430 bit/s");
}

TEST(LinkBudget, WhereTheStandardLinksSaturate) {
  RSMS_VERIFIES("LLR-DEP-005");
  // The table of docs/README.md: the trigger rate at which one frame per trigger fills the line.
  struct Row {
    unsigned baud;
    double blobs8, blobs32, trigger;
  };
  constexpr std::array kRows{Row{115200, 188.9, 56.2, 460.8}, Row{230400, 377.7, 112.4, 921.6},
                             Row{460800, 755.4, 224.8, 1843.2}, Row{921600, 1510.8, 449.6, 3686.4}};
  for (const Row& r : kRows) {
    const double at8 = saturation_rate_hz(61, r.baud);
    const double at32 = saturation_rate_hz(205, r.baud);
    const double at_trigger = saturation_rate_hz(25, r.baud);
    EXPECT_NEAR(at8, r.blobs8, 0.05) << r.baud;
    EXPECT_NEAR(at32, r.blobs32, 0.05) << r.baud;
    EXPECT_NEAR(at_trigger, r.trigger, 0.05) << r.baud;
    // At the saturation rate the line is exactly full; a little faster and it no longer fits.
    EXPECT_NEAR(camera_link_load(8, at8, r.baud).load_fraction(), 1.0, 1e-12);
    EXPECT_FALSE(camera_link_load(32, at32 * 1.001, r.baud).fits());
    std::printf("%7u baud: 8 blobs %7.1f Hz, 32 blobs %6.1f Hz, trigger reports %7.1f Hz\n", r.baud, at8, at32,
                at_trigger);
  }
  EXPECT_EQ(saturation_rate_hz(0, 115200), 0.0);
}

}  // namespace
}  // namespace rsms::deployment
