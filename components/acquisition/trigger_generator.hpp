#pragma once
// TriggerGenerator (paper §4.2): from 1/rev pulse times, measure each revolution's period and issue N
// triggers per revolution at the nominal azimuths psi_k = psi_0 + 360 k / N deg.
//
// Pure logic with injected time: every call takes the current time; nothing sleeps or reads a clock. The Asio
// shell arms a timer at next_event_time(), and on expiry calls poll(now) until it returns nothing; on a pulse
// at t it calls poll(t) the same way first, then on_pulse(t). Calls must come in non-decreasing time order.
//
// Rotor model: the azimuth since the revolution's anchor (its 1/rev pulse) is taken as
//   theta(tau) = omega_a tau + alpha tau^2 / 2
// and trigger k is placed where theta reaches the nominal azimuth. The predictor supplies omega_a and alpha:
//  - kOnePeriodBehind (the paper): alpha = 0, omega = 2 pi / (last measured period).
//  - kTrend: the mean angular rate over a revolution equals the rate at its mid-time when the acceleration is
//    constant, so alpha is the slope of (mid-time, mean rate) over the last periods. It is used only when three
//    successive slope estimates agree (a ramp); otherwise (a step, noise, too little history) the predictor
//    falls back to alpha = 0, i.e. to the paper's scheme. A trend that would more than halve the rate within
//    two revolutions is not a rotor's either (noisy periods): alpha = 0 then too. Three estimates are what tell a step
//    in the middle of a revolution (slopes 0, +, +) from a ramp (+, +, +).
//
// Outlier pulse: a pulse is placed in the revolution its time rounds to, counted in reference periods (the
// median of the last measured ones) from the last pulse that fitted, and it times that revolution only if it
// lies within pulse_outlier_fraction of a period of where the reference puts it. An outlier (an early or late pulse, a
// glitch) still confirms that the rotor turned, so the revolution count stays the rotor's, but it is never measured as
// a period: the revolution it starts is timed from the prediction and its triggers flagged, and the next good pulse is
// measured against the last good one. One displaced pulse therefore cannot collapse the period (LLR-ACQ-025). Three
// pulses in a row that do not fit mean the reference is off (it was a displaced pulse itself, or the rotor changed
// speed): the third is taken as fitting and becomes the reference (counted in relocks).
//
// Lost pulse: the k = 0 trigger of the next revolution is due when the pulse is; if the pulse has not come by
// then plus a small wait, that revolution is extrapolated from the prediction and its triggers flagged. A
// pulse arriving within the first half of an extrapolated revolution re-anchors it (a late pulse; remaining
// triggers unflagged; the k already issued are never issued again). At most max_extrapolated_revolutions consecutive
// revolutions are extrapolated; then triggers stop (state kStopped) until the next pulse.
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>

namespace rsms::acquisition {

enum class PeriodPredictor { kOnePeriodBehind, kTrend };

struct TriggerGeneratorConfig {
  int triggers_per_rev = 7;  // N, 1..255
  double psi0_deg = 0.0;     // azimuth of k = 0 after the 1/rev pulse, [0, 360/N)
  PeriodPredictor predictor = PeriodPredictor::kTrend;
  int max_extrapolated_revolutions = 2;  // consecutive revolutions without a pulse before stopping, >= 0
  double pulse_wait_fraction = 0.001;    // wait for a late pulse before extrapolating, fraction of period
  // A pulse further than this fraction of a period from its predicted time is an outlier, (0, 0.5). A 1/rev
  // sensor's jitter is microseconds; a 10 % speed step moves the next pulse by less than 0.1.
  double pulse_outlier_fraction = 0.15;
  // Trend acceptance: slope estimates must agree within abs + rel * |slope| (rad/s^2).
  double trend_tolerance_abs_rad_s2 = 0.05;
  double trend_tolerance_rel = 0.25;
};

// Returns an empty string if `config` is usable, else what is wrong, with the value and its bound.
std::string validate(const TriggerGeneratorConfig& config);

struct Trigger {
  std::uint64_t seq_no = 0;          // 0, 1, 2, ... over the generator's life
  std::uint32_t revolution = 0;      // revolution count since start (revolution 0 is the first, unmeasured one)
  std::uint16_t k = 0;               // 0..N-1
  std::chrono::nanoseconds time{0};  // when the trigger fires
  double azimuth_deg = 0.0;          // nominal psi_k
  bool extrapolated = false;         // timed without this revolution's 1/rev pulse
};

enum class TriggerState {
  kAcquiring,      // waiting for the pulses that give a first period
  kRunning,        // revolution anchored on a real pulse
  kExtrapolating,  // revolution anchored on a predicted (missing) pulse
  kStopped,        // too many missing pulses: no triggers until the next pulse
};
const char* to_string(TriggerState state);

struct TriggerCounters {
  std::uint64_t pulses = 0;           // pulses given to on_pulse()
  std::uint64_t pulses_spurious = 0;  // ignored: too early to be a revolution, or a second outlier for one
  std::uint64_t pulses_outlier = 0;   // counted a revolution but too far from the prediction to time it
  std::uint64_t pulses_late = 0;      // arrived after their revolution had been started by extrapolation
  std::uint64_t pulses_missing = 0;   // revolutions extrapolated through to their end without a pulse
  std::uint64_t revolutions_extrapolated = 0;
  std::uint64_t triggers = 0;
  std::uint64_t triggers_extrapolated = 0;
  std::uint64_t triggers_skipped = 0;  // planned but not issued: the next pulse came first (period shrank > 1/N)
  std::uint64_t stops = 0;             // times the generator entered kStopped
  std::uint64_t relocks = 0;           // pulses taken as the new reference after misfits in a row
};

class TriggerGenerator {
 public:
  explicit TriggerGenerator(TriggerGeneratorConfig config = {});  // throws std::invalid_argument if invalid

