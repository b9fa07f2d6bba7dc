// The rigid fit: the paper's SVD method (with the determinant correction), the pseudoinverse method, the
// bearing translation, the residual, subsets, and inputs that determine no rotation.
#include "components/estimation/attitude_solver.hpp"

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "tests/components/estimation/stereo_test_rig.hpp"
#include "tests/support/requirement_tag.hpp"

namespace rsms::estimation {
namespace {

std::vector<Eigen::Vector3d> model_points() {
  const TargetModel t = testing::make_test_target(Pattern::C);
  return {t.p_f0_hub.begin(), t.p_f0_hub.end()};
}

std::vector<Eigen::Vector3d> apply(const Eigen::Matrix3d& R, const Eigen::Vector3d& t,
                                   const std::vector<Eigen::Vector3d>& p) {
  std::vector<Eigen::Vector3d> out;
  for (const auto& x : p) out.push_back(R * x + t);
  return out;
}

double max_angle_error(const BladeAngles& a, const BladeAngles& b) {
  return std::max(
      {std::abs(a.lag_deg - b.lag_deg), std::abs(a.flap_deg - b.flap_deg), std::abs(a.pitch_deg - b.pitch_deg)});
}

TEST(AttitudeSolver, SvdRecoversExactPosesWithBearingTranslation) {
  RSMS_VERIFIES("LLR-EST-010", "LLR-EST-011");
  const auto p_f0 = model_points();
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> t_mm(-3.0, 3.0);
  for (int i = 0; i < 1000; ++i) {
    const BladeAngles truth = testing::random_table1_angles(rng);
    const Eigen::Vector3d t(t_mm(rng), t_mm(rng), t_mm(rng));
    const auto p_f = apply(rotation_from_angles(truth), t, p_f0);
    const AttitudeFit fit = fit_attitude_svd(p_f0, p_f);
    ASSERT_TRUE(fit.valid);
    EXPECT_LT(max_angle_error(fit.angles, truth), 1e-10);
    EXPECT_LT((fit.t_mm - t).norm(), 1e-10);
    EXPECT_LT(fit.rms_residual_mm, 1e-10);
    // The planar target leaves the third singular vector's sign free: without the det(V U^T) term about half
    // of these would come out as reflections.
    EXPECT_NEAR(fit.R.determinant(), 1.0, 1e-12);
  }
}

TEST(AttitudeSolver, DeterminantCorrectionTurnsAReflectionIntoARotation) {
  RSMS_VERIFIES("LLR-EST-010");
  // Non-planar points mirrored through a plane: the unconstrained best orthogonal map is that reflection
  // (det -1); step 5 must return a proper rotation instead.
  const std::vector<Eigen::Vector3d> p_f0{{0, 0, 0}, {10, 0, 0}, {0, 10, 0}, {0, 0, 10}, {5, 5, 5}};
  std::vector<Eigen::Vector3d> mirrored;
  for (const auto& p : p_f0) mirrored.emplace_back(p.x(), p.y(), -p.z());
  const AttitudeFit fit = fit_attitude_svd(p_f0, mirrored);
  ASSERT_TRUE(fit.valid);
  EXPECT_NEAR(fit.R.determinant(), 1.0, 1e-12);
  EXPECT_NEAR((fit.R.transpose() * fit.R - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
  EXPECT_GT(fit.rms_residual_mm, 1.0);  // a rotation cannot explain a mirror image
}

TEST(AttitudeSolver, ResidualIsTheRmsOfTheRigidFit) {
  RSMS_VERIFIES("LLR-EST-011");
  const auto p_f0 = model_points();
  auto p_f = apply(rotation_from_angles({3.0, 5.0, -7.0}), Eigen::Vector3d(1.0, 0.5, -0.2), p_f0);
  p_f[2] += Eigen::Vector3d(0.0, 0.0, 0.8);  // disk D off by 0.8 mm
  const AttitudeFit fit = fit_attitude_svd(p_f0, p_f);
  double sum = 0.0;
  for (std::size_t i = 0; i < p_f0.size(); ++i) sum += (fit.R * p_f0[i] + fit.t_mm - p_f[i]).squaredNorm();
  EXPECT_NEAR(fit.rms_residual_mm, std::sqrt(sum / 8.0), 1e-12);
  EXPECT_GT(fit.rms_residual_mm, 0.1);
  EXPECT_LT(fit.rms_residual_mm, 0.8);
}

TEST(AttitudeSolver, AnySevenOfEightSolveExactly) {
  RSMS_VERIFIES("LLR-EST-010", "HLR-REC-001");
  const auto p_f0 = model_points();
  const BladeAngles truth{-12.0, 16.0, 19.0};
  const auto p_f = apply(rotation_from_angles(truth), Eigen::Vector3d(0.3, -1.0, 2.0), p_f0);
  for (int drop = 0; drop < kDiskCount; ++drop) {
    std::vector<Eigen::Vector3d> a, b;
    for (int i = 0; i < kDiskCount; ++i) {
      if (i == drop) continue;
      a.push_back(p_f0[i]);
      b.push_back(p_f[i]);
    }
    for (const AttitudeFit& fit : {fit_attitude_svd(a, b), fit_attitude_pseudoinverse(a, b)}) {
      ASSERT_TRUE(fit.valid) << "drop " << drop;
      EXPECT_LT(max_angle_error(fit.angles, truth), 1e-9) << "drop " << drop;
    }
  }
}

TEST(AttitudeSolver, PseudoinverseIsExactWithoutNoiseAndNotOrthonormalWithIt) {
  RSMS_VERIFIES("LLR-EST-013");
  const auto p_f0 = model_points();
  std::mt19937_64 rng(2);
  for (int i = 0; i < 200; ++i) {
    const BladeAngles truth = testing::random_table1_angles(rng);
    const AttitudeFit fit = fit_attitude_pseudoinverse(p_f0, apply(rotation_from_angles(truth), {1, 2, 3}, p_f0));
    ASSERT_TRUE(fit.valid);
    EXPECT_LT(max_angle_error(fit.angles, truth), 1e-9);
    EXPECT_LT((fit.t_mm - Eigen::Vector3d(1, 2, 3)).norm(), 1e-9);
  }
  // Also for a non-planar model (full-rank X X^T, no completion needed).
  const std::vector<Eigen::Vector3d> solid{{0, 0, 0}, {10, 0, 0}, {0, 10, 0}, {0, 0, 10}, {5, 5, 5}};
  const BladeAngles truth{4.0, -3.0, 11.0};
  EXPECT_LT(
      max_angle_error(
          fit_attitude_pseudoinverse(solid, apply(rotation_from_angles(truth), Eigen::Vector3d::Zero(), solid)).angles,
          truth),
      1e-9);
  auto noisy = apply(rotation_from_angles(truth), {0, 0, 0}, p_f0);
  std::normal_distribution<double> n(0.0, 0.05);
  for (auto& p : noisy) p += Eigen::Vector3d(n(rng), n(rng), n(rng));
  const AttitudeFit lin = fit_attitude_pseudoinverse(p_f0, noisy);
  EXPECT_GT((lin.R.transpose() * lin.R - Eigen::Matrix3d::Identity()).norm(), 1e-4);
  const AttitudeFit svd = fit_attitude_svd(p_f0, noisy);
  EXPECT_LT((svd.R.transpose() * svd.R - Eigen::Matrix3d::Identity()).norm(), 1e-12);
}

TEST(AttitudeSolver, InputsThatFixNoRotationAreInvalid) {
  RSMS_VERIFIES("LLR-EST-012");
  const std::vector<Eigen::Vector3d> two{{0, 0, 0}, {1, 0, 0}};
  EXPECT_FALSE(fit_attitude_svd(two, two).valid);
  EXPECT_FALSE(fit_attitude_pseudoinverse(two, two).valid);
  const std::vector<Eigen::Vector3d> line{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}};
  EXPECT_FALSE(fit_attitude_svd(line, line).valid);
  EXPECT_FALSE(fit_attitude_pseudoinverse(line, line).valid);
  auto p_f0 = model_points();
  auto p_f = p_f0;
  p_f[4].x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(fit_attitude_svd(p_f0, p_f).valid);
  EXPECT_FALSE(fit_attitude_pseudoinverse(p_f0, p_f).valid);
  p_f.pop_back();
  EXPECT_THROW(fit_attitude_svd(p_f0, p_f), std::invalid_argument);
  EXPECT_THROW(fit_attitude_pseudoinverse(p_f0, p_f), std::invalid_argument);
}

}  // namespace
}  // namespace rsms::estimation
