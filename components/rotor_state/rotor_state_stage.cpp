#include "components/rotor_state/rotor_state_stage.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "components/rotor_state/rotor_coordinates.hpp"
#include "components/rotor_state/rotor_state_wire.hpp"
#include "platform/dds/wire_names.hpp"

namespace rsms::rotor_state {

RotorStateStage::RotorStateStage(const BladeFilterParameters& filter, const RotorStateStageOptions& options)
    : filter_(filter), options_(options) {
  check_stage_options("rotor-state stage", options.blade_count, options.max_coast_s, options.max_usable_sigma_deg);
  if (options.blade_id >= options.blade_count)
    refuse_option("rotor-state stage", "blade_id", options.blade_id, "below blade_count");
}

rsms::RotorState RotorStateStage::process(const rsms::BladeState& sample, std::int64_t utc_ns,
                                          bool clock_synchronised) {
  if (sample.blade_id() != options_.blade_id) {
    throw std::invalid_argument("rotor-state stage: BladeState of blade " + std::to_string(sample.blade_id()) +
                                ", this stage estimates from blade " + std::to_string(options_.blade_id));
  }
  const BladeSample in = to_filter(sample);
  const SampleOutcome outcome = filter_.add(in);

  rsms::RotorState out = rotor_state_of_trigger(sample, utc_ns, clock_synchronised,
                                                rsms::rotor_estimate::SINGLE_BLADE_ESTIMATE, options_.blade_count);
  out.gated_samples(static_cast<std::uint32_t>(filter_.gated()));

  const bool taken = outcome == SampleOutcome::kUpdated || outcome == SampleOutcome::kReacquired;
  const bool gated = outcome == SampleOutcome::kGated;
  const std::chrono::nanoseconds at = in.time;  // the state at the trigger
  rsms::BladeContribution c;
  c.blade_id(sample.blade_id());
  c.blade_status(sample.status());
  c.updated(taken);
  c.gated(gated);

  std::ostringstream reason;
  rsms::sample_status::SampleStatus status = rsms::sample_status::VALID;
  if (filter_.updated() + filter_.reacquisitions() == 0 || outcome == SampleOutcome::kOutOfOrder) {
    status = rsms::sample_status::MISSING;
    reason << (outcome == SampleOutcome::kOutOfOrder ? "BladeState older than the filter's time (ignored)"
                                                     : "no usable BladeState yet");
    out.azimuth_deg(sample.azimuth_deg());
    c.coast_time_s(outcome == SampleOutcome::kOutOfOrder ? 0.0 : filter_.coast_time_s(at));
  } else {
    const RotorCoordinates r = single_blade_estimate(filter_, at, options_.blade_id, options_.blade_count);
    set_coordinates(out, r);
    out.azimuth_deg(blade_zero_azimuth_deg(sample.azimuth_deg(), options_.blade_id, options_.blade_count));
    const double coast = filter_.coast_time_s(at);
    c.coast_time_s(coast);
    const std::string unusable = unusable_reason(r, coast, options_.max_usable_sigma_deg, options_.max_coast_s);
    if (!unusable.empty()) {
      status = rsms::sample_status::INVALID;
      reason << unusable;
    } else if (gated) {
      status = rsms::sample_status::RECOVERED;
      reason << "blade " << sample.blade_id() << " sample gated out (" << filter_.gated() << " so far): prediction";
    } else if (!taken || sample.status() == rsms::sample_status::DEGRADED) {
      status = rsms::sample_status::DEGRADED;
      reason << "blade " << sample.blade_id() << " " << dds::to_string(sample.status());
      if (!taken) reason << ", coasting " << coast << " s";
    }
  }
  out.blades().push_back(c);
  out.status(status);
  out.reason(reason.str());
  return out;
}

}  // namespace rsms::rotor_state