  // A 1/rev pulse at time t.
  void on_pulse(std::chrono::nanoseconds t);

  // When poll() next has something to do: issue a trigger, or decide to stop. None while acquiring/stopped.
  std::optional<std::chrono::nanoseconds> next_event_time() const;

  // Issues the next trigger if it is due at or before `now`; call until it returns nothing.
  std::optional<Trigger> poll(std::chrono::nanoseconds now);

  TriggerState state() const { return state_; }
  const TriggerCounters& counters() const { return counters_; }
  const TriggerGeneratorConfig& config() const { return config_; }
  // The rotor speed the current revolution is timed with (rad/s at its anchor), 0 while acquiring.
  double predicted_rate_rad_s() const { return omega_anchor_; }

 private:
  struct RateSample {
    double t_mid_s;     // mid-time of the measured interval, seconds
    double rate_rad_s;  // mean angular rate over it
  };
  void start_revolution(std::chrono::nanoseconds anchor, bool virtual_anchor);
  void accept_pulse(std::chrono::nanoseconds t);  // a pulse that times its revolution
  void on_pulse_while_timing(std::chrono::nanoseconds t);
  void measure_afresh(std::chrono::nanoseconds t);  // from the pulse at t, untriggered until the next
  void reschedule_from(std::chrono::nanoseconds anchor);
  void record_period(std::chrono::nanoseconds from, std::chrono::nanoseconds to, std::uint32_t revolutions);
  double predicted_alpha() const;
  double reference_period_s() const;
  std::chrono::nanoseconds extrapolated_anchor() const;  // of revolution_, started without its pulse
  std::chrono::nanoseconds offset_to_azimuth(double theta_rad) const;
  std::chrono::nanoseconds due_time() const;  // of trigger next_k_ (next_k_ == N: next revolution's k = 0)

  TriggerGeneratorConfig config_;
  TriggerState state_ = TriggerState::kAcquiring;
  TriggerCounters counters_{};
  std::uint64_t next_seq_ = 0;
  std::uint32_t revolution_ = 0;
  int next_k_ = 0;
  int consecutive_virtual_ = 0;
  std::chrono::nanoseconds anchor_{0};  // start of the current revolution (pulse or predicted pulse)
  bool have_real_pulse_ = false;
  std::chrono::nanoseconds last_real_pulse_{0};
  std::uint32_t last_real_revolution_ = 0;
  double omega_anchor_ = 0.0;                                  // rad/s at anchor_
  double alpha_ = 0.0;                                         // rad/s^2 over the current revolution
  std::optional<std::chrono::nanoseconds> last_trigger_time_;  // of the last trigger issued
  bool current_pulse_seen_ = false;  // the current revolution's pulse came (as its anchor or as an outlier)
  bool next_pulse_seen_ = false;     // the next revolution's pulse came early, as an outlier
  int consecutive_misfits_ = 0;      // outlier or spurious pulses since the last pulse that fitted
  static constexpr int kMisfitsToRelock = 3;
  static constexpr int kHistory = 4;
  RateSample history_[kHistory]{};
  int history_size_ = 0;
};

}  // namespace rsms::acquisition
