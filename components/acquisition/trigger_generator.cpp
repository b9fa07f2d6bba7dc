#include "components/acquisition/trigger_generator.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace rsms::acquisition {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kDegToRad = std::numbers::pi / 180.0;

using std::chrono::nanoseconds;

double seconds(std::chrono::nanoseconds t) { return static_cast<double>(t.count()) * 1e-9; }

}  // namespace

std::string validate(const TriggerGeneratorConfig& c) {
  std::ostringstream why;
  if (c.triggers_per_rev < 1 || c.triggers_per_rev > 255) {
    why << "triggers_per_rev = " << c.triggers_per_rev << " is outside 1..255";
  } else if (!(c.psi0_deg >= 0.0 && c.psi0_deg < 360.0 / c.triggers_per_rev)) {
    why << "psi0_deg = " << c.psi0_deg << " is outside [0, " << 360.0 / c.triggers_per_rev << ")";
  } else if (c.max_extrapolated_revolutions < 0 || c.max_extrapolated_revolutions > 1000) {
    why << "max_extrapolated_revolutions = " << c.max_extrapolated_revolutions << " is outside 0..1000";
  } else if (!(c.pulse_wait_fraction >= 0.0 && c.pulse_wait_fraction < 0.5 / c.triggers_per_rev)) {
    why << "pulse_wait_fraction = " << c.pulse_wait_fraction << " is outside [0, " << 0.5 / c.triggers_per_rev
        << ") (half a trigger spacing)";
  } else if (!(c.pulse_outlier_fraction > 0.0 && c.pulse_outlier_fraction < 0.5)) {
    why << "pulse_outlier_fraction = " << c.pulse_outlier_fraction << " is outside (0, 0.5)";
  } else if (!(c.trend_tolerance_abs_rad_s2 >= 0.0) || !(c.trend_tolerance_rel >= 0.0)) {
    why << "trend tolerances must be >= 0 (abs = " << c.trend_tolerance_abs_rad_s2
        << ", rel = " << c.trend_tolerance_rel << ")";
  }
  return why.str();
}

const char* to_string(TriggerState state) {
  switch (state) {
    case TriggerState::kAcquiring:
      return "ACQUIRING";
    case TriggerState::kRunning:
      return "RUNNING";
    case TriggerState::kExtrapolating:
      return "EXTRAPOLATING";
    case TriggerState::kStopped:
      return "STOPPED";
  }
  return "?";
}

TriggerGenerator::TriggerGenerator(TriggerGeneratorConfig config) : config_(config) {
  if (const std::string why = validate(config_); !why.empty()) {
    throw std::invalid_argument("TriggerGeneratorConfig: " + why);
  }
}

void TriggerGenerator::record_period(std::chrono::nanoseconds from, std::chrono::nanoseconds to,
                                     std::uint32_t revolutions) {
  const double dt = seconds(to - from);
  if (dt <= 0.0 || revolutions == 0) return;
  if (history_size_ == kHistory) {
    std::move(history_ + 1, history_ + kHistory, history_);
    --history_size_;
  }
  history_[history_size_++] = {seconds(from) + 0.5 * dt, kTwoPi * revolutions / dt};
}

double TriggerGenerator::predicted_alpha() const {
  if (config_.predictor != PeriodPredictor::kTrend || history_size_ < kHistory) return 0.0;
  double slope[kHistory - 1];
  double lo = 1e300, hi = -1e300, mag = 0.0, sum = 0.0;
  for (int i = 0; i + 1 < kHistory; ++i) {
    slope[i] = (history_[i + 1].rate_rad_s - history_[i].rate_rad_s) / (history_[i + 1].t_mid_s - history_[i].t_mid_s);
    lo = std::min(lo, slope[i]);
    hi = std::max(hi, slope[i]);
    mag = std::max(mag, std::abs(slope[i]));
    sum += slope[i];
  }
  // A ramp gives equal slopes; a step gives 0, +, + or +, +, 0 (it looks like a ramp over two periods only).
  if (hi - lo > config_.trend_tolerance_abs_rad_s2 + config_.trend_tolerance_rel * mag) return 0.0;
  return sum / (kHistory - 1);
}

void TriggerGenerator::reschedule_from(std::chrono::nanoseconds anchor) {
  anchor_ = anchor;
  const RateSample& last = history_[history_size_ - 1];
  const double reference_rate = kTwoPi / reference_period_s();
  if (std::abs(last.rate_rad_s / reference_rate - 1.0) > config_.pulse_outlier_fraction) {
    // The last period is far from the median of the recent ones (jittered pulses, not a rotor): time with the
    // median. A real speed step of 10 % stays inside the bound and is followed at once.
    alpha_ = 0.0;
    omega_anchor_ = reference_rate;
    return;
  }
  alpha_ = predicted_alpha();
  omega_anchor_ = last.rate_rad_s + alpha_ * (seconds(anchor) - last.t_mid_s);
  // A deceleration that would more than halve the rate within two revolutions (omega^2 + 2 alpha theta <
  // omega^2 / 4 at theta = 4 pi) is noise, not a rotor: keep the measured rate. It also keeps the quadratic
  // of offset_to_azimuth() solvable over the revolution, so the trigger times increase with k.
  if (!(omega_anchor_ > 0.0) || omega_anchor_ * omega_anchor_ * 0.75 + 2.0 * alpha_ * 2.0 * kTwoPi <= 0.0) {
    alpha_ = 0.0;
    omega_anchor_ = last.rate_rad_s;
  }
}

