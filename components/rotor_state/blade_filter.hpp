#pragma once
// The state estimate of one blade: a HarmonicFilter per angle (flap, lag, pitch) fed by every BladeState of that
// blade, with what makes it ride through a real data stream (docs/README.md "The filter"):
//  - every sample, usable or not, moves the filter's time to the trigger's; a usable one (VALID, RECOVERED,
//    DEGRADED) then updates the three angles with its own 1-sigma, a MISSING or INVALID one does not (the
//    filter coasts and its covariance grows; coast_time() says for how long);
//  - a usable sample whose joint innovation d^2 = sum over the angles of nu^2 / S exceeds the chi-square gate
//    (3 degrees of freedom) is gated out and counted: the state does not move;
//  - reacquire_samples gated samples among the last 2 reacquire_samples - 1 usable ones are not a spike but a
//    real change (a cyclic step; "in a row" would miss one, as a step in x_1c leaves the samples near psi = 90 deg
//    inside the gate): the coefficients' variance is inflated by reacquire_sigma_deg and the gated samples of
//    that window are taken, oldest first;
//  - the rotor speed is the azimuth advance over the time between the last two samples (trigger azimuths and
//    times, which MISSING records carry too); it places predict()'s azimuth and the angles' rates.
// Time is an argument (std::chrono), never a clock read.
#include <array>
#include <chrono>
#include <cstdint>
#include <optional>

#include "components/rotor_state/harmonic_filter.hpp"

namespace rsms::rotor_state {

// The sample-status scheme of BladeState (idl/BladeState.idl), in the core's own words and in its order (the
// rotor-state stage casts one to the other).
enum class SampleStatus { kValid, kRecovered, kDegraded, kInvalid, kMissing };

// VALID, RECOVERED and DEGRADED carry angles that may be used.
bool is_usable(SampleStatus status);

inline constexpr int kAngleCount = 3;
enum Angle : int { kFlap = 0, kLag = 1, kPitch = 2 };

struct BladeFilterParameters {
  int harmonics = 2;
  std::array<double, kAngleCount> process_noise_deg2_s3{1.0, 1.0, 1.0};  // flap, lag, pitch
  std::array<double, kAngleCount> model_sigma_deg{0.01, 0.01, 0.01};
  double initial_sigma_deg = 20.0;
  double initial_rate_sigma_deg_s = 10.0;
  double gate_chi2 = 25.0;           // > 0: d^2 above this gates the sample out
  int reacquire_samples = 3;         // 2..8: this many gated among the last 2 n - 1 usable samples: a real change
  double reacquire_sigma_deg = 2.0;  // > 0
};

// One BladeState as the filter sees it.
struct BladeSample {
  std::chrono::nanoseconds time{0};  // trigger instant, host steady clock
  double azimuth_rad = 0.0;          // this blade's azimuth at the trigger, unwrapped (continuous over revolutions)
  SampleStatus status = SampleStatus::kMissing;
  std::array<double, kAngleCount> value_deg{};  // flap, lag, pitch
  std::array<double, kAngleCount> sigma_deg{};
};

enum class SampleOutcome {
  kUpdated,     // usable and taken
  kGated,       // usable, failed the gate: counted, state unchanged
  kReacquired,  // gated, and the reacquire_samples-th of its window: taken with the window's gated ones
  kCoasted,     // MISSING or INVALID (or a usable sample with a non-finite angle or sigma): time update only
  kOutOfOrder,  // older than the filter's time: ignored
};

// The blade at one instant: each angle with its rate and covariance, and how long the filter has coasted.
struct BladePrediction {
  std::chrono::nanoseconds time{0};
  double azimuth_rad = 0.0;
  double omega_rad_s = 0.0;
  std::array<AngleEstimate, kAngleCount> angles{};
  double coast_time_s = 0.0;  // since the last sample the filter took (its first sample: since then)
};

class BladeFilter {
 public:
  // Throws std::invalid_argument naming the parameter, its value and its bound.
  explicit BladeFilter(const BladeFilterParameters& parameters);

  SampleOutcome add(const BladeSample& sample);

  bool started() const noexcept { return last_time_.has_value(); }  // at least one sample seen
  // The state at t (>= the last sample's time; std::invalid_argument before it or before any sample).
  BladePrediction predict(std::chrono::nanoseconds t) const;
  // The three angles' filters advanced to t (same preconditions): what the single-blade estimate is made of.
  std::array<HarmonicFilter, kAngleCount> filters_at(std::chrono::nanoseconds t) const;
  double azimuth_at(std::chrono::nanoseconds t) const;  // last azimuth + Omega (t - last time)
  double omega_rad_s() const noexcept { return omega_rad_s_; }
  double coast_time_s(std::chrono::nanoseconds t) const;

  std::uint64_t updated() const noexcept { return updated_; }
  std::uint64_t gated() const noexcept { return gated_; }
  std::uint64_t reacquisitions() const noexcept { return reacquisitions_; }
  std::uint64_t coasted() const noexcept { return coasted_; }

 private:
  bool passes_gate(const BladeSample& s) const;
  void take(const BladeSample& s, double age_s);
  void advance_to(std::chrono::nanoseconds t);

  BladeFilterParameters parameters_;
  std::array<HarmonicFilter, kAngleCount> filters_;
  std::optional<std::chrono::nanoseconds> last_time_;  // the filters' time: the last sample's trigger
  double last_azimuth_rad_ = 0.0;
  double omega_rad_s_ = 0.0;
  std::optional<std::chrono::nanoseconds> last_taken_time_;  // the last sample taken (coast time)
  std::chrono::nanoseconds first_time_{0};
  // The last 2 reacquire_samples - 1 usable samples, oldest first; `gated` false once taken or when it passed.
  struct Recent {
    BladeSample sample;
    bool gated = false;
  };
  std::array<Recent, 15> recent_{};
  int recent_count_ = 0;
  std::uint64_t updated_ = 0, gated_ = 0, reacquisitions_ = 0, coasted_ = 0;
};

}  // namespace rsms::rotor_state
