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

namespace {

// The least-squares coefficients (mean, then cos and sin of each harmonic: 1 + 2H rows) of every column of
// `values` at once: the design matrix depends on the azimuths only, so the three angles of a revolution share
// one factorisation. Nothing when the system does not determine them.
std::optional<Eigen::MatrixXd> fit_columns(std::span<const double> azimuth_rad, const Eigen::MatrixXd& values,
                                           int harmonic_count) {
  const Eigen::Index rows = static_cast<Eigen::Index>(azimuth_rad.size());
  const Eigen::Index cols = 1 + 2 * harmonic_count;
  if (rows < cols) return std::nullopt;
  Eigen::MatrixXd design(rows, cols);
  for (Eigen::Index i = 0; i < rows; ++i) {
    const double psi = azimuth_rad[static_cast<std::size_t>(i)];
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
  return Eigen::MatrixXd(qr.solve(values));
}

AngleHarmonicsFit fit_of(const Eigen::MatrixXd& x, Eigen::Index column, int harmonic_count) {
  AngleHarmonicsFit fit;
  fit.mean_deg = x(0, column);
  fit.harmonic_count = harmonic_count;
  for (int n = 1; n <= harmonic_count; ++n) {
    fit.cos_deg[static_cast<std::size_t>(n - 1)] = x(2 * n - 1, column);
    fit.sin_deg[static_cast<std::size_t>(n - 1)] = x(2 * n, column);
  }
  return fit;
}

}  // namespace

std::optional<AngleHarmonicsFit> fit_harmonics(std::span<const double> azimuth_rad, std::span<const double> value_deg,
                                               int harmonic_count) {
  if (azimuth_rad.size() != value_deg.size()) {
    throw std::invalid_argument("fit_harmonics: azimuth_rad and value_deg differ in length");
  }
  if (harmonic_count < 0 || harmonic_count > kMaxHarmonics) {
    throw std::invalid_argument("fit_harmonics: harmonic_count outside 0..kMaxHarmonics");
  }
  const Eigen::MatrixXd values =
      Eigen::Map<const Eigen::VectorXd>(value_deg.data(), static_cast<Eigen::Index>(value_deg.size()));
  const auto x = fit_columns(azimuth_rad, values, harmonic_count);
  if (!x) return std::nullopt;
  return fit_of(*x, 0, harmonic_count);
}

RevolutionHarmonics analyze_revolution(std::span<const AzimuthSample> samples, int samples_expected) {
  RevolutionHarmonics out;
  out.samples_expected = samples_expected;
  out.samples_used = static_cast<int>(samples.size());
  out.samples_missing = out.samples_used < samples_expected;
  const int H = harmonic_count_for(out.samples_used);
  if (H < 1) return out;
  std::vector<double> psi(samples.size());
  Eigen::MatrixXd angles(static_cast<Eigen::Index>(samples.size()), 3);  // lag, flap, pitch
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const auto i = static_cast<Eigen::Index>(k);
    psi[k] = samples[k].azimuth_rad;
    angles.row(i) << samples[k].angles.lag_deg, samples[k].angles.flap_deg, samples[k].angles.pitch_deg;
  }
  const auto x = fit_columns(psi, angles, H);
  if (!x) return out;
  out.lag = fit_of(*x, 0, H);
  out.flap = fit_of(*x, 1, H);
  out.pitch = fit_of(*x, 2, H);
  out.determined = true;
  out.tpp_longitudinal_tilt_deg = out.flap.cos_deg[0];
  out.tpp_lateral_tilt_deg = out.flap.sin_deg[0];
  return out;
}

}  // namespace rsms::estimation
