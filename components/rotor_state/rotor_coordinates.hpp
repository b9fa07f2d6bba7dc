#pragma once
// The rotor's multi-blade coordinates (flap, lag, pitch) at one instant, two ways (docs/README.md):
//  - exact: B blades' filters predicted to the instant, their angles and rates through the B-blade transform, with
//    the covariance (blades independent, each blade's value and rate correlated);
//  - single-blade estimate: one blade's harmonic model, under the identical-blades assumption, gives every blade
//    b of the rotor its angle x(psi_b) = h(psi_b)^T c; the B virtual blades go through the same transform, so the
//    estimate is what the exact transform would give on a rotor of identical blades (and its covariance carries the
//    virtual blades' correlation: they are all made of the same coefficients).
#include <array>
#include <span>

#include "components/rotor_state/blade_filter.hpp"
#include "components/rotor_state/multi_blade_transform.hpp"

namespace rsms::rotor_state {

struct RotorCoordinates {
  std::array<MultiBladeCoordinates, kAngleCount> angles{};  // flap, lag, pitch
  double psi_rad = 0.0;                                     // blade 0's azimuth
  double omega_rad_s = 0.0;
};

// The exact transform of B = predictions.size() blades' predictions at one instant; prediction b is blade b's, and
// psi_rad blade 0's azimuth. std::invalid_argument for B outside 2..7.
RotorCoordinates multi_blade_estimate(std::span<const BladePrediction> predictions, double psi_rad);

// The single-blade estimate of a rotor of `blades` blades from blade `blade_id`'s filter at time t (the filter's
// preconditions for t). std::invalid_argument for B outside 2..7 or blade_id not below B.
RotorCoordinates single_blade_estimate(const BladeFilter& filter, std::chrono::nanoseconds t, int blade_id, int blades);

}  // namespace rsms::rotor_state
