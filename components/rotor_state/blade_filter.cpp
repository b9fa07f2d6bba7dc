#include "components/rotor_state/blade_filter.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace rsms::rotor_state {

namespace {

using std::chrono::nanoseconds;

double seconds(nanoseconds d) { return std::chrono::duration<double>(d).count(); }

void require(bool ok, const char* name, double value, const char* bound) {
  if (!ok) {
    std::ostringstream message;
    message << "blade filter: " << name << " = " << value << " is out of bounds (" << bound << ")";
    throw std::invalid_argument(message.str());
  }
}

HarmonicFilterParameters angle_parameters(const BladeFilterParameters& p, int angle) {
  HarmonicFilterParameters a;
  a.harmonics = p.harmonics;
  a.process_noise_deg2_s3 = p.process_noise_deg2_s3[static_cast<std::size_t>(angle)];
  a.model_sigma_deg = p.model_sigma_deg[static_cast<std::size_t>(angle)];
  a.initial_sigma_deg = p.initial_sigma_deg;
  a.initial_rate_sigma_deg_s = p.initial_rate_sigma_deg_s;
  return a;
}

const BladeFilterParameters& checked(const BladeFilterParameters& p) {
  require(std::isfinite(p.gate_chi2) && p.gate_chi2 > 0.0, "gate_chi2", p.gate_chi2, "> 0");
  require(p.reacquire_samples >= 2 && p.reacquire_samples <= 8, "reacquire_samples", p.reacquire_samples, "2..8");
  require(std::isfinite(p.reacquire_sigma_deg) && p.reacquire_sigma_deg > 0.0, "reacquire_sigma_deg",
          p.reacquire_sigma_deg, "> 0");
  return p;
}

bool finite_angles(const BladeSample& s) {
  for (int a = 0; a < kAngleCount; ++a) {
    const auto i = static_cast<std::size_t>(a);
    if (!std::isfinite(s.value_deg[i]) || !std::isfinite(s.sigma_deg[i]) || s.sigma_deg[i] < 0.0) return false;
  }
  return std::isfinite(s.azimuth_rad);
}

}  // namespace

bool is_usable(SampleStatus status) {
  return status == SampleStatus::kValid || status == SampleStatus::kRecovered || status == SampleStatus::kDegraded;
}

BladeFilter::BladeFilter(const BladeFilterParameters& parameters)
    : parameters_(checked(parameters)),
      filters_{HarmonicFilter(angle_parameters(parameters, kFlap)), HarmonicFilter(angle_parameters(parameters, kLag)),
               HarmonicFilter(angle_parameters(parameters, kPitch))} {}

void BladeFilter::advance_to(nanoseconds t) {
  if (last_time_) {
    const double dt = seconds(t - *last_time_);
    for (auto& f : filters_) f.predict(dt);
  } else {
    first_time_ = t;
  }
  last_time_ = t;
}

bool BladeFilter::passes_gate(const BladeSample& s) const {
  double d2 = 0.0;
  for (int a = 0; a < kAngleCount; ++a) {
    const auto i = static_cast<std::size_t>(a);
    const auto nu = filters_[i].innovation(s.azimuth_rad, s.value_deg[i], s.sigma_deg[i]);
    d2 += nu.value_deg * nu.value_deg / nu.variance_deg2;
  }
  return d2 <= parameters_.gate_chi2;
}

void BladeFilter::take(const BladeSample& s, double age_s) {
  for (int a = 0; a < kAngleCount; ++a) {
    const auto i = static_cast<std::size_t>(a);
    filters_[i].update(s.azimuth_rad, s.value_deg[i], s.sigma_deg[i], age_s);
  }
}

SampleOutcome BladeFilter::add(const BladeSample& s) {
  if (last_time_ && s.time < *last_time_) return SampleOutcome::kOutOfOrder;
  if (last_time_ && s.time > *last_time_ && std::isfinite(s.azimuth_rad) && s.azimuth_rad > last_azimuth_rad_) {
    omega_rad_s_ = (s.azimuth_rad - last_azimuth_rad_) / seconds(s.time - *last_time_);
  }
  advance_to(s.time);
  if (std::isfinite(s.azimuth_rad)) last_azimuth_rad_ = s.azimuth_rad;
  if (!is_usable(s.status) || !finite_angles(s)) {
    ++coasted_;
    return SampleOutcome::kCoasted;
  }
  const bool passed = passes_gate(s);
  const int window = 2 * parameters_.reacquire_samples - 1;
  if (recent_count_ == window) {
    std::move(recent_.begin() + 1, recent_.begin() + window, recent_.begin());
    --recent_count_;
  }
  recent_[static_cast<std::size_t>(recent_count_++)] = Recent{s, !passed};
  if (passed) {
    take(s, 0.0);
    last_taken_time_ = s.time;
    ++updated_;
    return SampleOutcome::kUpdated;
  }
  ++gated_;
  int gated_in_window = 0;
  for (int i = 0; i < recent_count_; ++i) gated_in_window += recent_[static_cast<std::size_t>(i)].gated ? 1 : 0;
  if (gated_in_window < parameters_.reacquire_samples) return SampleOutcome::kGated;
  // This many is the rotor, not a spike: open the coefficients up and take the window's gated samples, oldest
  // first, each as measured at its own time (age: how long before now).
  for (auto& f : filters_) f.inflate(parameters_.reacquire_sigma_deg);
  for (int i = 0; i < recent_count_; ++i) {
    Recent& r = recent_[static_cast<std::size_t>(i)];
    if (!r.gated) continue;
    take(r.sample, seconds(s.time - r.sample.time));
    r.gated = false;
  }
  last_taken_time_ = s.time;
  ++reacquisitions_;
  return SampleOutcome::kReacquired;
}

double BladeFilter::azimuth_at(nanoseconds t) const {
  if (!last_time_ || t < *last_time_) {
    throw std::invalid_argument("blade filter: prediction before the last sample (or before any sample)");
  }
  return last_azimuth_rad_ + omega_rad_s_ * seconds(t - *last_time_);
}

std::array<HarmonicFilter, kAngleCount> BladeFilter::filters_at(nanoseconds t) const {
  azimuth_at(t);  // the preconditions
  std::array<HarmonicFilter, kAngleCount> out = filters_;
  for (auto& f : out) f.predict(seconds(t - *last_time_));
  return out;
}

double BladeFilter::coast_time_s(nanoseconds t) const {
  return seconds(t - (last_taken_time_ ? *last_taken_time_ : first_time_));
}

BladePrediction BladeFilter::predict(nanoseconds t) const {
  BladePrediction p;
  p.time = t;
  p.azimuth_rad = azimuth_at(t);
  p.omega_rad_s = omega_rad_s_;
  const auto filters = filters_at(t);
  for (int a = 0; a < kAngleCount; ++a) {
    const auto i = static_cast<std::size_t>(a);
    p.angles[i] = filters[i].evaluate(p.azimuth_rad, omega_rad_s_);
  }
  p.coast_time_s = coast_time_s(t);
  return p;
}

}  // namespace rsms::rotor_state
