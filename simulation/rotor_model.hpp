#pragma once
// The virtual rotor: blade motion in trimmed flight (mean plus 1/rev and 2/rev harmonics of lag, flap and
// pitch, with the bearing deformation), and the rotor's azimuth over time for a speed profile with steps and
// ramps, from which the 1/rev pulse times follow. Ground-side only. Azimuth psi = 0 over the tail, where the
// 1/rev pulse fires (paper §4.2).
#include <Eigen/Core>

#include <chrono>
#include <vector>

namespace rsms::simulation {

// angle(psi) = mean + c1 cos psi + s1 sin psi + c2 cos 2 psi + s2 sin 2 psi, degrees.
struct HarmonicMotion {
  double mean_deg = 0.0;
  double c1_deg = 0.0, s1_deg = 0.0;
  double c2_deg = 0.0, s2_deg = 0.0;
  double at(double psi_rad) const;
};

// Trimmed level flight of an AW139-like articulated rotor at cruise (orders of magnitude from the public
// literature: ~4 deg coning, a few degrees of cyclic flapping, ~10 deg collective, ~6 deg lateral cyclic pitch,
// lag a few degrees behind with small harmonics); inside the paper's Table 1 range by construction.
struct BladeMotion {
  HarmonicMotion lag{-2.0, 0.3, -0.4, 0.1, 0.05};
  HarmonicMotion flap{4.0, -1.5, 0.8, 0.2, -0.1};
  HarmonicMotion pitch{10.0, 1.5, -6.0, 0.1, 0.05};
  Eigen::Vector3d t_mean_mm{0.4, 0.0, 0.1};  // bearing deformation: centrifugal stretch outboard, lift
  double t_1rev_mm = 0.05;                   // its 1/rev part along Z_f
};

struct BladePose {
  double lag_deg = 0.0, flap_deg = 0.0, pitch_deg = 0.0;
  Eigen::Vector3d t_mm = Eigen::Vector3d::Zero();
};

BladePose blade_pose_at(const BladeMotion& motion, double azimuth_rad);

// Rotor speed as a piecewise-linear function of time: from each breakpoint on, the speed goes linearly to the
// next one (equal values: constant; a breakpoint 1 ns after the previous: a step). Before the first and after
// the last breakpoint the speed is constant. The azimuth is the exact integral (no time stepping).
class RotorSpeedProfile {
 public:
  explicit RotorSpeedProfile(double rpm);  // constant speed
  // Adds a breakpoint: the speed is `rpm` at time `t` (times strictly increasing). Throws on misuse.
  RotorSpeedProfile& then(std::chrono::nanoseconds t, double rpm);

  double rpm_at(std::chrono::nanoseconds t) const;
  // Unwrapped azimuth at t (rad), 0 at t = 0.
  double azimuth_rad(std::chrono::nanoseconds t) const;
  // The time at which the unwrapped azimuth reaches `azimuth_rad` (>= 0); the speed must stay positive.
  std::chrono::nanoseconds time_at_azimuth(double azimuth_rad) const;
  // Times of the 1/rev pulses (azimuth = 2 pi n, n >= 1) in [from, to).
  std::vector<std::chrono::nanoseconds> pulses_between(std::chrono::nanoseconds from,
                                                       std::chrono::nanoseconds to) const;

 private:
  struct Breakpoint {
    double t_s;
    double omega_rad_s;
    double psi_rad;  // azimuth at t_s
  };
  std::vector<Breakpoint> points_;
};

}  // namespace rsms::simulation
