// Geometry core against its OpenCV/Eigen peers, per stereo sample of 8 disks (issue 3 Numbers,
// LLR-EST-019): undistort + triangulate (ours vs cv::undistortPoints + cv::triangulatePoints), the rigid fit
// (paper's SVD vs Eigen::umeyama vs the pseudoinverse method), sigma propagation, the geometry part of one
// sample end to end, and the per-revolution harmonics. Run: build-*/bench/rsms_geometry_bench
//   --benchmark_repetitions=5 --benchmark_report_aggregates_only=true   (medians are what we report).
#include <benchmark/benchmark.h>

#include <Eigen/Geometry>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include <numbers>
#include <random>

#include "components/estimation/attitude_solver.hpp"
#include "components/estimation/harmonics.hpp"
#include "components/estimation/pose_uncertainty.hpp"
#include "components/estimation/triangulator.hpp"
#include "tests/components/estimation/stereo_test_rig.hpp"

namespace {

using namespace rsms::estimation;

struct Scene {
  StereoModel model = testing::make_test_rig();
  TargetModel target = testing::make_test_target(Pattern::C);
  std::array<Eigen::Vector3d, kDiskCount> p_hub{};
  std::array<Eigen::Vector2d, kDiskCount> uv_left{}, uv_right{};
  std::array<TriangulatedPoint, kDiskCount> points{};
  Scene() {
    const auto truth = testing::posed_points(target, rotation_from_angles({-5.0, 8.0, 12.0}), {1.0, 0.2, -0.3});
    auto px = testing::project_stereo(model, truth);
    std::mt19937_64 rng(1);
    testing::add_pixel_noise(px, 0.05, rng);
    for (int i = 0; i < kDiskCount; ++i) {
      uv_left[i] = px.left[i];
      uv_right[i] = px.right[i];
    }
    triangulate_hub(model, uv_left, uv_right, points);
    for (int i = 0; i < kDiskCount; ++i) p_hub[i] = points[i].p_hub;
  }
};

const Scene& scene() {
  static const Scene s;
  return s;
}

void BM_UndistortTriangulate8_Rsms(benchmark::State& state) {
  const Scene& s = scene();
  std::array<TriangulatedPoint, kDiskCount> out;
  for (auto _ : state) {
    triangulate_hub(s.model, s.uv_left, s.uv_right, out);
    benchmark::DoNotOptimize(out);
  }
}
BENCHMARK(BM_UndistortTriangulate8_Rsms);

void BM_UndistortTriangulate8_OpenCv(benchmark::State& state) {
  const Scene& s = scene();
  cv::Mat KL, DL, KR, DR, P2;
  cv::eigen2cv(s.model.left.K, KL);
  cv::eigen2cv(s.model.left.D, DL);
  cv::eigen2cv(s.model.right.K, KR);
  cv::eigen2cv(s.model.right.D, DR);
  const Eigen::Matrix<double, 3, 4> P2_e = s.model.left_T_right.inverse().matrix().topRows<3>();
  cv::eigen2cv(P2_e, P2);
  const cv::Mat P1 = cv::Mat::eye(3, 4, CV_64F);
  std::vector<cv::Point2d> l, r, nl, nr;
  for (int i = 0; i < kDiskCount; ++i) {
    l.emplace_back(s.uv_left[i].x(), s.uv_left[i].y());
    r.emplace_back(s.uv_right[i].x(), s.uv_right[i].y());
  }
  cv::Mat X;
  for (auto _ : state) {
    cv::undistortPoints(l, nl, KL, DL);  // OpenCV's default: 5 fixed-point iterations
    cv::undistortPoints(r, nr, KR, DR);
    cv::triangulatePoints(P1, P2, nl, nr, X);
    benchmark::DoNotOptimize(X.data);
  }
}
BENCHMARK(BM_UndistortTriangulate8_OpenCv);

void BM_Fit_Svd(benchmark::State& state) {
  const Scene& s = scene();
  for (auto _ : state) benchmark::DoNotOptimize(fit_attitude_svd(s.target.p_f0_hub, s.p_hub));
}
BENCHMARK(BM_Fit_Svd);

void BM_Fit_EigenUmeyama(benchmark::State& state) {
  const Scene& s = scene();
  Eigen::Matrix<double, 3, kDiskCount> src, dst;
  for (int i = 0; i < kDiskCount; ++i) {
    src.col(i) = s.target.p_f0_hub[i];
    dst.col(i) = s.p_hub[i];
  }
  for (auto _ : state) benchmark::DoNotOptimize(Eigen::umeyama(src, dst, false));
}
BENCHMARK(BM_Fit_EigenUmeyama);

void BM_Fit_Pseudoinverse(benchmark::State& state) {
  const Scene& s = scene();
  for (auto _ : state) benchmark::DoNotOptimize(fit_attitude_pseudoinverse(s.target.p_f0_hub, s.p_hub));
}
BENCHMARK(BM_Fit_Pseudoinverse);

void BM_SigmaPropagation(benchmark::State& state) {
  const Scene& s = scene();
  const AttitudeFit fit = fit_attitude_svd(s.target.p_f0_hub, s.p_hub);
  for (auto _ : state) benchmark::DoNotOptimize(propagate_pose_uncertainty(fit, s.target.p_f0_hub, s.points, 0.05));
}
BENCHMARK(BM_SigmaPropagation);

// The geometry part of one sample: undistort + triangulate 8 pairs, SVD fit, sigma (no matching/recovery).
void BM_GeometrySample(benchmark::State& state) {
  const Scene& s = scene();
  std::array<TriangulatedPoint, kDiskCount> points;
  std::array<Eigen::Vector3d, kDiskCount> p_hub;
  for (auto _ : state) {
    triangulate_hub(s.model, s.uv_left, s.uv_right, points);
    for (int i = 0; i < kDiskCount; ++i) p_hub[i] = points[i].p_hub;
    const AttitudeFit fit = fit_attitude_svd(s.target.p_f0_hub, p_hub);
    benchmark::DoNotOptimize(propagate_pose_uncertainty(fit, s.target.p_f0_hub, points, 0.05));
  }
}
BENCHMARK(BM_GeometrySample);

void BM_HarmonicsRevolution7(benchmark::State& state) {
  std::vector<AzimuthSample> samples;
  for (int k = 0; k < 7; ++k) {
    const double psi = 2.0 * std::numbers::pi * k / 7.0;
    samples.push_back({psi, {-3.0 + 0.3 * std::cos(psi), 4.0 - std::cos(psi), 8.0 - 2.0 * std::sin(psi)}});
  }
  for (auto _ : state) benchmark::DoNotOptimize(analyze_revolution(samples, 7));
}
BENCHMARK(BM_HarmonicsRevolution7);

// Peer: the same three fits (mean and harmonic_count_for(7) harmonics of lag, flap and pitch over the 7 azimuths)
// as generic dense least squares, Eigen's column-pivoting QR on the design matrix, without the checks.
void BM_HarmonicsRevolution7_EigenLeastSquares(benchmark::State& state) {
  constexpr int kSamples = 7;
  const int harmonics = harmonic_count_for(kSamples);
  Eigen::VectorXd psi(kSamples);
  Eigen::MatrixXd angles(kSamples, 3);
  for (int k = 0; k < kSamples; ++k) {
    psi(k) = 2.0 * std::numbers::pi * k / kSamples;
    angles.row(k) << -3.0 + 0.3 * std::cos(psi(k)), 4.0 - std::cos(psi(k)), 8.0 - 2.0 * std::sin(psi(k));
  }
  for (auto _ : state) {
    Eigen::MatrixXd design(kSamples, 1 + 2 * harmonics);
    for (int k = 0; k < kSamples; ++k) {
      design(k, 0) = 1.0;
      for (int n = 1; n <= harmonics; ++n) {
        design(k, 2 * n - 1) = std::cos(n * psi(k));
        design(k, 2 * n) = std::sin(n * psi(k));
      }
    }
    const Eigen::MatrixXd coefficients = design.colPivHouseholderQr().solve(angles);
    benchmark::DoNotOptimize(coefficients.data());
  }
}
BENCHMARK(BM_HarmonicsRevolution7_EigenLeastSquares);

}  // namespace

BENCHMARK_MAIN();
