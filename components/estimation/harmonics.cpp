#include "components/estimation/harmonics.hpp"

#include <Eigen/Core>
#include <Eigen/QR>

#include <cmath>
#include <stdexcept>
#include <vector>

namespace rsms::estimation {

int harmonic_count_for(int usable_samples) {
  if (usable_samples < 3) return 0;
  return std::min((usable_samples - 1) / 2, kMaxHarmonics);
}

std::optional<AngleHarmonicsFit> fit_harmonics(std::span<const double> azimuth_rad, std::span<const double> value_deg,
                                               int harmonic_count) {
  if (azimuth_rad.size() != value_deg.size()) {
    throw std::invalid_argument("fit_harmonics: azimuth_rad and value_deg differ in length");
  }
  if (harmonic_count < 0 || harmonic_count > kMaxHarmonics) {
    throw std::invalid_argument("fit_harmonics: harmonic_count outside 0..kMaxHarmonics");
  }
  const Eigen::Index rows = static_cast<Eigen::Index>(azimuth_rad.size());
  const Eigen::Index cols = 1 + 2 * harmonic_count;
  if (rows < cols) return std::nullopt;
  Eigen::MatrixXd design(rows, cols);
  Eigen::VectorXd values(rows);
  for (Eigen::Index i = 0; i < rows; ++i) {
    const double psi = azimuth_rad[static_cast<std::size_t>(i)];
    values(i) = value_deg[static_cast<std::size_t>(i)];
    design(i, 0) = 1.0;
    for (int n = 1; n <= harmonic_count; ++n) {
      design(i, 2 * n - 1) = std::cos(n * psi);
      design(i, 2 * n) = std::sin(n * psi);
    }
  }
  if (!design.allFinite() || !values.allFinite()) return std::nullopt;
  // Column-pivoting QR reveals the rank: coincident azimuths make the system singular, and a least-squares
  // answer would then be one arbitrary solution out of many.
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(design);
  qr.setThreshold(1e-9);
  if (qr.rank() < cols) return std::nullopt;
  const Eigen::VectorXd x = qr.solve(values);
  AngleHarmonicsFit fit;
  fit.mean_deg = x(0);
  fit.harmonic_count = harmonic_count;
  for (int n = 1; n <= harmonic_count; ++n) {
    fit.cos_deg[static_cast<std::size_t>(n - 1)] = x(2 * n - 1);
    fit.sin_deg[static_cast<std::size_t>(n - 1)] = x(2 * n);
  }
  return fit;
}

RevolutionHarmonics analyze_revolution(std::span<const AzimuthSample> samples, int samples_expected) {
  RevolutionHarmonics out;
  out.samples_expected = samples_expected;
  out.samples_used = static_cast<int>(samples.size());
  out.samples_missing = out.samples_used < samples_expected;
  const int H = harmonic_count_for(out.samples_used);
  if (H < 1) return out;
  std::vector<double> psi, lag, flap, pitch;
  psi.reserve(samples.size());
  lag.reserve(samples.size());
  flap.reserve(samples.size());
  pitch.reserve(samples.size());
  for (const AzimuthSample& s : samples) {
    psi.push_back(s.azimuth_rad);
    lag.push_back(s.angles.lag_deg);
    flap.push_back(s.angles.flap_deg);
    pitch.push_back(s.angles.pitch_deg);
  }
  const auto lag_fit = fit_harmonics(psi, lag, H);
  const auto flap_fit = fit_harmonics(psi, flap, H);
  const auto pitch_fit = fit_harmonics(psi, pitch, H);
  if (!lag_fit || !flap_fit || !pitch_fit) return out;
  out.lag = *lag_fit;
  out.flap = *flap_fit;
  out.pitch = *pitch_fit;
  out.determined = true;
  out.tpp_longitudinal_tilt_deg = out.flap.cos_deg[0];
  out.tpp_lateral_tilt_deg = out.flap.sin_deg[0];
  return out;
}

}  // namespace rsms::estimation
