#include "components/rotor_state/rotor_state_stage.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "components/rotor_state/rotor_coordinates.hpp"
#include "platform/dds/wire_names.hpp"

namespace rsms::rotor_state {

namespace {

// The core's statuses are the wire's, in the wire's order (blade_filter.hpp): the cast is the mapping.
static_assert(static_cast<int>(SampleStatus::kValid) == rsms::sample_status::VALID &&
              static_cast<int>(SampleStatus::kRecovered) == rsms::sample_status::RECOVERED &&
              static_cast<int>(SampleStatus::kDegraded) == rsms::sample_status::DEGRADED &&
              static_cast<int>(SampleStatus::kInvalid) == rsms::sample_status::INVALID &&
              static_cast<int>(SampleStatus::kMissing) == rsms::sample_status::MISSING);
SampleStatus from_wire(rsms::sample_status::SampleStatus s) { return static_cast<SampleStatus>(s); }

BladeSample to_filter(const rsms::BladeState& s) {
  BladeSample b;
  b.time = std::chrono::nanoseconds(s.trigger_time_ns());
  // Unwrapped: the revolution count carries the turns, so the azimuth grows without a jump at the 1/rev pulse.
  b.azimuth_rad = (360.0 * s.revolution() + s.azimuth_deg()) * std::numbers::pi / 180.0;
  b.status = from_wire(s.status());
  b.value_deg = {s.flap_deg(), s.lag_deg(), s.pitch_deg()};
  b.sigma_deg = {s.sigma_flap_deg(), s.sigma_lag_deg(), s.sigma_pitch_deg()};
  return b;
}

rsms::Coordinate to_wire(const CoordinateEstimate& c) {
  rsms::Coordinate w;
  w.value_deg(c.value_deg);
  w.rate_deg_s(c.rate_deg_s);
  w.sigma_deg(c.sigma_deg);
  w.rate_sigma_deg_s(c.rate_sigma_deg_s);
  return w;
}

rsms::MultiBladeCoordinates to_wire(const MultiBladeCoordinates& z) {
  rsms::MultiBladeCoordinates w;
  w.collective(to_wire(z.collective));
  for (int n = 0; n < cyclic_count(z.blades); ++n) {
    w.cyclic_cos().push_back(to_wire(z.cyclic_cos[static_cast<std::size_t>(n)]));
    w.cyclic_sin().push_back(to_wire(z.cyclic_sin[static_cast<std::size_t>(n)]));
  }
  w.has_differential(z.has_differential);
  w.differential(to_wire(z.differential));
  return w;
}

// The largest sigma of x_0, x_1c, x_1s over the angles, and which.
struct WorstSigma {
  double sigma_deg = 0.0;
  const char* what = "";
};
WorstSigma worst_sigma(const RotorCoordinates& r) {
  static const char* const kNames[kAngleCount][3] = {{"flap x_0", "flap x_1c", "flap x_1s"},
                                                     {"lag x_0", "lag x_1c", "lag x_1s"},
                                                     {"pitch x_0", "pitch x_1c", "pitch x_1s"}};
  WorstSigma w;
  for (int a = 0; a < kAngleCount; ++a) {
    const auto& z = r.angles[static_cast<std::size_t>(a)];
    const double s[3] = {z.collective.sigma_deg, z.cyclic_cos[0].sigma_deg, z.cyclic_sin[0].sigma_deg};
    for (int k = 0; k < 3; ++k) {
      // Two blades have no cyclic: only x_0 (and x_d) there.
      if (k > 0 && cyclic_count(z.blades) == 0) continue;
      if (s[k] > w.sigma_deg || !std::isfinite(s[k])) w = {s[k], kNames[a][k]};
    }
  }
  return w;
}

}  // namespace

RotorStateStage::RotorStateStage(const BladeFilterParameters& filter, const RotorStateStageOptions& options)
    : filter_(filter), options_(options) {
  const auto refuse = [](const char* name, double value, const char* bound) {
    std::ostringstream m;
    m << "rotor-state stage: " << name << " = " << value << " is out of bounds (" << bound << ")";
    throw std::invalid_argument(m.str());
  };
  if (options.blade_count < kMinBlades || options.blade_count > kMaxBlades)
    refuse("blade_count", options.blade_count, "2..7");
  if (options.blade_id >= options.blade_count) refuse("blade_id", options.blade_id, "below blade_count");
  if (!(options.max_coast_s > 0.0)) refuse("max_coast_s", options.max_coast_s, "> 0");
  if (!(options.max_usable_sigma_deg > 0.0)) refuse("max_usable_sigma_deg", options.max_usable_sigma_deg, "> 0");
}

rsms::RotorState RotorStateStage::process(const rsms::BladeState& sample, std::int64_t utc_ns,
                                          bool clock_synchronised) {
  if (sample.blade_id() != options_.blade_id) {
    throw std::invalid_argument("rotor-state stage: BladeState of blade " + std::to_string(sample.blade_id()) +
                                ", this stage estimates from blade " + std::to_string(options_.blade_id));
  }
  const BladeSample in = to_filter(sample);
  const SampleOutcome outcome = filter_.add(in);

  rsms::RotorState out;
  out.rotor_id(0);
  out.seq_no(sample.seq_no());
  out.revolution(sample.revolution());
  out.k(sample.k());
  out.trigger_time_ns(sample.trigger_time_ns());
  out.trigger_utc_ns(utc_ns);
  out.clock_synchronised(clock_synchronised);
  out.estimate(rsms::rotor_estimate::SINGLE_BLADE_ESTIMATE);
  out.blade_count(static_cast<std::uint16_t>(options_.blade_count));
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
    out.flap(to_wire(r.angles[kFlap]));
    out.lag(to_wire(r.angles[kLag]));
    out.pitch(to_wire(r.angles[kPitch]));
    // Blade 0's azimuth at the trigger from the sample's own (exact, no rounding of the unwrapped turns).
    double psi_deg = std::fmod(sample.azimuth_deg() - 360.0 * options_.blade_id / options_.blade_count, 360.0);
    if (psi_deg < 0.0) psi_deg += 360.0;
    out.azimuth_deg(psi_deg);
    out.rpm(r.omega_rad_s * 60.0 / (2.0 * std::numbers::pi));
    const double coast = filter_.coast_time_s(at);
    c.coast_time_s(coast);
    const WorstSigma worst = worst_sigma(r);
    if (worst.sigma_deg > options_.max_usable_sigma_deg || !std::isfinite(worst.sigma_deg)) {
      status = rsms::sample_status::INVALID;
      reason << worst.what << " sigma " << worst.sigma_deg << " deg above " << options_.max_usable_sigma_deg;
    } else if (coast > options_.max_coast_s) {
      status = rsms::sample_status::INVALID;
      reason << "coasted " << coast << " s, above " << options_.max_coast_s << " s";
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
