#pragma once
// Between the core's values and the wire's (idl/BladeState.idl, idl/RotorState.idl), for the single-blade and the
// multi-blade stages: a BladeState as the blade filter's sample, the coordinates as the RotorState's, and the usability
// test both stages' statuses rest on (the largest x_0, x_1c, x_1s 1-sigma).
#include <cstdint>
#include <string>

#include "components/rotor_state/blade_filter.hpp"
#include "components/rotor_state/rotor_coordinates.hpp"
#include "rsms_idl/BladeState.h"
#include "rsms_idl/RotorState.h"

namespace rsms::rotor_state {

// The sample with its azimuth unwrapped (the revolution count carries the turns). BladeState.azimuth_deg is the
// blade's own azimuth at the trigger.
BladeSample to_filter(const rsms::BladeState& s);
rsms::MultiBladeCoordinates to_wire(const MultiBladeCoordinates& z);

// A RotorState of the trigger `trigger` (its sequence number, revolution, index and steady time), its UTC, the estimate
// and the rotor's blade count; the rest for the stage to fill.
rsms::RotorState rotor_state_of_trigger(const rsms::BladeState& trigger, std::int64_t utc_ns, bool clock_synchronised,
                                        rsms::rotor_estimate::RotorEstimate estimate, int blade_count);
// The flap, lag and pitch coordinates and the rotor speed.
void set_coordinates(rsms::RotorState& out, const RotorCoordinates& r);
// Blade 0's azimuth in [0, 360) deg from blade b's own at the same instant.
double blade_zero_azimuth_deg(double blade_azimuth_deg, int blade, int blades);

// Throws std::invalid_argument "<stage>: <name> = <value> is out of bounds (<bound>)".
[[noreturn]] void refuse_option(const char* stage, const char* name, double value, const char* bound);
// The options both stages share: the blade count (2..7) and the status thresholds (> 0), refused by refuse_option.
void check_stage_options(const char* stage, int blade_count, double max_coast_s, double max_usable_sigma_deg);

// Why a state is not usable (INVALID), or "" when it is: an x_0, x_1c or x_1s 1-sigma above max_usable_sigma_deg
// ("pitch x_1s sigma 17.2 deg above 0.125"), else a coast longer than max_coast_s ("coasted 1.02 s, above 1 s").
std::string unusable_reason(const RotorCoordinates& r, double coast_s, double max_usable_sigma_deg, double max_coast_s);

// The largest 1-sigma of x_0, x_1c, x_1s over the three angles, and which ("pitch x_1s"): NaN counts as largest.
struct WorstSigma {
  double sigma_deg = 0.0;
  const char* what = "";
};
WorstSigma worst_sigma(const RotorCoordinates& r);

}  // namespace rsms::rotor_state