void TriggerGenerator::start_revolution(std::chrono::nanoseconds anchor, bool virtual_anchor) {
  next_k_ = 0;
  state_ = virtual_anchor ? TriggerState::kExtrapolating : TriggerState::kRunning;
  current_pulse_seen_ = !virtual_anchor || next_pulse_seen_;
  next_pulse_seen_ = false;
  reschedule_from(anchor);
}

std::chrono::nanoseconds TriggerGenerator::extrapolated_anchor() const {
  // Where the prediction puts the pulse of revolution_ (just counted), held within pulse_outlier_fraction of where the
  // reference period counted from the last pulse that fitted puts it: predicted periods that are off (jitter) must not
  // add up over extrapolated revolutions until the triggers run a revolution ahead of the rotor.
  const double reference_s = reference_period_s();
  const double revolutions = static_cast<double>(revolution_ - last_real_revolution_);
  const auto reference = last_real_pulse_ + std::chrono::nanoseconds(std::llround(revolutions * reference_s * 1e9));
  const auto bound = std::chrono::nanoseconds(std::llround(config_.pulse_outlier_fraction * reference_s * 1e9));
  return std::clamp(anchor_ + offset_to_azimuth(kTwoPi), reference - bound, reference + bound);
}

std::chrono::nanoseconds TriggerGenerator::offset_to_azimuth(double theta) const {
  double tau = theta / omega_anchor_;
  if (alpha_ != 0.0) {
    const double disc = omega_anchor_ * omega_anchor_ + 2.0 * alpha_ * theta;
    if (disc > 0.0) tau = 2.0 * theta / (omega_anchor_ + std::sqrt(disc));  // stable root of the quadratic
  }
  return std::chrono::nanoseconds(std::llround(tau * 1e9));
}

std::chrono::nanoseconds TriggerGenerator::due_time() const {
  const double psi0 = config_.psi0_deg * kDegToRad;
  const int n = config_.triggers_per_rev;
  if (next_k_ < n) return anchor_ + offset_to_azimuth(psi0 + kTwoPi * next_k_ / n);
  // The next revolution's k = 0: when its pulse is expected, plus a short wait for a late pulse (none if that
  // pulse already came early: the revolution will be timed from the prediction anyway).
  if (next_pulse_seen_) return anchor_ + offset_to_azimuth(kTwoPi + psi0);
  const auto period = offset_to_azimuth(kTwoPi);
  const auto wait =
      std::chrono::nanoseconds(std::llround(config_.pulse_wait_fraction * static_cast<double>(period.count())));
  return anchor_ + offset_to_azimuth(kTwoPi + psi0) + wait;
}

std::optional<std::chrono::nanoseconds> TriggerGenerator::next_event_time() const {
  if (state_ != TriggerState::kRunning && state_ != TriggerState::kExtrapolating) return std::nullopt;
  return due_time();
}

void TriggerGenerator::on_pulse(std::chrono::nanoseconds t) {
  ++counters_.pulses;
  switch (state_) {
    case TriggerState::kStopped: {
      // Resume: the rotor may have changed a lot while stopped, so measure afresh (one revolution untriggered).
      // The revolutions missed are counted in reference periods from the last pulse that fitted.
      const auto turns = std::llround(seconds(t - last_real_pulse_) / reference_period_s());
      revolution_ = std::max(revolution_ + 1, last_real_revolution_ + static_cast<std::uint32_t>(std::max(1LL, turns)));
      measure_afresh(t);
      return;
    }
    case TriggerState::kAcquiring:
      if (!have_real_pulse_) {
        have_real_pulse_ = true;
        last_real_pulse_ = t;
        last_real_revolution_ = revolution_;
        return;
      }
      if (t <= last_real_pulse_) {
        ++counters_.pulses_spurious;
        return;
      }
      ++revolution_;
      accept_pulse(t);
      start_revolution(t, false);
      return;
    case TriggerState::kRunning:
    case TriggerState::kExtrapolating:
      on_pulse_while_timing(t);
      return;
  }
}

void TriggerGenerator::measure_afresh(std::chrono::nanoseconds t) {
  history_size_ = 0;
  state_ = TriggerState::kAcquiring;
  anchor_ = t;
  have_real_pulse_ = true;
  last_real_pulse_ = t;
  last_real_revolution_ = revolution_;
  current_pulse_seen_ = next_pulse_seen_ = false;
  consecutive_misfits_ = 0;
}

void TriggerGenerator::accept_pulse(std::chrono::nanoseconds t) {
  record_period(last_real_pulse_, t, revolution_ - last_real_revolution_);
  last_real_pulse_ = t;
  last_real_revolution_ = revolution_;
  consecutive_virtual_ = 0;
  consecutive_misfits_ = 0;
}

