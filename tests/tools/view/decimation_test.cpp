// The live view's decimation rule (tools/view/decimation.hpp), on hand-made samples.
#include "tools/view/decimation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "tests/support/requirement_tag.hpp"

namespace {

namespace ss = rsms::sample_status;
using rsms::view::decimate;
using rsms::view::ViewPoint;
using rsms::view::ViewSample;

constexpr std::int64_t kBucket = 20'000'000;  // 20 ms

ViewSample at(std::int64_t t_ms, double flap, ss::SampleStatus status = ss::VALID) {
  ViewSample s;
  s.trigger_time_ns = t_ms * 1'000'000;
  s.azimuth_deg = static_cast<double>(t_ms);
  s.lag_deg = -flap;
  s.flap_deg = flap;
  s.pitch_deg = 2 * flap;
  s.status = status;
  return s;
}

std::uint32_t represented(const std::vector<ViewPoint>& points) {
  std::uint32_t n = 0;
  for (const auto& p : points) n += p.represents;
  return n;
}

TEST(ViewDecimation, ASparseStreamPassesThroughUnchanged) {
  RSMS_VERIFIES("LLR-VIEW-001");
  // 35 Hz: one sample per 28.6 ms, never more than one per 20 ms bucket.
  std::vector<ViewSample> samples;
  for (int i = 0; i < 20; ++i) samples.push_back(at(i * 286 / 10, i * 0.5));
  const auto points = decimate(samples, kBucket);
  ASSERT_EQ(points.size(), samples.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    EXPECT_EQ(points[i].sample.trigger_time_ns, samples[i].trigger_time_ns);
    EXPECT_EQ(points[i].sample.flap_deg, samples[i].flap_deg);
    EXPECT_EQ(points[i].represents, 1u);
  }
  // Two samples in one bucket still pass through.
  const std::vector<ViewSample> two{at(1, 1.0), at(2, 3.0)};
  ASSERT_EQ(decimate(two, kBucket).size(), 2u);
}

TEST(ViewDecimation, ADenseBucketBecomesItsMinimumAndMaximumPerAngle) {
  RSMS_VERIFIES("LLR-VIEW-001");
  // 5 samples in bucket [0, 20) ms, 5 in [20, 40): the top rate's density.
  const std::vector<ViewSample> samples{at(0, 1.0),  at(4, 5.0),  at(8, -2.0), at(12, 3.0), at(16, 0.0),
                                        at(20, 7.0), at(24, 6.0), at(28, 9.0), at(32, 8.0), at(36, 6.5)};
  const auto points = decimate(samples, kBucket);
  ASSERT_EQ(points.size(), 4u);
  // The first point of a bucket at its first sample's time with each angle's minimum, the second at its last
  // sample's time with each maximum: lag = -flap, so lag's minimum comes from flap's maximum.
  EXPECT_EQ(points[0].sample.trigger_time_ns, 0);
  EXPECT_EQ(points[0].sample.flap_deg, -2.0);
  EXPECT_EQ(points[0].sample.lag_deg, -5.0);
  EXPECT_EQ(points[0].sample.pitch_deg, -4.0);
  EXPECT_EQ(points[1].sample.trigger_time_ns, 16'000'000);
  EXPECT_EQ(points[1].sample.flap_deg, 5.0);
  EXPECT_EQ(points[1].sample.lag_deg, 2.0);
  EXPECT_EQ(points[1].sample.pitch_deg, 10.0);
  EXPECT_EQ(points[2].sample.flap_deg, 6.0);
  EXPECT_EQ(points[3].sample.flap_deg, 9.0);
  EXPECT_EQ(points[3].sample.trigger_time_ns, 36'000'000);
  EXPECT_EQ(represented(points), samples.size());
  for (std::size_t i = 1; i < points.size(); ++i) {
    EXPECT_LT(points[i - 1].sample.trigger_time_ns, points[i].sample.trigger_time_ns);
  }
}

TEST(ViewDecimation, TheTopRateIsBoundedToThreePointsPerBucket) {
  RSMS_VERIFIES("LLR-VIEW-001");
  // 263 Hz for 10 s with some unusable samples: at most 3 points per 20 ms, so at most 1500 for 10 s.
  std::vector<ViewSample> samples;
  for (int i = 0; i < 2630; ++i) {
    ViewSample s = at(0, std::sin(i * 0.1), i % 97 == 0 ? ss::MISSING : (i % 13 == 0 ? ss::RECOVERED : ss::VALID));
    s.trigger_time_ns = static_cast<std::int64_t>(i) * 1'000'000'000 / 263;
    samples.push_back(s);
  }
  const auto points = decimate(samples, kBucket);
  EXPECT_LE(points.size(), 1500u);
  EXPECT_GE(points.size(), 1000u);  // two per bucket at least
  EXPECT_EQ(represented(points), samples.size());
}

TEST(ViewDecimation, UnusableSamplesAreGapsNeverValuesAndMarksSurvive) {
  RSMS_VERIFIES("LLR-VIEW-002");
  // Sparse: an INVALID and a MISSING sample pass as gaps (NaN angles), with their status.
  const std::vector<ViewSample> sparse{at(0, 1.0), at(30, 99.0, ss::INVALID), at(60, 2.0, ss::RECOVERED),
                                       at(90, 98.0, ss::MISSING), at(120, 3.0, ss::DEGRADED)};
  const auto p = decimate(sparse, kBucket);
  ASSERT_EQ(p.size(), 5u);
  EXPECT_TRUE(std::isnan(p[1].sample.flap_deg) && std::isnan(p[1].sample.lag_deg) && std::isnan(p[1].sample.pitch_deg));
  EXPECT_EQ(p[1].sample.status, ss::INVALID);
  EXPECT_TRUE(std::isnan(p[3].sample.flap_deg));
  EXPECT_EQ(p[3].sample.status, ss::MISSING);
  EXPECT_EQ(p[2].sample.status, ss::RECOVERED);
  EXPECT_EQ(p[2].sample.flap_deg, 2.0);
  EXPECT_EQ(p[4].sample.status, ss::DEGRADED);

  // Dense: one bucket with a RECOVERED, a DEGRADED and two unusable samples among valid ones. The unusable ones
  // give one gap (their 99 deg never reaches a value), the usable ones carry the worst mark, DEGRADED.
  const std::vector<ViewSample> dense{at(0, 1.0),
                                      at(3, 2.0, ss::RECOVERED),
                                      at(6, 99.0, ss::INVALID),
                                      at(9, 4.0, ss::DEGRADED),
                                      at(12, 98.0, ss::MISSING),
                                      at(15, 0.5)};
  const auto d = decimate(dense, kBucket);
  ASSERT_EQ(d.size(), 3u);
  EXPECT_EQ(d[0].sample.trigger_time_ns, 0);
  EXPECT_EQ(d[0].sample.flap_deg, 0.5);
  EXPECT_EQ(d[0].sample.status, ss::DEGRADED);
  EXPECT_EQ(d[1].sample.trigger_time_ns, 6'000'000);  // the gap at the first unusable sample
  EXPECT_TRUE(std::isnan(d[1].sample.flap_deg));
  EXPECT_EQ(d[1].sample.status, ss::INVALID);
  EXPECT_EQ(d[1].represents, 2u);
  EXPECT_EQ(d[2].sample.flap_deg, 4.0);
  EXPECT_EQ(d[2].sample.status, ss::DEGRADED);
  for (const auto& point : d) EXPECT_FALSE(point.sample.flap_deg > 90.0);
  EXPECT_EQ(represented(d), dense.size());

  // A bucket of unusable samples only: one gap, no value.
  const std::vector<ViewSample> lost{at(0, 5.0, ss::MISSING), at(5, 5.0, ss::MISSING), at(10, 5.0, ss::MISSING)};
  const auto l = decimate(lost, kBucket);
  ASSERT_EQ(l.size(), 1u);
  EXPECT_TRUE(std::isnan(l[0].sample.flap_deg));
  EXPECT_EQ(l[0].represents, 3u);
}

TEST(ViewDecimation, BucketsAreAlignedToTimeAndTheWidthMustBePositive) {
  RSMS_VERIFIES("LLR-VIEW-001");
  // Buckets are [m W, (m + 1) W): 19 ms and 20 ms fall in different buckets, so 3 samples around the edge
  // stay 3 points (2 + 1), not one decimated bucket.
  const std::vector<ViewSample> edge{at(18, 1.0), at(19, 2.0), at(20, 3.0)};
  EXPECT_EQ(decimate(edge, kBucket).size(), 3u);
  const std::vector<ViewSample> negative{at(-3, 1.0), at(-2, 2.0), at(-1, 3.0), at(0, 4.0)};
  EXPECT_EQ(decimate(negative, kBucket).size(), 3u);  // [-20, 0) decimated to 2, [0, 20) one
  EXPECT_THROW(decimate(edge, 0), std::invalid_argument);
  EXPECT_TRUE(decimate({}, kBucket).empty());
}

}  // namespace
