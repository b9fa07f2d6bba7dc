#include "components/rotor_state/rotor_state_wire.hpp"

#include <chrono>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace rsms::rotor_state {

namespace {

// The core's statuses are the wire's, in the wire's order (blade_filter.hpp): the cast is the mapping.
static_assert(static_cast<int>(SampleStatus::kValid) == rsms::sample_status::VALID &&
              static_cast<int>(SampleStatus::kRecovered) == rsms::sample_status::RECOVERED &&
              static_cast<int>(SampleStatus::kDegraded) == rsms::sample_status::DEGRADED &&
              static_cast<int>(SampleStatus::kInvalid) == rsms::sample_status::INVALID &&
              static_cast<int>(SampleStatus::kMissing) == rsms::sample_status::MISSING);
SampleStatus from_wire(rsms::sample_status::SampleStatus s) { return static_cast<SampleStatus>(s); }

rsms::Coordinate to_wire(const CoordinateEstimate& c) {
  rsms::Coordinate w;
  w.value_deg(c.value_deg);
  w.rate_deg_s(c.rate_deg_s);
  w.sigma_deg(c.sigma_deg);
  w.rate_sigma_deg_s(c.rate_sigma_deg_s);
  return w;
}

}  // namespace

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

rsms::RotorState rotor_state_of_trigger(const rsms::BladeState& trigger, std::int64_t utc_ns, bool clock_synchronised,
                                        rsms::rotor_estimate::RotorEstimate estimate, int blade_count) {
  rsms::RotorState out;
  out.rotor_id(0);
  out.seq_no(trigger.seq_no());
  out.revolution(trigger.revolution());
  out.k(trigger.k());
  out.trigger_time_ns(trigger.trigger_time_ns());
  out.trigger_utc_ns(utc_ns);
  out.clock_synchronised(clock_synchronised);
  out.estimate(estimate);
  out.blade_count(static_cast<std::uint16_t>(blade_count));
  return out;
}

void set_coordinates(rsms::RotorState& out, const RotorCoordinates& r) {
  out.flap(to_wire(r.angles[kFlap]));
  out.lag(to_wire(r.angles[kLag]));
  out.pitch(to_wire(r.angles[kPitch]));
  out.rpm(r.omega_rad_s * 60.0 / (2.0 * std::numbers::pi));
}

double blade_zero_azimuth_deg(double blade_azimuth_deg, int blade, int blades) {
  // Exact from the sample's own azimuth: no rounding of the unwrapped turns.
  double psi_deg = std::fmod(blade_azimuth_deg - 360.0 * blade / blades, 360.0);
  if (psi_deg < 0.0) psi_deg += 360.0;
  return psi_deg;
}

void refuse_option(const char* stage, const char* name, double value, const char* bound) {
  std::ostringstream m;
  m << stage << ": " << name << " = " << value << " is out of bounds (" << bound << ")";
  throw std::invalid_argument(m.str());
}

void check_stage_options(const char* stage, int blade_count, double max_coast_s, double max_usable_sigma_deg) {
  if (blade_count < kMinBlades || blade_count > kMaxBlades) refuse_option(stage, "blade_count", blade_count, "2..7");
  if (!(max_coast_s > 0.0)) refuse_option(stage, "max_coast_s", max_coast_s, "> 0");
  if (!(max_usable_sigma_deg > 0.0)) refuse_option(stage, "max_usable_sigma_deg", max_usable_sigma_deg, "> 0");
}

std::string unusable_reason(const RotorCoordinates& r, double coast_s, double max_usable_sigma_deg,
                            double max_coast_s) {
  std::ostringstream reason;
  const WorstSigma worst = worst_sigma(r);
  if (worst.sigma_deg > max_usable_sigma_deg || !std::isfinite(worst.sigma_deg)) {
    reason << worst.what << " sigma " << worst.sigma_deg << " deg above " << max_usable_sigma_deg;
  } else if (coast_s > max_coast_s) {
    reason << "coasted " << coast_s << " s, above " << max_coast_s << " s";
  }
  return reason.str();
}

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

}  // namespace rsms::rotor_state