double TriggerGenerator::reference_period_s() const {
  // The median of the measured periods: one displaced pulse moves a single period, never the median.
  double rates[kHistory];
  for (int i = 0; i < history_size_; ++i) {  // insertion sort: at most four values
    int j = i;
    for (; j > 0 && rates[j - 1] > history_[i].rate_rad_s; --j) rates[j] = rates[j - 1];
    rates[j] = history_[i].rate_rad_s;
  }
  const int h = history_size_;
  const double median = h % 2 == 1 ? rates[h / 2] : 0.5 * (rates[h / 2 - 1] + rates[h / 2]);
  return kTwoPi / median;
}

void TriggerGenerator::on_pulse_while_timing(std::chrono::nanoseconds t) {
  // Which revolution the pulse starts: the one its time rounds to, counted in reference periods from the last
  // pulse that fitted. Only a revolution whose pulse has not come yet can take it: the current one if it was
  // started by extrapolation, else the next.
  const double turns = seconds(t - last_real_pulse_) / reference_period_s();
  const std::uint32_t first_open = current_pulse_seen_ ? revolution_ + 1 : revolution_;
  const auto rounded = last_real_revolution_ + static_cast<std::uint32_t>(std::max(0LL, std::llround(turns)));
  const std::uint32_t revolution = std::clamp(rounded, first_open, revolution_ + 1);
  const bool for_current = revolution == revolution_;
  const double deviation = turns - static_cast<double>(revolution - last_real_revolution_);
  const bool fits = std::abs(deviation) <= config_.pulse_outlier_fraction;
  // Misfits in a row mean the reference itself is off (the last pulse that fitted was displaced, or the rotor
  // changed speed): this one is taken as fitting, and becomes the reference.
  const bool relock = !fits && ++consecutive_misfits_ >= kMisfitsToRelock;
  if (relock) ++counters_.relocks;
  if (!relock && rounded < first_open) {
    ++counters_.pulses_spurious;  // a second pulse within a revolution
    return;
  }
  if (!fits && !relock) {
    if (!for_current && next_pulse_seen_) {
      ++counters_.pulses_spurious;  // the next revolution's pulse already came
      return;
    }
    // The rotor turned: count the revolution, but time it from the prediction.
    ++counters_.pulses_outlier;
    if (for_current) {
      ++counters_.pulses_late;
      current_pulse_seen_ = true;
      consecutive_virtual_ = 0;  // the pulse sensor is alive
    } else {
      next_pulse_seen_ = true;
    }
    return;
  }
  if (for_current) {
    // The pulse of the revolution already started by extrapolation: re-anchor it on the real pulse.
    ++counters_.pulses_late;
    accept_pulse(t);
    state_ = TriggerState::kRunning;
    current_pulse_seen_ = true;
    reschedule_from(t);
    return;
  }
  if (state_ == TriggerState::kExtrapolating && !current_pulse_seen_) ++counters_.pulses_missing;
  counters_.triggers_skipped += static_cast<std::uint64_t>(config_.triggers_per_rev - next_k_);
  ++revolution_;
  accept_pulse(t);
  start_revolution(t, false);
}

std::optional<Trigger> TriggerGenerator::poll(std::chrono::nanoseconds now) {
  if (state_ != TriggerState::kRunning && state_ != TriggerState::kExtrapolating) return std::nullopt;
  const int n = config_.triggers_per_rev;
  const auto due = due_time();
  if (due > now) return std::nullopt;
  if (next_k_ == n) {
    // The pulse did not come, or came as an outlier: extrapolate one more revolution, or stop.
    if (state_ == TriggerState::kExtrapolating && !current_pulse_seen_) ++counters_.pulses_missing;
    if (!next_pulse_seen_) {
      if (consecutive_virtual_ >= config_.max_extrapolated_revolutions) {
        state_ = TriggerState::kStopped;
        ++counters_.stops;
        return std::nullopt;
      }
      ++consecutive_virtual_;
    }
    ++revolution_;
    ++counters_.revolutions_extrapolated;
    start_revolution(extrapolated_anchor(), true);
  }
  Trigger trig;
  trig.seq_no = next_seq_++;
  trig.revolution = revolution_;
  trig.k = static_cast<std::uint16_t>(next_k_);
  trig.time = std::max(due, due_time());  // a speculative k = 0 fires after its wait, not in the past
  // Trigger times never decrease (LLR-ACQ-010); by construction they increase, this only makes it certain.
  if (last_trigger_time_ && trig.time <= *last_trigger_time_) trig.time = *last_trigger_time_ + nanoseconds(1);
  last_trigger_time_ = trig.time;
  trig.azimuth_deg = config_.psi0_deg + 360.0 * next_k_ / n;
  trig.extrapolated = state_ == TriggerState::kExtrapolating;
  ++next_k_;
  ++counters_.triggers;
  if (trig.extrapolated) ++counters_.triggers_extrapolated;
  return trig;
}

}  // namespace rsms::acquisition
