#pragma once
// The Kalman filter of one blade angle over its azimuth-harmonic model (docs/README.md "The filter"):
//   x(t) = h(psi(t))^T c(t),  h(psi) = (1, cos psi, sin psi, ..., cos H psi, sin H psi),  m = 1 + 2H coefficients,
// each coefficient with its rate: state s = (c, cdot), 2m. Between samples every coefficient moves at constant
// rate driven by white acceleration of spectral density q (deg^2/s^3): F = [[I, dt I], [0, I]],
// Q = q [[dt^3/3 I, dt^2/2 I], [dt^2/2 I, dt I]]. A sample y at azimuth psi with 1-sigma sigma updates it with
// R = sigma^2 + model_sigma^2 (model_sigma: what the model does not hold - higher harmonics, vibration).
// Why coefficients and not the angle: in steady flight they are constant while the angle swings at 1/rev and 2/rev,
// so a slow filter on them does not lag the periodic motion; c_0, c_1c, c_1s are beta_0, beta_1c, beta_1s of a
// rotor of identical blades (the single-blade estimate).
// Both steps exploit F's block structure: O(m^2) per step instead of the dense O(m^3) (bench/rotor_state_bench.cpp).
#include <Eigen/Core>

namespace rsms::rotor_state {

inline constexpr int kMaxHarmonics = 4;
inline constexpr int kMaxCoefficients = 1 + 2 * kMaxHarmonics;
inline constexpr int kMaxFilterStates = 2 * kMaxCoefficients;

using FilterVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxFilterStates, 1>;
using FilterMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxFilterStates, kMaxFilterStates>;
using BasisVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxCoefficients, 1>;

struct HarmonicFilterParameters {
  int harmonics = 2;                       // H, 1..kMaxHarmonics
  double process_noise_deg2_s3 = 1.0;      // q, > 0
  double model_sigma_deg = 0.01;           // >= 0
  double initial_sigma_deg = 20.0;         // prior 1-sigma of each coefficient, > 0
  double initial_rate_sigma_deg_s = 10.0;  // prior 1-sigma of each coefficient's rate, > 0
};

// h(psi), m entries.
BasisVector harmonic_basis(int harmonics, double psi_rad);
// dh/dpsi, m entries.
BasisVector harmonic_basis_derivative(int harmonics, double psi_rad);

// The angle and its rate at one azimuth, with their 2 x 2 covariance (deg^2, deg^2/s, deg^2/s^2).
struct AngleEstimate {
  double value_deg = 0.0;
  double rate_deg_s = 0.0;
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();
};

class HarmonicFilter {
 public:
  // Throws std::invalid_argument naming the parameter, its value and its bound.
  explicit HarmonicFilter(const HarmonicFilterParameters& parameters);

  int harmonics() const noexcept { return harmonics_; }
  int coefficient_count() const noexcept { return 1 + 2 * harmonics_; }

  // The time update over dt_s >= 0 seconds (std::invalid_argument for a negative or non-finite dt).
  void predict(double dt_s);

  // The innovation y - h^T c and its variance S = h^T P_cc h + R, for the gate, without changing the filter.
  struct Innovation {
    double value_deg = 0.0;
    double variance_deg2 = 0.0;
  };
  Innovation innovation(double psi_rad, double value_deg, double sigma_deg) const;

  // The measurement update by a sample taken age_s >= 0 seconds before the filter's time (0: at it). An older
  // sample (re-acquisition, docs) measures h^T (c - age_s cdot): the same constant-rate model run backwards.
  void update(double psi_rad, double value_deg, double sigma_deg, double age_s = 0.0);

  // Adds sigma_deg^2 to the variance of every coefficient: a real change the gate would otherwise keep out.
  void inflate(double sigma_deg);

  // The angle and its rate at azimuth psi when the rotor turns at omega_rad_s: x = h^T c,
  // xdot = h^T cdot + Omega (dh/dpsi)^T c.
  AngleEstimate evaluate(double psi_rad, double omega_rad_s) const;

  const FilterVector& state() const noexcept { return state_; }  // (c, cdot)
  const FilterMatrix& covariance() const noexcept { return covariance_; }

 private:
  int harmonics_;
  double q_;
  double model_variance_;
  FilterVector state_;
  FilterMatrix covariance_;
};

}  // namespace rsms::rotor_state
