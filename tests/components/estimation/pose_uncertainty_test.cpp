// The reported 1-sigma per angle against the scatter of a Monte Carlo run (issue 3, Numbers: within 20 %).
#include "components/estimation/pose_uncertainty.hpp"

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "tests/components/estimation/stereo_test_rig.hpp"
#include "tests/support/requirement_tag.hpp"

namespace rsms::estimation {
namespace {

struct Sample {
  AttitudeFit fit;
  PoseUncertainty uncertainty;
};

Sample estimate(const StereoModel& m, const TargetModel& target, const testing::StereoPixels& px, double sigma_px,
                std::span<const int> disks) {
  std::vector<Eigen::Vector2d> l, r;
  std::vector<Eigen::Vector3d> p_f0;
  for (int i : disks) {
    l.push_back(px.left[static_cast<std::size_t>(i)]);
    r.push_back(px.right[static_cast<std::size_t>(i)]);
    p_f0.push_back(target.p_f0_hub[static_cast<std::size_t>(i)]);
  }
  std::vector<TriangulatedPoint> points(l.size());
  triangulate_hub(m, l, r, points);
  std::vector<Eigen::Vector3d> p_hub;
  for (const auto& p : points) p_hub.push_back(p.p_hub);
  Sample s;
  s.fit = fit_attitude_svd(p_f0, p_hub);
  s.uncertainty = propagate_pose_uncertainty(s.fit, p_f0, points, sigma_px);
  return s;
}

struct Comparison {
  Eigen::Vector3d monte_carlo_std;
  Eigen::Vector3d reported_sigma;  // median over the draws of what each sample reports
};

Comparison monte_carlo(const BladeAngles& truth, double sigma_px, std::span<const int> disks, int draws,
                       std::uint64_t seed) {
  const StereoModel m = testing::make_test_rig();
  const TargetModel target = testing::make_test_target(Pattern::C);
  const auto exact =
      testing::project_stereo(m, testing::posed_points(target, rotation_from_angles(truth), {0.5, -0.3, 1.0}));
  std::mt19937_64 rng(seed);
  std::vector<Eigen::Vector3d> angles, sigmas;
  for (int d = 0; d < draws; ++d) {
    auto px = exact;
    testing::add_pixel_noise(px, sigma_px, rng);
    const Sample s = estimate(m, target, px, sigma_px, disks);
    EXPECT_TRUE(s.fit.valid && s.uncertainty.valid);
    angles.emplace_back(s.fit.angles.lag_deg, s.fit.angles.flap_deg, s.fit.angles.pitch_deg);
    sigmas.emplace_back(s.uncertainty.sigma.lag_deg, s.uncertainty.sigma.flap_deg, s.uncertainty.sigma.pitch_deg);
  }
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& a : angles) mean += a / draws;
  Eigen::Vector3d var = Eigen::Vector3d::Zero();
  for (const auto& a : angles) var += (a - mean).cwiseAbs2() / (draws - 1);
  Comparison c;
  c.monte_carlo_std = var.cwiseSqrt();
  for (int k = 0; k < 3; ++k) {
    std::vector<double> v;
    for (const auto& s : sigmas) v.push_back(s(k));
    std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
    c.reported_sigma(k) = v[v.size() / 2];
  }
  return c;
}

constexpr std::array<int, 8> kAllDisks{0, 1, 2, 3, 4, 5, 6, 7};

TEST(PoseUncertainty, ReportedSigmaMatchesMonteCarloWithinTwentyPercent) {
  RSMS_VERIFIES("LLR-EST-015", "HLR-QLT-001");
  const BladeAngles poses[] = {{0.0, 0.0, 0.0}, {-13.5, 18.0, 20.0}, {10.3, -6.0, -22.0}, {-5.0, 8.0, 12.0}};
  const double sigma_px = 0.05;
  std::uint64_t seed = 100;
  for (const BladeAngles& pose : poses) {
    const Comparison c = monte_carlo(pose, sigma_px, kAllDisks, 1000, seed++);
    std::printf(
        "pose (%.1f, %.1f, %.1f) deg, %.2f px: sigma reported / Monte Carlo: lag %.4f / %.4f, flap %.4f / %.4f, "
        "pitch %.4f / %.4f deg\n",
        pose.lag_deg, pose.flap_deg, pose.pitch_deg, sigma_px, c.reported_sigma(0), c.monte_carlo_std(0),
        c.reported_sigma(1), c.monte_carlo_std(1), c.reported_sigma(2), c.monte_carlo_std(2));
    for (int k = 0; k < 3; ++k) {
      const double ratio = c.reported_sigma(k) / c.monte_carlo_std(k);
      EXPECT_GT(ratio, 0.8) << "angle " << k;
      EXPECT_LT(ratio, 1.2) << "angle " << k;
    }
  }
}

TEST(PoseUncertainty, HoldsForSevenDisksAndGrowsWhenOneIsDropped) {
  RSMS_VERIFIES("LLR-EST-015");
  const std::array<int, 7> without_H{0, 1, 2, 4, 5, 6, 7};
  const BladeAngles pose{4.0, 10.0, -15.0};
  const Comparison seven = monte_carlo(pose, 0.05, without_H, 1000, 7);
  const Comparison eight = monte_carlo(pose, 0.05, kAllDisks, 200, 8);
  for (int k = 0; k < 3; ++k) {
    const double ratio = seven.reported_sigma(k) / seven.monte_carlo_std(k);
    EXPECT_GT(ratio, 0.8) << "angle " << k;
    EXPECT_LT(ratio, 1.2) << "angle " << k;
    EXPECT_GT(seven.reported_sigma(k), eight.reported_sigma(k)) << "angle " << k;
  }
}

TEST(PoseUncertainty, ScalesWithPixelNoiseAndIsInvalidForTooFewPoints) {
  RSMS_VERIFIES("LLR-EST-015", "LLR-EST-012");
  const StereoModel m = testing::make_test_rig();
  const TargetModel target = testing::make_test_target(Pattern::C);
  const auto px = testing::project_stereo(
      m, testing::posed_points(target, rotation_from_angles({1, 2, 3}), Eigen::Vector3d::Zero()));
  const Sample a = estimate(m, target, px, 0.05, kAllDisks);
  const Sample b = estimate(m, target, px, 0.10, kAllDisks);
  EXPECT_NEAR(b.uncertainty.sigma.pitch_deg, 2.0 * a.uncertainty.sigma.pitch_deg, 1e-12);
  EXPECT_NEAR(b.uncertainty.sigma.lag_deg, 2.0 * a.uncertainty.sigma.lag_deg, 1e-12);
  // Pitch (rotation about the blade axis, seen edge-on from above) is the weak angle of this geometry.
  EXPECT_GT(a.uncertainty.sigma.pitch_deg, a.uncertainty.sigma.lag_deg);
  const std::vector<Eigen::Vector3d> two(2, Eigen::Vector3d::Zero());
  const std::vector<Eigen::Matrix3d> cov(2, Eigen::Matrix3d::Identity());
  EXPECT_FALSE(propagate_pose_uncertainty(Eigen::Matrix3d::Identity(), two, cov).valid);
  const std::vector<Eigen::Matrix3d> cov3(3, Eigen::Matrix3d::Identity());
  EXPECT_THROW(propagate_pose_uncertainty(Eigen::Matrix3d::Identity(), two, cov3), std::invalid_argument);
}

}  // namespace
}  // namespace rsms::estimation
