#pragma once
// A blade's BladeState stream for the filter's tests, made here rather than by the virtual rig (the core is tested
// alone): triggers at psi_k = 2 pi k / N of a rotor whose speed may ramp, each angle a harmonic motion whose
// coefficients may step at a given time, Gaussian noise of the sample's own sigma, and any sample's status or
// value overridden by the test. The truth is the same functions without the noise.
#include <array>
#include <chrono>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "components/rotor_state/blade_filter.hpp"

namespace rsms::rotor_state::testing {

// angle(psi) = mean + c1 cos psi + s1 sin psi + c2 cos 2 psi + s2 sin 2 psi (deg): the virtual rig's trimmed flight
// (simulation/rotor_model.hpp, BladeMotion).
struct Harmonics {
  double mean = 0.0, c1 = 0.0, s1 = 0.0, c2 = 0.0, s2 = 0.0;
  double at(double psi) const {
    return mean + c1 * std::cos(psi) + s1 * std::sin(psi) + c2 * std::cos(2 * psi) + s2 * std::sin(2 * psi);
  }
  double derivative(double psi) const {  // d/dpsi
    return -c1 * std::sin(psi) + s1 * std::cos(psi) - 2 * c2 * std::sin(2 * psi) + 2 * s2 * std::cos(2 * psi);
  }
};

struct Flight {
  std::array<Harmonics, kAngleCount> before{Harmonics{4.0, -1.5, 0.8, 0.2, -0.1},    // flap
                                            Harmonics{-2.0, 0.3, -0.4, 0.1, 0.05},   // lag
                                            Harmonics{10.0, 1.5, -6.0, 0.1, 0.05}};  // pitch
  std::array<Harmonics, kAngleCount> after = before;                                 // from step_time_s on
  double step_time_s = 1e9;
  double rpm = 293.0;
  double ramp_per_s = 0.0;  // relative speed change per second (0.01: 1 %/s)
  int triggers_per_rev = 7;
  // 1-sigma per angle at 0.05 px centroid noise, the estimation core's order (components/estimation/docs).
  std::array<double, kAngleCount> sigma_deg{0.02, 0.02, 0.06};

  double omega0() const { return rpm * 2.0 * std::numbers::pi / 60.0; }
  // psi(t) = Omega0 (t + ramp t^2 / 2): speed Omega0 (1 + ramp t).
  double azimuth(double t) const { return omega0() * (t + 0.5 * ramp_per_s * t * t); }
  double omega(double t) const { return omega0() * (1.0 + ramp_per_s * t); }
  double time_of_azimuth(double psi) const {
    if (ramp_per_s == 0.0) return psi / omega0();
    return (-1.0 + std::sqrt(1.0 + 2.0 * ramp_per_s * psi / omega0())) / ramp_per_s;
  }
  const Harmonics& motion(int angle, double t) const {
    return (t >= step_time_s ? after : before)[static_cast<std::size_t>(angle)];
  }
  double truth(int angle, double t) const { return motion(angle, t).at(azimuth(t)); }
  double truth_rate(int angle, double t) const { return motion(angle, t).derivative(azimuth(t)) * omega(t); }
};

inline std::chrono::nanoseconds to_ns(double t_s) {
  return std::chrono::nanoseconds(static_cast<std::int64_t>(std::llround(t_s * 1e9)));
}

// Trigger j of the flight (j = 0, 1, ...): its sample with noise from rng, status VALID.
inline BladeSample sample_at(const Flight& f, int j, std::mt19937_64& rng) {
  const double psi = 2.0 * std::numbers::pi * j / f.triggers_per_rev;
  const double t = f.time_of_azimuth(psi);
  BladeSample s;
  s.time = to_ns(t);
  s.azimuth_rad = psi;
  s.status = SampleStatus::kValid;
  std::normal_distribution<double> unit(0.0, 1.0);
  for (int a = 0; a < kAngleCount; ++a) {
    const auto i = static_cast<std::size_t>(a);
    s.sigma_deg[i] = f.sigma_deg[i];
    s.value_deg[i] = f.truth(a, t) + f.sigma_deg[i] * unit(rng);
  }
  return s;
}

inline double seconds(std::chrono::nanoseconds t) { return std::chrono::duration<double>(t).count(); }

}  // namespace rsms::rotor_state::testing
