#pragma once
// The multi-blade (Coleman) transform of one blade angle (issue 18 item 2, docs/README.md "The transform").
// Blade b = 0..B-1 sits at azimuth psi_b = psi + 2 pi b / B (psi: blade 0's azimuth, 0 over the tail, increasing
// with the rotation). Its angle x_b and the B multi-blade coordinates z = (x_0, x_1c, x_1s, ..., x_Hc, x_Hs[, x_d]),
// H = floor((B - 1) / 2), x_d for even B only, are related by
//   x_0  = 1/B sum_b x_b                 x_nc = 2/B sum_b x_b cos(n psi_b)      x_ns = 2/B sum_b x_b sin(n psi_b)
//   x_d  = 1/B sum_b x_b (-1)^b          x_b  = x_0 + sum_n (x_nc cos(n psi_b) + x_ns sin(n psi_b)) + x_d (-1)^b,
// exactly (B equations, B unknowns). Rates follow from d/dt of the same sums at rotor speed Omega:
//   d x_nc/dt = 2/B sum_b xdot_b cos(n psi_b) - n Omega x_ns,   d x_ns/dt = 2/B sum_b xdot_b sin(n psi_b) + n Omega
//   x_nc.
// Angles in degrees, azimuths in radians, rates in deg/s, Omega in rad/s.
#include <Eigen/Core>

#include <array>
#include <span>

namespace rsms::rotor_state {

inline constexpr int kMinBlades = 2;
inline constexpr int kMaxBlades = 7;
inline constexpr int kMaxCyclics = (kMaxBlades - 1) / 2;  // 3

// H = floor((B - 1) / 2): the cyclic harmonics B blades resolve.
int cyclic_count(int blades);
// x_d exists for an even blade count.
bool has_differential(int blades);

using BladeMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 2 * kMaxBlades, 2 * kMaxBlades>;
using BladeVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 2 * kMaxBlades, 1>;

// T(psi), B x B: z = T(psi) x (rows in the order of z above). Throws std::invalid_argument for B outside 2..7.
BladeMatrix multi_blade_matrix(int blades, double psi_rad);
// dT/dpsi, B x B (for the rates: zdot = T xdot + Omega dT/dpsi x).
BladeMatrix multi_blade_matrix_derivative(int blades, double psi_rad);
// The inverse, B x B: x = T^-1(psi) z, the reconstruction above.
BladeMatrix inverse_multi_blade_matrix(int blades, double psi_rad);

// One coordinate with its rate and their 1-sigma.
struct CoordinateEstimate {
  double value_deg = 0.0;
  double rate_deg_s = 0.0;
  double sigma_deg = 0.0;
  double rate_sigma_deg_s = 0.0;
};

// The multi-blade coordinates of one angle.
struct MultiBladeCoordinates {
  int blades = 0;
  CoordinateEstimate collective;                             // x_0
  std::array<CoordinateEstimate, kMaxCyclics> cyclic_cos{};  // x_nc at index n - 1; beyond cyclic_count: zeros
  std::array<CoordinateEstimate, kMaxCyclics> cyclic_sin{};  // x_ns
  bool has_differential = false;
  CoordinateEstimate differential;  // x_d; zeros without
};

// The coordinates of the B blade angles `blade_deg` (blade b at psi + 2 pi b / B), no rates or sigma.
MultiBladeCoordinates to_multi_blade(std::span<const double> blade_deg, double psi_rad);
// Back to the B blade angles.
std::array<double, kMaxBlades> from_multi_blade(const MultiBladeCoordinates& z, double psi_rad);

// The coordinates with rates and 1-sigma from the blades' angles and rates X = (x_0..x_{B-1}, xdot_0..xdot_{B-1})
// and their 2B x 2B covariance (deg^2, deg^2/s, deg^2/s^2), at rotor speed omega_rad_s: [z; zdot] = M X with
// M = [[T, 0], [Omega dT/dpsi, T]], covariance M Sigma M^T. Throws std::invalid_argument on sizes that differ from 2B.
MultiBladeCoordinates to_multi_blade(const BladeVector& x, const BladeMatrix& covariance, double psi_rad,
                                     double omega_rad_s);

}  // namespace rsms::rotor_state
