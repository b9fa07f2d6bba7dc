#pragma once
// blade_stream.hpp's samples as the BladeState the estimation component writes (blade 0, nominal azimuth psi_k of
// the trigger, revolution and k), for the stage's and the component's tests.
#include <cmath>

#include "rsms_idl/BladeState.h"
#include "tests/components/rotor_state/blade_stream.hpp"

namespace rsms::rotor_state::testing {

inline rsms::BladeState blade_state_at(const Flight& f, int j, std::mt19937_64& rng) {
  const BladeSample s = sample_at(f, j, rng);
  rsms::BladeState b;
  b.blade_id(0);
  b.seq_no(static_cast<std::uint64_t>(j));
  b.revolution(static_cast<std::uint32_t>(j / f.triggers_per_rev));
  b.k(static_cast<std::uint16_t>(j % f.triggers_per_rev));
  b.azimuth_deg(360.0 * (j % f.triggers_per_rev) / f.triggers_per_rev);
  b.trigger_time_ns(s.time.count());
  b.flap_deg(s.value_deg[kFlap]);
  b.lag_deg(s.value_deg[kLag]);
  b.pitch_deg(s.value_deg[kPitch]);
  b.sigma_flap_deg(s.sigma_deg[kFlap]);
  b.sigma_lag_deg(s.sigma_deg[kLag]);
  b.sigma_pitch_deg(s.sigma_deg[kPitch]);
  b.status(rsms::sample_status::VALID);
  b.disks_used(8);
  b.dropped_disk(' ');
  return b;
}

// The same trigger with no data (a lost frame): MISSING, NaN angles, as the estimation stage writes it.
inline rsms::BladeState missing(rsms::BladeState b) {
  b.status(rsms::sample_status::MISSING);
  b.reason("camera-L: no frame");
  b.flap_deg(std::nan(""));
  b.lag_deg(std::nan(""));
  b.pitch_deg(std::nan(""));
  b.disks_used(0);
  return b;
}

}  // namespace rsms::rotor_state::testing
