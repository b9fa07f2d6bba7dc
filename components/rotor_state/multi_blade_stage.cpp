#include "components/rotor_state/multi_blade_stage.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>

#include "components/rotor_state/rotor_coordinates.hpp"
#include "components/rotor_state/rotor_state_wire.hpp"
#include "platform/dds/wire_names.hpp"

namespace rsms::rotor_state {

MultiBladeStage::MultiBladeStage(const BladeFilterParameters& filter, const MultiBladeStageOptions& options)
    : options_(options) {
  check_stage_options("multi-blade stage", options.blade_count, options.max_coast_s, options.max_usable_sigma_deg);
  filters_.assign(static_cast<std::size_t>(options.blade_count), BladeFilter(filter));
}

std::optional<rsms::RotorState> MultiBladeStage::process(const rsms::BladeState& sample, std::int64_t utc_ns,
                                                         bool clock_synchronised) {
  const int b = sample.blade_id();
  if (b >= options_.blade_count) {
    throw std::invalid_argument("multi-blade stage: BladeState of blade " + std::to_string(b) + ", not below " +
                                std::to_string(options_.blade_count) + " blades");
  }
  std::optional<rsms::RotorState> out;
  if (pending_seq_ && sample.seq_no() != *pending_seq_) {
    if (sample.seq_no() < *pending_seq_) return std::nullopt;  // a late sample of a trigger already made: not taken
    out = complete(pending_utc_ns_, pending_synchronised_);    // superseded: the absent blades coast
  }
  auto& slot = pending_[static_cast<std::size_t>(b)];
  if (slot) {
    throw std::invalid_argument("multi-blade stage: a second BladeState of blade " + std::to_string(b) +
                                " for trigger " + std::to_string(sample.seq_no()));
  }
  slot = sample;
  pending_seq_ = sample.seq_no();
  pending_utc_ns_ = utc_ns;
  pending_synchronised_ = clock_synchronised;
  const bool all_in = std::all_of(pending_.begin(), pending_.begin() + options_.blade_count,
                                  [](const auto& s) { return s.has_value(); });
  if (all_in) {
    // Only one state per call: a superseded trigger cannot also complete this one (B >= 2, this is its first blade).
    out = complete(utc_ns, clock_synchronised);
  }
  return out;
}

rsms::RotorState MultiBladeStage::complete(std::int64_t utc_ns, bool clock_synchronised) {
  const int blades = options_.blade_count;
  // A present blade's BladeState gives the trigger: its time, counters and blade 0's azimuth.
  const rsms::BladeState* any = nullptr;
  int any_blade = 0;
  for (int b = 0; b < blades && any == nullptr; ++b)
    if (pending_[static_cast<std::size_t>(b)]) {
      any = &*pending_[static_cast<std::size_t>(b)];
      any_blade = b;
    }
  const rsms::BladeState trigger = *any;
  const double psi_deg = blade_zero_azimuth_deg(trigger.azimuth_deg(), any_blade, blades);
  const double offset_deg = trigger.azimuth_deg() - psi_deg;  // blade any_blade's own azimuth less blade 0's

  rsms::RotorState out =
      rotor_state_of_trigger(trigger, utc_ns, clock_synchronised, rsms::rotor_estimate::MULTI_BLADE_TRANSFORM, blades);
  out.azimuth_deg(psi_deg);

  // The first blade that makes the state RECOVERED (gated) and DEGRADED (coasting or monocular), and why.
  std::string gated_reason, degraded_reason;
  bool all_started = true;
  std::chrono::nanoseconds at{0};
  std::uint64_t gated = 0;
  for (int b = 0; b < blades; ++b) {
    auto& slot = pending_[static_cast<std::size_t>(b)];
    rsms::BladeState s;
    if (slot) {
      s = *slot;
    } else {  // absent: a MISSING sample at the trigger, at this blade's own azimuth
      s = trigger;
      s.blade_id(static_cast<std::uint16_t>(b));
      s.status(rsms::sample_status::MISSING);
      s.azimuth_deg(trigger.azimuth_deg() - offset_deg + 360.0 * b / blades);
    }
    BladeFilter& f = filters_[static_cast<std::size_t>(b)];
    const SampleOutcome outcome = f.add(to_filter(s));
    const bool taken = outcome == SampleOutcome::kUpdated || outcome == SampleOutcome::kReacquired;
    at = std::max(at, std::chrono::nanoseconds(s.trigger_time_ns()));
    rsms::BladeContribution c;
    c.blade_id(static_cast<std::uint16_t>(b));
    c.blade_status(s.status());
    c.updated(taken);
    c.gated(outcome == SampleOutcome::kGated);
    c.coast_time_s(f.started() ? f.coast_time_s(std::chrono::nanoseconds(s.trigger_time_ns())) : 0.0);
    out.blades().push_back(c);
    if (f.updated() + f.reacquisitions() == 0) all_started = false;
    gated += f.gated();
    if (c.gated() && gated_reason.empty())
      gated_reason = "blade " + std::to_string(b) + " sample gated out: prediction";
    if (!c.gated() && (!taken || s.status() == rsms::sample_status::DEGRADED) && degraded_reason.empty()) {
      degraded_reason = "blade " + std::to_string(b) + " " + (slot ? dds::to_string(s.status()) : "no BladeState");
    }
    slot.reset();
  }
  pending_seq_.reset();
  out.gated_samples(static_cast<std::uint32_t>(gated));

  std::ostringstream reason;
  rsms::sample_status::SampleStatus status = rsms::sample_status::VALID;
  if (!all_started) {
    status = rsms::sample_status::MISSING;
    reason << "not every blade has given a usable BladeState yet";
  } else {
    std::vector<BladePrediction> predictions;
    double coast = 0.0;
    for (const auto& f : filters_) {
      predictions.push_back(f.predict(at));
      coast = std::max(coast, f.coast_time_s(at));
    }
    const RotorCoordinates r = multi_blade_estimate(predictions, psi_deg * std::numbers::pi / 180.0);
    set_coordinates(out, r);
    const std::string unusable = unusable_reason(r, coast, options_.max_usable_sigma_deg, options_.max_coast_s);
    if (!unusable.empty()) {
      status = rsms::sample_status::INVALID;
      reason << unusable;
    } else if (!gated_reason.empty()) {
      status = rsms::sample_status::RECOVERED;
      reason << gated_reason;
    } else if (!degraded_reason.empty()) {
      status = rsms::sample_status::DEGRADED;
      reason << degraded_reason;
    }
  }
  out.status(status);
  out.reason(reason.str());
  return out;
}

}  // namespace rsms::rotor_state
