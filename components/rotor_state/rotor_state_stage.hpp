#pragma once
// The rotor-state stage of the data path on wire values: one BladeState of the measured blade in, exactly one
// RotorState of its trigger out, the single-blade estimate of a rotor of B blades under the identical-blades
// assumption (the exact B-blade transform needs every blade's BladeState: a later slice of issue 18). Pure: no DDS,
// no clock (the trigger's UTC time and the host time are arguments), no I/O. The rotor-state component moves these
// values between the bus and this stage.
//
// Status (idl/RotorState.idl, docs/README.md "Status"): MISSING until the filter has taken a sample; INVALID while
// an x_0, x_1c or x_1s sigma of any angle exceeds max_usable_sigma_deg (not converged yet, or coasted that far) or
// the coast exceeds max_coast_s; else RECOVERED when this trigger's sample was gated out (a spike: its prediction
// stands in), DEGRADED when it was MISSING, INVALID or DEGRADED (the filter coasts, or the sample was monocular);
// else VALID.
#include <cstdint>

#include "components/rotor_state/blade_filter.hpp"
#include "rsms_idl/BladeState.h"
#include "rsms_idl/RotorState.h"

namespace rsms::rotor_state {

// RotorStateConfig::stage_options() gives the thresholds from the parameter table (these initialisers are not the
// defaults).
struct RotorStateStageOptions {
  int blade_count = 5;                  // B of the rotor, 2..7
  std::uint16_t blade_id = 0;           // the measured blade, below B
  double max_coast_s = 1.0;             // > 0
  double max_usable_sigma_deg = 0.125;  // > 0
};

class RotorStateStage {
 public:
  // Throws std::invalid_argument naming the option, its value and its bound (and the filter's, for its parameters).
  RotorStateStage(const BladeFilterParameters& filter, const RotorStateStageOptions& options);

  // One BladeState -> the RotorState of its trigger. A BladeState of another blade than the measured one is not
  // this stage's: std::invalid_argument. `utc_ns` is the trigger instant in UTC. host_latency_ns is left 0: the
  // component sets it as it writes.
  rsms::RotorState process(const rsms::BladeState& sample, std::int64_t utc_ns, bool clock_synchronised);

  const BladeFilter& filter() const noexcept { return filter_; }
  std::uint16_t blade_id() const noexcept { return options_.blade_id; }

 private:
  BladeFilter filter_;
  RotorStateStageOptions options_;
};

}  // namespace rsms::rotor_state
