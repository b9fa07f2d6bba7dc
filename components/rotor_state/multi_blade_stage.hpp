#pragma once
// The rotor-state stage with every blade measured (issue 18 item 2): the BladeStates of B blades in, one RotorState per
// trigger out, the exact B-blade transform of the B blade filters predicted to the trigger (estimate
// MULTI_BLADE_TRANSFORM). Pure: no DDS, no clock, no I/O, as the single-blade stage (rotor_state_stage.hpp), whose
// statuses it keeps, taken over the blades: MISSING until every blade's filter has taken a sample; INVALID when an
// x_0, x_1c or x_1s sigma exceeds max_usable_sigma or a blade has coasted beyond max_coast; RECOVERED when a blade's
// sample was gated out; DEGRADED when a blade's sample was MISSING, INVALID, DEGRADED or absent; else VALID.
//
// One trigger generator triggers every blade at the same instant (seq_no): a trigger's state is made when its B
// BladeStates are in, or, when a later trigger's BladeState arrives first, with the absent blades coasting (their
// filters take a MISSING sample at the trigger: one RotorState per trigger, never one skipped).
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "components/rotor_state/blade_filter.hpp"
#include "components/rotor_state/multi_blade_transform.hpp"
#include "rsms_idl/BladeState.h"
#include "rsms_idl/RotorState.h"

namespace rsms::rotor_state {

struct MultiBladeStageOptions {
  int blade_count = 5;                  // B, 2..7: blade_id 0..B-1, blade b at psi + 2 pi b / B
  double max_coast_s = 1.0;             // > 0
  double max_usable_sigma_deg = 0.125;  // > 0
};

class MultiBladeStage {
 public:
  // Throws std::invalid_argument naming the option, its value and its bound (and the filter's, for its parameters).
  MultiBladeStage(const BladeFilterParameters& filter, const MultiBladeStageOptions& options);

  // One BladeState; 360 revolution + azimuth_deg is the blade's own unwrapped azimuth (psi + 2 pi b / B). Returns the
  // RotorState of a trigger whose B BladeStates are now in, or of the earlier trigger this one supersedes; nullopt
  // while the trigger is incomplete. A blade_id not below B, or a second BladeState of a blade for the trigger, is
  // refused (std::invalid_argument). host_latency_ns is left 0.
  std::optional<rsms::RotorState> process(const rsms::BladeState& sample, std::int64_t utc_ns, bool clock_synchronised);

  const BladeFilter& filter(int blade) const { return filters_.at(static_cast<std::size_t>(blade)); }

 private:
  rsms::RotorState complete(std::int64_t utc_ns, bool clock_synchronised);

  MultiBladeStageOptions options_;
  std::vector<BladeFilter> filters_;
  std::array<std::optional<rsms::BladeState>, kMaxBlades> pending_{};
  std::optional<std::uint64_t> pending_seq_;
  std::int64_t pending_utc_ns_ = 0;
  bool pending_synchronised_ = false;
};

}  // namespace rsms::rotor_state
