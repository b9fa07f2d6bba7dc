// End to end through the geometry: pose -> cv::projectPoints (with distortion) -> undistort + triangulate
// -> SVD fit. With exact pixels the conventions and the maths must be exact (issue 3, Numbers).
#include <gtest/gtest.h>

#include <random>

#include "components/estimation/attitude_solver.hpp"
#include "components/estimation/triangulator.hpp"
#include "tests/components/estimation/stereo_test_rig.hpp"
#include "tests/support/requirement_tag.hpp"

namespace rsms::estimation {
namespace {

struct Errors {
  double lag = 0.0, flap = 0.0, pitch = 0.0, t = 0.0;
};

Errors run_random_poses(Pattern pattern, TriangulationMethod method, int count, std::uint64_t seed) {
  const StereoModel m = testing::make_test_rig();
  const TargetModel target = testing::make_test_target(pattern);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> t_mm(-2.0, 2.0);
  Errors worst;
  for (int n = 0; n < count; ++n) {
    const BladeAngles truth = testing::random_table1_angles(rng);
    const Eigen::Vector3d t(t_mm(rng), t_mm(rng), t_mm(rng));
    const auto p_f = testing::posed_points(target, rotation_from_angles(truth), t);
    const auto px = testing::project_stereo(m, p_f);
    for (const auto* side : {&px.left, &px.right}) {
      for (const auto& uv : *side) {
        EXPECT_TRUE(uv.x() >= 0 && uv.x() <= 639 && uv.y() >= 0 && uv.y() <= 479) << "disk leaves the image";
      }
    }
    std::array<TriangulatedPoint, kDiskCount> points;
    triangulate_hub(m, px.left, px.right, points, method);
    std::array<Eigen::Vector3d, kDiskCount> p_hub;
    for (std::size_t i = 0; i < points.size(); ++i) {
      EXPECT_TRUE(points[i].valid);
      p_hub[i] = points[i].p_hub;
    }
    const AttitudeFit fit = fit_attitude_svd(target.p_f0_hub, p_hub);
    EXPECT_TRUE(fit.valid);
    worst.lag = std::max(worst.lag, std::abs(fit.angles.lag_deg - truth.lag_deg));
    worst.flap = std::max(worst.flap, std::abs(fit.angles.flap_deg - truth.flap_deg));
    worst.pitch = std::max(worst.pitch, std::abs(fit.angles.pitch_deg - truth.pitch_deg));
    worst.t = std::max(worst.t, (fit.t_mm - t).norm());
  }
  return worst;
}

TEST(GeometryPipeline, ThousandRandomPosesRecoveredExactlyWithoutNoise) {
  RSMS_VERIFIES("LLR-EST-014", "HLR-ACC-001", "HLR-RNG-001");
  const Errors e = run_random_poses(Pattern::C, TriangulationMethod::kLinear, 1000, 2024);
  std::printf("zero noise, 1000 random poses, pattern C: max |error| lag %.3g, flap %.3g, pitch %.3g deg; t %.3g mm\n",
              e.lag, e.flap, e.pitch, e.t);
  EXPECT_LT(e.lag, 1e-6);
  EXPECT_LT(e.flap, 1e-6);
  EXPECT_LT(e.pitch, 1e-6);
  EXPECT_LT(e.t, 1e-6);
}

TEST(GeometryPipeline, ExactForEveryPatternAndWithRefinement) {
  RSMS_VERIFIES("LLR-EST-014", "LLR-EST-008");
  for (const Pattern p : {Pattern::A, Pattern::B}) {
    const Errors e = run_random_poses(p, TriangulationMethod::kLinear, 200, 99);
    EXPECT_LT(std::max({e.lag, e.flap, e.pitch}), 1e-6) << pattern_letter(p);
  }
  const Errors r = run_random_poses(Pattern::C, TriangulationMethod::kRefined, 200, 5);
  EXPECT_LT(std::max({r.lag, r.flap, r.pitch}), 1e-6);
}

}  // namespace
}  // namespace rsms::estimation
