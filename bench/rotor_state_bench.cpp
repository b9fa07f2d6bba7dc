// The rotor-state filter against a plain Eigen implementation of the same equations (issue 18 Numbers: "the filter
// update alone beside a plain Eigen implementation of the same equations (goal: no slower, under 2 us)", LLR-ROT-031).
// One update is one BladeState of one blade: the time update of the three angles' filters (H = 2: 10 states each),
// the joint chi-square gate and the three measurement updates. Both sides eat the same stream of trimmed-flight
// samples at 7/rev. Also: the single-blade estimate (prediction + five-blade transform with covariance).
// Run: build/bench/rsms_rotor_state_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <Eigen/Core>

#include <array>
#include <cmath>
#include <numbers>
#include <random>

#include "components/rotor_state/blade_filter.hpp"
#include "components/rotor_state/rotor_coordinates.hpp"

namespace {

using namespace rsms::rotor_state;

constexpr int kTriggers = 7;
constexpr double kRpm = 293.0;

// An endless 7/rev trimmed-flight stream: azimuth and time advance, angles from the virtual rig's harmonics plus
// noise from a table (so that drawing a sample costs the same few operations on both sides).
class SampleStream {
 public:
  SampleStream() {
    std::mt19937_64 rng(1);
    std::normal_distribution<double> unit(0.0, 1.0);
    for (auto& n : noise_) n = unit(rng);
    for (int k = 0; k < kTriggers; ++k) {
      const double p = 2.0 * std::numbers::pi * k / kTriggers;
      truth_[static_cast<std::size_t>(k)] = {4.0 - 1.5 * std::cos(p) + 0.8 * std::sin(p) + 0.2 * std::cos(2 * p),
                                             -2.0 + 0.3 * std::cos(p) - 0.4 * std::sin(p),
                                             10.0 + 1.5 * std::cos(p) - 6.0 * std::sin(p)};
    }
  }
  BladeSample next() {
    BladeSample s;
    s.time = std::chrono::nanoseconds(static_cast<std::int64_t>(j_ * kPeriodNs));
    s.azimuth_rad = 2.0 * std::numbers::pi * static_cast<double>(j_) / kTriggers;
    s.status = SampleStatus::kValid;
    const auto& t = truth_[static_cast<std::size_t>(j_ % kTriggers)];
    for (std::size_t a = 0; a < 3; ++a) {
      s.sigma_deg[a] = a == 2 ? 0.06 : 0.02;
      s.value_deg[a] = t[a] + s.sigma_deg[a] * noise_[(3 * j_ + a) % noise_.size()];
    }
    ++j_;
    return s;
  }

 private:
  static constexpr double kPeriodNs = 60.0e9 / (kRpm * kTriggers);
  std::array<double, 1024> noise_{};
  std::array<std::array<double, 3>, kTriggers> truth_{};
  std::uint64_t j_ = 0;
};

BladeFilterParameters parameters() {
  BladeFilterParameters p;  // the configuration's defaults (rotor_state_config.cpp): q 0.01, model sigma 0.01
  p.harmonics = 2;
  p.process_noise_deg2_s3 = {0.01, 0.01, 0.01};
  p.model_sigma_deg = {0.01, 0.01, 0.01};
  return p;
}

void BM_BladeFilterUpdate_Rsms(benchmark::State& state) {
  SampleStream stream;
  BladeFilter filter(parameters());
  for (int i = 0; i < 700; ++i) filter.add(stream.next());  // converged
  for (auto _ : state) {
    const auto outcome = filter.add(stream.next());
    benchmark::DoNotOptimize(outcome);
  }
}
BENCHMARK(BM_BladeFilterUpdate_Rsms);

// The same equations written plainly with fixed-size Eigen matrices: x = F x, P = F P F^T + Q, then the gate on
// S = H P H^T + R of each angle, then K = P H^T / S, x += K nu, P = (I - K H) P.
class PlainFilter {
 public:
  static constexpr int kM = 5, kN = 10;
  using Vec = Eigen::Matrix<double, kN, 1>;
  using Mat = Eigen::Matrix<double, kN, kN>;

  PlainFilter() {
    for (auto& x : x_) x.setZero();
    for (auto& p : p_) {
      p.setZero();
      p.diagonal().head<kM>().setConstant(400.0);
      p.diagonal().tail<kM>().setConstant(100.0);
    }
  }

  bool add(const BladeSample& s) {
    const double dt = have_time_ ? std::chrono::duration<double>(s.time - time_).count() : 0.0;
    have_time_ = true;
    time_ = s.time;
    Mat f = Mat::Identity();
    f.topRightCorner<kM, kM>() = dt * Eigen::Matrix<double, kM, kM>::Identity();
    Mat q = Mat::Zero();
    const double q11 = 0.01 * dt * dt * dt / 3.0, q12 = 0.01 * dt * dt / 2.0, q22 = 0.01 * dt;
    for (int j = 0; j < kM; ++j) {
      q(j, j) = q11;
      q(j, kM + j) = q(kM + j, j) = q12;
      q(kM + j, kM + j) = q22;
    }
    Eigen::Matrix<double, 1, kN> h = Eigen::Matrix<double, 1, kN>::Zero();
    const double psi = s.azimuth_rad;
    h << 1.0, std::cos(psi), std::sin(psi), std::cos(2 * psi), std::sin(2 * psi), 0, 0, 0, 0, 0;
    std::array<double, 3> nu{}, sv{};
    double d2 = 0.0;
    for (std::size_t a = 0; a < 3; ++a) {
      x_[a] = f * x_[a];
      p_[a] = f * p_[a] * f.transpose() + q;
      const double r = s.sigma_deg[a] * s.sigma_deg[a] + 1e-4;
      sv[a] = (h * p_[a] * h.transpose())(0, 0) + r;
      nu[a] = s.value_deg[a] - (h * x_[a])(0, 0);
      d2 += nu[a] * nu[a] / sv[a];
    }
    if (d2 > 25.0) return false;
    for (std::size_t a = 0; a < 3; ++a) {
      const Vec k = p_[a] * h.transpose() / sv[a];
      x_[a] += k * nu[a];
      p_[a] = (Mat::Identity() - k * h) * p_[a];
    }
    return true;
  }

 private:
  std::array<Vec, 3> x_;
  std::array<Mat, 3> p_;
  std::chrono::nanoseconds time_{0};
  bool have_time_ = false;
};

void BM_BladeFilterUpdate_PlainEigen(benchmark::State& state) {
  SampleStream stream;
  PlainFilter filter;
  for (int i = 0; i < 700; ++i) filter.add(stream.next());
  for (auto _ : state) {
    const bool taken = filter.add(stream.next());
    benchmark::DoNotOptimize(taken);
  }
}
BENCHMARK(BM_BladeFilterUpdate_PlainEigen);

// What a RotorState of the single-blade estimate costs on top: prediction to the trigger and the five-blade
// transform of the three angles with their covariance.
void BM_SingleBladeEstimate5(benchmark::State& state) {
  SampleStream stream;
  BladeFilter filter(parameters());
  BladeSample last;
  for (int i = 0; i < 700; ++i) {
    last = stream.next();
    filter.add(last);
  }
  for (auto _ : state) {
    const RotorCoordinates r = single_blade_estimate(filter, last.time, 0, 5);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_SingleBladeEstimate5);

}  // namespace

BENCHMARK_MAIN();
