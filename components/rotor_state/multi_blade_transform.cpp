#include "components/rotor_state/multi_blade_transform.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace rsms::rotor_state {

namespace {

void check_blades(int blades) {
  if (blades < kMinBlades || blades > kMaxBlades) {
    throw std::invalid_argument("multi-blade transform: blade count " + std::to_string(blades) + " outside [" +
                                std::to_string(kMinBlades) + ", " + std::to_string(kMaxBlades) + "]");
  }
}

double blade_azimuth(int blades, int b, double psi_rad) { return psi_rad + 2.0 * std::numbers::pi * b / blades; }

// (-1)^b
double alternating(int b) { return (b % 2 == 0) ? 1.0 : -1.0; }

// Unpacks z (rows in the transform's order) into the named coordinates; rates and sigma from the optional parts.
MultiBladeCoordinates unpack(int blades, const BladeVector& z, const BladeVector& zdot, const BladeVector& sigma,
                             const BladeVector& rate_sigma) {
  MultiBladeCoordinates out;
  out.blades = blades;
  const auto at = [&](Eigen::Index row) { return CoordinateEstimate{z(row), zdot(row), sigma(row), rate_sigma(row)}; };
  out.collective = at(0);
  for (int n = 1; n <= cyclic_count(blades); ++n) {
    out.cyclic_cos[static_cast<std::size_t>(n - 1)] = at(2 * n - 1);
    out.cyclic_sin[static_cast<std::size_t>(n - 1)] = at(2 * n);
  }
  out.has_differential = has_differential(blades);
  if (out.has_differential) out.differential = at(blades - 1);
  return out;
}

}  // namespace

int cyclic_count(int blades) { return (blades - 1) / 2; }

bool has_differential(int blades) { return blades % 2 == 0; }

BladeMatrix multi_blade_matrix(int blades, double psi_rad) {
  check_blades(blades);
  BladeMatrix t = BladeMatrix::Zero(blades, blades);
  const double inv = 1.0 / blades;
  for (int b = 0; b < blades; ++b) {
    const double psi_b = blade_azimuth(blades, b, psi_rad);
    t(0, b) = inv;
    for (int n = 1; n <= cyclic_count(blades); ++n) {
      t(2 * n - 1, b) = 2.0 * inv * std::cos(n * psi_b);
      t(2 * n, b) = 2.0 * inv * std::sin(n * psi_b);
    }
    if (has_differential(blades)) t(blades - 1, b) = inv * alternating(b);
  }
  return t;
}

BladeMatrix multi_blade_matrix_derivative(int blades, double psi_rad) {
  check_blades(blades);
  BladeMatrix d = BladeMatrix::Zero(blades, blades);
  const double inv = 1.0 / blades;
  for (int b = 0; b < blades; ++b) {
    const double psi_b = blade_azimuth(blades, b, psi_rad);
    for (int n = 1; n <= cyclic_count(blades); ++n) {
      d(2 * n - 1, b) = -2.0 * inv * n * std::sin(n * psi_b);
      d(2 * n, b) = 2.0 * inv * n * std::cos(n * psi_b);
    }
  }
  return d;
}

BladeMatrix inverse_multi_blade_matrix(int blades, double psi_rad) {
  check_blades(blades);
  BladeMatrix inv = BladeMatrix::Zero(blades, blades);
  for (int b = 0; b < blades; ++b) {
    const double psi_b = blade_azimuth(blades, b, psi_rad);
    inv(b, 0) = 1.0;
    for (int n = 1; n <= cyclic_count(blades); ++n) {
      inv(b, 2 * n - 1) = std::cos(n * psi_b);
      inv(b, 2 * n) = std::sin(n * psi_b);
    }
    if (has_differential(blades)) inv(b, blades - 1) = alternating(b);
  }
  return inv;
}

MultiBladeCoordinates to_multi_blade(std::span<const double> blade_deg, double psi_rad) {
  const int blades = static_cast<int>(blade_deg.size());
  const BladeMatrix t = multi_blade_matrix(blades, psi_rad);
  BladeVector x(blades);
  for (int b = 0; b < blades; ++b) x(b) = blade_deg[static_cast<std::size_t>(b)];
  const BladeVector zero = BladeVector::Zero(blades);
  return unpack(blades, t * x, zero, zero, zero);
}

std::array<double, kMaxBlades> from_multi_blade(const MultiBladeCoordinates& z, double psi_rad) {
  const int blades = z.blades;
  const BladeMatrix inv = inverse_multi_blade_matrix(blades, psi_rad);
  BladeVector packed = BladeVector::Zero(blades);
  packed(0) = z.collective.value_deg;
  for (int n = 1; n <= cyclic_count(blades); ++n) {
    packed(2 * n - 1) = z.cyclic_cos[static_cast<std::size_t>(n - 1)].value_deg;
    packed(2 * n) = z.cyclic_sin[static_cast<std::size_t>(n - 1)].value_deg;
  }
  if (has_differential(blades)) packed(blades - 1) = z.differential.value_deg;
  const BladeVector x = inv * packed;
  std::array<double, kMaxBlades> out{};
  for (int b = 0; b < blades; ++b) out[static_cast<std::size_t>(b)] = x(b);
  return out;
}

MultiBladeCoordinates to_multi_blade(const BladeVector& x, const BladeMatrix& covariance, double psi_rad,
                                     double omega_rad_s) {
  const auto n2 = x.size();
  if (n2 % 2 != 0 || covariance.rows() != n2 || covariance.cols() != n2) {
    throw std::invalid_argument("multi-blade transform: state of size " + std::to_string(n2) + ", covariance " +
                                std::to_string(covariance.rows()) + " x " + std::to_string(covariance.cols()) +
                                ": expected 2B and 2B x 2B");
  }
  const int blades = static_cast<int>(n2 / 2);
  const BladeMatrix t = multi_blade_matrix(blades, psi_rad);
  BladeMatrix m = BladeMatrix::Zero(n2, n2);
  m.topLeftCorner(blades, blades) = t;
  m.bottomRightCorner(blades, blades) = t;
  m.bottomLeftCorner(blades, blades) = omega_rad_s * multi_blade_matrix_derivative(blades, psi_rad);
  const BladeVector z = m * x;
  const BladeMatrix cov = m * covariance * m.transpose();
  const BladeVector sd = cov.diagonal().cwiseMax(0.0).cwiseSqrt();
  return unpack(blades, z.head(blades), z.tail(blades), sd.head(blades), sd.tail(blades));
}

}  // namespace rsms::rotor_state
