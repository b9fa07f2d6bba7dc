#include "components/rotor_state/rotor_coordinates.hpp"

#include <numbers>
#include <stdexcept>
#include <string>

namespace rsms::rotor_state {

RotorCoordinates multi_blade_estimate(std::span<const BladePrediction> predictions, double psi_rad) {
  const int blades = static_cast<int>(predictions.size());
  if (blades < kMinBlades || blades > kMaxBlades) {
    throw std::invalid_argument("multi-blade estimate: " + std::to_string(blades) + " blades, outside [2, 7]");
  }
  RotorCoordinates out;
  out.psi_rad = psi_rad;
  out.omega_rad_s = predictions[0].omega_rad_s;
  for (int a = 0; a < kAngleCount; ++a) {
    const auto i = static_cast<std::size_t>(a);
    BladeVector x(2 * blades);
    BladeMatrix cov = BladeMatrix::Zero(2 * blades, 2 * blades);
    for (int b = 0; b < blades; ++b) {
      const AngleEstimate& e = predictions[static_cast<std::size_t>(b)].angles[i];
      x(b) = e.value_deg;
      x(blades + b) = e.rate_deg_s;
      cov(b, b) = e.covariance(0, 0);
      cov(b, blades + b) = e.covariance(0, 1);
      cov(blades + b, b) = e.covariance(1, 0);
      cov(blades + b, blades + b) = e.covariance(1, 1);
    }
    out.angles[i] = to_multi_blade(x, cov, psi_rad, out.omega_rad_s);
  }
  return out;
}

RotorCoordinates single_blade_estimate(const BladeFilter& filter, std::chrono::nanoseconds t, int blade_id,
                                       int blades) {
  if (blades < kMinBlades || blades > kMaxBlades || blade_id < 0 || blade_id >= blades) {
    throw std::invalid_argument("single-blade estimate: blade " + std::to_string(blade_id) + " of " +
                                std::to_string(blades) + " (blade count 2..7, blade id below it)");
  }
  const auto filters = filter.filters_at(t);
  RotorCoordinates out;
  out.omega_rad_s = filter.omega_rad_s();
  out.psi_rad = filter.azimuth_at(t) - 2.0 * std::numbers::pi * blade_id / blades;
  for (int a = 0; a < kAngleCount; ++a) {
    const auto i = static_cast<std::size_t>(a);
    const HarmonicFilter& f = filters[i];
    const int m = f.coefficient_count();
    // G maps the filter's state (c, cdot) to the virtual blades' angles and rates: row b = (h_b^T, 0),
    // row B + b = (Omega dh_b^T, h_b^T).
    using StateToBlades = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 2 * kMaxBlades, kMaxFilterStates>;
    StateToBlades g = StateToBlades::Zero(2 * blades, 2 * m);
    for (int b = 0; b < blades; ++b) {
      const double psi_b = out.psi_rad + 2.0 * std::numbers::pi * b / blades;
      const BasisVector h = harmonic_basis(f.harmonics(), psi_b);
      const BasisVector dh = harmonic_basis_derivative(f.harmonics(), psi_b);
      g.block(b, 0, 1, m) = h.transpose();
      g.block(blades + b, 0, 1, m) = out.omega_rad_s * dh.transpose();
      g.block(blades + b, m, 1, m) = h.transpose();
    }
    const BladeVector x = g * f.state();
    const BladeMatrix cov = g * f.covariance() * g.transpose();
    out.angles[i] = to_multi_blade(x, cov, out.psi_rad, out.omega_rad_s);
  }
  return out;
}

}  // namespace rsms::rotor_state
