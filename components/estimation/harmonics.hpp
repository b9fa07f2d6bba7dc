#pragma once
// Per-revolution harmonic analysis of the blade angles (issue 3 item 8, paper §2, idl/RotorHarmonics.idl):
//   angle(psi) = mean + sum_{n=1..H} (cos_n cos(n psi) + sin_n sin(n psi)), degrees, psi in radians,
// fitted by least squares to the M usable samples of one revolution, with H = floor((M - 1) / 2) (capped at
// kMaxHarmonics): the most harmonics the samples still determine. N = 7 samples give 3 harmonics exactly;
// one missing sample gives 2, still determined, flagged samples_missing. Fewer than 3 samples (no first
// harmonic) or coincident azimuths leave the revolution undetermined.
// Tip-path-plane tilt from the flap first harmonic with psi = 0 over the tail: longitudinal = beta_1c
// (positive: tip high over the tail, disk tilted forward), lateral = beta_1s (positive: tip high at
// psi = 90 deg, disk tilted towards psi = 270 deg), degrees.
#include <array>
#include <optional>
#include <span>

#include "components/estimation/blade_angles.hpp"

namespace rsms::estimation {

inline constexpr int kMaxHarmonics = 8;  // RotorHarmonics.idl: sequence<double, 8>

struct AngleHarmonicsFit {
  double mean_deg = 0.0;
  int harmonic_count = 0;                       // H; entries beyond it are zero
  std::array<double, kMaxHarmonics> cos_deg{};  // index n - 1
  std::array<double, kMaxHarmonics> sin_deg{};
};

// min(floor((M - 1) / 2), kMaxHarmonics); 0 for M < 3.
int harmonic_count_for(int usable_samples);

// Fits the mean and `harmonic_count` harmonics to (azimuth_rad[i], value_deg[i]). Nothing when the system
// does not determine them (fewer than 2H + 1 distinct azimuths, or non-finite input). Throws
// std::invalid_argument when the spans differ in length or harmonic_count is outside 0..kMaxHarmonics.
std::optional<AngleHarmonicsFit> fit_harmonics(std::span<const double> azimuth_rad, std::span<const double> value_deg,
                                               int harmonic_count);

// One usable sample of a revolution (VALID, RECOVERED or DEGRADED): its azimuth psi_k and the angles.
struct AzimuthSample {
  double azimuth_rad = 0.0;
  BladeAngles angles;
};

struct RevolutionHarmonics {
  int samples_expected = 0;
  int samples_used = 0;
  bool determined = false;       // false: the coefficients below are zero and must not be used
  bool samples_missing = false;  // fewer than samples_expected were used
  AngleHarmonicsFit lag;
  AngleHarmonicsFit flap;
  AngleHarmonicsFit pitch;
  double tpp_longitudinal_tilt_deg = 0.0;  // beta_1c
  double tpp_lateral_tilt_deg = 0.0;       // beta_1s
};

// All usable samples of one revolution, any order; samples_expected is N (triggers per revolution).
RevolutionHarmonics analyze_revolution(std::span<const AzimuthSample> samples, int samples_expected);

}  // namespace rsms::estimation
