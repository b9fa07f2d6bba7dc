#include "components/rotor_state/harmonic_filter.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace rsms::rotor_state {

namespace {

void require(bool ok, const char* name, double value, const char* bound) {
  if (!ok) {
    std::ostringstream message;
    message << "harmonic filter: " << name << " = " << value << " is out of bounds (" << bound << ")";
    throw std::invalid_argument(message.str());
  }
}

}  // namespace

BasisVector harmonic_basis(int harmonics, double psi_rad) {
  BasisVector h(1 + 2 * harmonics);
  h(0) = 1.0;
  for (int n = 1; n <= harmonics; ++n) {
    h(2 * n - 1) = std::cos(n * psi_rad);
    h(2 * n) = std::sin(n * psi_rad);
  }
  return h;
}

BasisVector harmonic_basis_derivative(int harmonics, double psi_rad) {
  BasisVector d(1 + 2 * harmonics);
  d(0) = 0.0;
  for (int n = 1; n <= harmonics; ++n) {
    d(2 * n - 1) = -n * std::sin(n * psi_rad);
    d(2 * n) = n * std::cos(n * psi_rad);
  }
  return d;
}

HarmonicFilter::HarmonicFilter(const HarmonicFilterParameters& p)
    : harmonics_(p.harmonics), q_(p.process_noise_deg2_s3), model_variance_(p.model_sigma_deg * p.model_sigma_deg) {
  require(p.harmonics >= 1 && p.harmonics <= kMaxHarmonics, "harmonics", p.harmonics, "1..4");
  require(std::isfinite(p.process_noise_deg2_s3) && p.process_noise_deg2_s3 > 0.0, "process_noise_deg2_s3",
          p.process_noise_deg2_s3, "> 0");
  require(std::isfinite(p.model_sigma_deg) && p.model_sigma_deg >= 0.0, "model_sigma_deg", p.model_sigma_deg, ">= 0");
  require(std::isfinite(p.initial_sigma_deg) && p.initial_sigma_deg > 0.0, "initial_sigma_deg", p.initial_sigma_deg,
          "> 0");
  require(std::isfinite(p.initial_rate_sigma_deg_s) && p.initial_rate_sigma_deg_s > 0.0, "initial_rate_sigma_deg_s",
          p.initial_rate_sigma_deg_s, "> 0");
  const int m = coefficient_count();
  state_ = FilterVector::Zero(2 * m);
  covariance_ = FilterMatrix::Zero(2 * m, 2 * m);
  covariance_.diagonal().head(m).setConstant(p.initial_sigma_deg * p.initial_sigma_deg);
  covariance_.diagonal().tail(m).setConstant(p.initial_rate_sigma_deg_s * p.initial_rate_sigma_deg_s);
}

void HarmonicFilter::predict(double dt_s) {
  if (!std::isfinite(dt_s) || dt_s < 0.0) {
    throw std::invalid_argument("harmonic filter: predict over dt = " + std::to_string(dt_s) + " s (must be >= 0)");
  }
  if (dt_s == 0.0) return;
  const int m = coefficient_count();
  auto c = state_.head(m);
  c += dt_s * state_.tail(m);
  // F P F^T by blocks (P = [[A, B], [B^T, D]]): A + dt (B + B^T) + dt^2 D, B + dt D, D.
  auto a = covariance_.topLeftCorner(m, m);
  auto b = covariance_.topRightCorner(m, m);
  auto bt = covariance_.bottomLeftCorner(m, m);
  const auto d = covariance_.bottomRightCorner(m, m);
  a += dt_s * (b + bt) + (dt_s * dt_s) * d;
  b += dt_s * d;
  bt = b.transpose();
  const double q11 = q_ * dt_s * dt_s * dt_s / 3.0;
  const double q12 = q_ * dt_s * dt_s / 2.0;
  const double q22 = q_ * dt_s;
  for (int j = 0; j < m; ++j) {
    covariance_(j, j) += q11;
    covariance_(j, m + j) += q12;
    covariance_(m + j, j) += q12;
    covariance_(m + j, m + j) += q22;
  }
}

HarmonicFilter::Innovation HarmonicFilter::innovation(double psi_rad, double value_deg, double sigma_deg) const {
  const int m = coefficient_count();
  const BasisVector h = harmonic_basis(harmonics_, psi_rad);
  const double predicted = h.dot(state_.head(m));
  const double s = h.dot(covariance_.topLeftCorner(m, m) * h) + sigma_deg * sigma_deg + model_variance_;
  return {value_deg - predicted, s};
}

void HarmonicFilter::update(double psi_rad, double value_deg, double sigma_deg, double age_s) {
  const int m = coefficient_count();
  const BasisVector h = harmonic_basis(harmonics_, psi_rad);
  // Measurement row H = (h^T, -age h^T): P H^T and H s without forming H.
  const FilterVector pht = covariance_.leftCols(m) * h - age_s * (covariance_.rightCols(m) * h);
  const double predicted = h.dot(state_.head(m)) - age_s * h.dot(state_.tail(m));
  const double s = h.dot(pht.head(m)) - age_s * h.dot(pht.tail(m)) + sigma_deg * sigma_deg + model_variance_;
  const FilterVector gain = pht / s;
  state_ += gain * (value_deg - predicted);
  // P - K S K^T (= P - P H^T H P / S); symmetric by construction.
  covariance_.noalias() -= (gain * s) * gain.transpose();
}

void HarmonicFilter::inflate(double sigma_deg) {
  const int m = coefficient_count();
  covariance_.diagonal().head(m).array() += sigma_deg * sigma_deg;
}

AngleEstimate HarmonicFilter::evaluate(double psi_rad, double omega_rad_s) const {
  const int m = coefficient_count();
  const BasisVector h = harmonic_basis(harmonics_, psi_rad);
  const BasisVector dh = harmonic_basis_derivative(harmonics_, psi_rad);
  // Rows: value (h^T, 0), rate (Omega dh^T, h^T).
  Eigen::Matrix<double, 2, Eigen::Dynamic, 0, 2, kMaxFilterStates> j(2, 2 * m);
  j.row(0) << h.transpose(), BasisVector::Zero(m).transpose();
  j.row(1) << omega_rad_s * dh.transpose(), h.transpose();
  AngleEstimate out;
  const Eigen::Vector2d v = j * state_;
  out.value_deg = v(0);
  out.rate_deg_s = v(1);
  out.covariance = j * covariance_ * j.transpose();
  return out;
}

}  // namespace rsms::rotor_state
