// The blade filter on synthetic BladeState streams (blade_stream.hpp): error within its own sigma in trimmed
// flight at the paper's noise, prediction to any instant, coasting, the spike gate, a cyclic step and an rpm ramp.
// The numbers each test measures are printed ("[ numbers ]") for components/rotor_state/docs/README.md.
#include "components/rotor_state/blade_filter.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "components/rotor_state/rotor_coordinates.hpp"
#include "components/rotor_state/rotor_state_config.hpp"
#include "tests/components/rotor_state/blade_stream.hpp"
#include "tests/support/requirement_tag.hpp"

namespace {

using namespace rsms::rotor_state;
using namespace rsms::rotor_state::testing;

BladeFilterParameters defaults() { return RotorStateConfig().filter_parameters(); }

// The single-blade estimate (five-blade rotor, blade 0) at the filter's last sample.
RotorCoordinates estimate(const BladeFilter& f, std::chrono::nanoseconds t) {
  return single_blade_estimate(f, t, 0, 5);
}

// x_0, x_1c, x_1s of one angle: estimate, sigma and truth (identical blades: the flight's coefficients).
struct FirstCoordinates {
  std::array<double, 3> value, sigma, truth;
};
FirstCoordinates first_coordinates(const RotorCoordinates& r, const Flight& f, int angle, double t) {
  const auto& z = r.angles[static_cast<std::size_t>(angle)];
  const Harmonics& h = f.motion(angle, t);
  return {{z.collective.value_deg, z.cyclic_cos[0].value_deg, z.cyclic_sin[0].value_deg},
          {z.collective.sigma_deg, z.cyclic_cos[0].sigma_deg, z.cyclic_sin[0].sigma_deg},
          {h.mean, h.c1, h.s1}};
}

struct ErrorStats {
  double sum_sq = 0.0, sum_sq_normalised = 0.0, max_abs = 0.0;
  int count = 0, beyond_4_sigma = 0;
  void add(double error, double sigma) {
    sum_sq += error * error;
    sum_sq_normalised += (error / sigma) * (error / sigma);
    max_abs = std::max(max_abs, std::abs(error));
    beyond_4_sigma += std::abs(error) > 4.0 * sigma ? 1 : 0;
    ++count;
  }
  double rms() const { return std::sqrt(sum_sq / count); }
  double rms_normalised() const { return std::sqrt(sum_sq_normalised / count); }
};

const char* kAngleNames[] = {"flap", "lag", "pitch"};
const char* kCoordinateNames[] = {"x0", "x1c", "x1s"};

// Runs a flight for `duration_s` and collects the error of x_0, x_1c, x_1s of every angle after `settle_s`.
std::array<std::array<ErrorStats, 3>, kAngleCount> trimmed_errors(const Flight& flight, double duration_s,
                                                                  double settle_s, std::uint64_t seed,
                                                                  BladeFilter& filter) {
  std::mt19937_64 rng(seed);
  std::array<std::array<ErrorStats, 3>, kAngleCount> stats{};
  for (int j = 0;; ++j) {
    const BladeSample s = sample_at(flight, j, rng);
    const double t = seconds(s.time);
    if (t > duration_s) break;
    filter.add(s);
    if (t < settle_s) continue;
    const RotorCoordinates r = estimate(filter, s.time);
    for (int a = 0; a < kAngleCount; ++a) {
      const auto c = first_coordinates(r, flight, a, t);
      for (int k = 0; k < 3; ++k)
        stats[static_cast<std::size_t>(a)][static_cast<std::size_t>(k)].add(
            c.value[static_cast<std::size_t>(k)] - c.truth[static_cast<std::size_t>(k)],
            c.sigma[static_cast<std::size_t>(k)]);
    }
  }
  return stats;
}

}  // namespace

TEST(BladeFilter, TrimmedFlightErrorIsWithinItsOwnSigmaAtThePapersNoise) {
  RSMS_VERIFIES("LLR-ROT-021", "HLR-RSF-003");
  // 0.05 and 0.1 px centroid noise (sigma doubled), 7 and 61 triggers per revolution, 60 s of trimmed flight.
  for (const double noise_scale : {1.0, 2.0}) {
    for (const int n : {7, 61}) {
      Flight flight;
      flight.triggers_per_rev = n;
      for (auto& s : flight.sigma_deg) s *= noise_scale;
      BladeFilter filter(defaults());
      const auto stats = trimmed_errors(flight, 60.0, 3.0, 7 + static_cast<std::uint64_t>(n), filter);
      EXPECT_EQ(filter.gated(), 0u) << n;
      for (int a = 0; a < kAngleCount; ++a) {
        for (int k = 0; k < 3; ++k) {
          const ErrorStats& e = stats[static_cast<std::size_t>(a)][static_cast<std::size_t>(k)];
          std::printf("[ numbers ] trimmed %.2f px N=%d %s %s: rms %.4f max %.4f deg, rms/sigma %.2f, >4 sigma %d/%d\n",
                      0.05 * noise_scale, n, kAngleNames[a], kCoordinateNames[k], e.rms(), e.max_abs,
                      e.rms_normalised(), e.beyond_4_sigma, e.count);
          // Right within its own sigma: the error's RMS no larger than the sigma (the process noise, sized for
          // manoeuvres, makes the sigma somewhat larger in steady flight, not three times), hardly anything
          // beyond 4 sigma, and the worst error inside half the accuracy requirement (HLR-ACC-001: 0.5 deg).
          EXPECT_GT(e.rms_normalised(), 0.33) << kAngleNames[a] << " " << kCoordinateNames[k] << " N=" << n;
          EXPECT_LT(e.rms_normalised(), 1.1) << kAngleNames[a] << " " << kCoordinateNames[k] << " N=" << n;
          EXPECT_LE(e.beyond_4_sigma, e.count / 1000) << kAngleNames[a] << " " << kCoordinateNames[k];
          EXPECT_LT(e.max_abs, 0.25) << kAngleNames[a] << " " << kCoordinateNames[k] << " N=" << n;
        }
      }
    }
  }
}

TEST(BladeFilter, PredictsToAnyInstantWithItsCovariance) {
  RSMS_VERIFIES("LLR-ROT-022", "HLR-RSF-001");
  Flight flight;
  std::mt19937_64 rng(3);
  BladeFilter filter(defaults());
  EXPECT_THROW(filter.predict(to_ns(0.0)), std::invalid_argument);  // nothing yet
  ErrorStats value_error[kAngleCount], rate_error[kAngleCount];
  for (int j = 0; j < 7 * 293 / 60 * 20; ++j) {
    const BladeSample s = sample_at(flight, j, rng);
    filter.add(s);
    if (seconds(s.time) < 3.0) continue;
    const BladePrediction at_sample = filter.predict(s.time);
    // Between this trigger and the next (a control loop's instants), and two trigger periods ahead.
    const double period = 60.0 / (flight.rpm * flight.triggers_per_rev);
    for (const double ahead : {0.25, 0.5, 0.75, 2.0}) {
      const double t = seconds(s.time) + ahead * period;
      const BladePrediction p = filter.predict(to_ns(t));
      EXPECT_NEAR(p.azimuth_rad, flight.azimuth(t), 1e-6);  // times are whole nanoseconds: 3e-8 rad each
      for (int a = 0; a < kAngleCount; ++a) {
        const auto i = static_cast<std::size_t>(a);
        value_error[a].add(p.angles[i].value_deg - flight.truth(a, t), std::sqrt(p.angles[i].covariance(0, 0)));
        rate_error[a].add(p.angles[i].rate_deg_s - flight.truth_rate(a, t), std::sqrt(p.angles[i].covariance(1, 1)));
        // Further ahead, less certain (the coefficients' covariance grows; the angle's with it, on average).
        EXPECT_GT(p.coast_time_s, at_sample.coast_time_s);
      }
    }
    EXPECT_THROW(filter.predict(s.time - std::chrono::nanoseconds(1)), std::invalid_argument);
  }
  for (int a = 0; a < kAngleCount; ++a) {
    std::printf(
        "[ numbers ] prediction %s: angle rms %.4f max %.4f deg (rms/sigma %.2f), rate rms %.3f deg/s "
        "(rms/sigma %.2f)\n",
        kAngleNames[a], value_error[a].rms(), value_error[a].max_abs, value_error[a].rms_normalised(),
        rate_error[a].rms(), rate_error[a].rms_normalised());
    EXPECT_LT(value_error[a].rms_normalised(), 1.5) << kAngleNames[a];
    EXPECT_LT(rate_error[a].rms_normalised(), 1.5) << kAngleNames[a];
    EXPECT_LE(value_error[a].beyond_4_sigma, value_error[a].count / 1000) << kAngleNames[a];
  }
}

TEST(BladeFilter, CoastsThroughMissingAndInvalidSamplesAndSaysForHowLong) {
  RSMS_VERIFIES("LLR-ROT-023", "HLR-RSF-002");
  Flight flight;
  std::mt19937_64 rng(5);
  BladeFilter filter(defaults());
  std::chrono::nanoseconds last_taken{0};
  double sigma_before = 0.0, previous_sigma = 0.0, sigma_at_end = 0.0;
  int coasted = 0;
  for (int j = 0;; ++j) {
    BladeSample s = sample_at(flight, j, rng);
    const double t = seconds(s.time);
    if (t > 8.0) break;
    // 5.0 .. 6.0 s: the camera stalls (MISSING), then the sample is INVALID until 6.5 s.
    const bool stalled = t >= 5.0 && t < 6.5;
    if (stalled) {
      s.status = t < 6.0 ? SampleStatus::kMissing : SampleStatus::kInvalid;
      s.value_deg.fill(std::nan(""));
    }
    const SampleOutcome outcome = filter.add(s);
    const auto r = estimate(filter, s.time);
    const double sigma = r.angles[kFlap].cyclic_cos[0].sigma_deg;
    if (stalled) {
      ++coasted;
      EXPECT_EQ(outcome, SampleOutcome::kCoasted);
      EXPECT_NEAR(filter.coast_time_s(s.time), seconds(s.time - last_taken), 1e-12);
      EXPECT_GT(sigma, previous_sigma);  // grows at every trigger of the coast
      // Still right within its (growing) sigma.
      const auto c = first_coordinates(r, flight, kFlap, t);
      for (int k = 0; k < 3; ++k) EXPECT_LT(std::abs(c.value[k] - c.truth[k]), 4.0 * c.sigma[k]) << t;
      sigma_at_end = sigma;
    } else {
      EXPECT_EQ(outcome, SampleOutcome::kUpdated) << t;
      EXPECT_EQ(filter.coast_time_s(s.time), 0.0);
      last_taken = s.time;
      if (t < 5.0) sigma_before = sigma;
    }
    previous_sigma = sigma;
  }
  const double coast_end = filter.coast_time_s(last_taken);
  EXPECT_EQ(coast_end, 0.0);
  EXPECT_EQ(filter.coasted(), static_cast<std::uint64_t>(coasted));
  std::printf(
      "[ numbers ] coast 1.5 s: flap x1c sigma %.4f deg before, %.4f deg at the end of the coast, %.4f deg "
      "1.5 s after\n",
      sigma_before, sigma_at_end, previous_sigma);
  EXPECT_GT(sigma_at_end, 1.5 * sigma_before);
  EXPECT_LT(previous_sigma, 1.5 * sigma_before);  // back once the samples are
  // The coast time is reported from the last sample taken: 1.5 s of stall -> about 1.5 s at its last trigger.
  BladeFilter probe(defaults());
  BladeSample first = sample_at(flight, 0, rng);
  probe.add(first);
  BladeSample missing = sample_at(flight, 70, rng);
  missing.status = SampleStatus::kMissing;
  EXPECT_EQ(probe.add(missing), SampleOutcome::kCoasted);
  EXPECT_NEAR(probe.coast_time_s(missing.time), seconds(missing.time - first.time), 1e-12);
  EXPECT_NEAR(probe.predict(missing.time + to_ns(0.5)).coast_time_s, seconds(missing.time - first.time) + 0.5, 1e-9);
}

TEST(BladeFilter, ASpikeIsGatedAndCountedAndDoesNotMoveTheState) {
  RSMS_VERIFIES("LLR-ROT-024", "HLR-RSF-002");
  Flight flight;
  std::mt19937_64 rng(9);
  BladeFilter filter(defaults());
  int j = 0;
  for (; seconds(sample_at(flight, j, rng).time) < 3.0; ++j) {
  }
  rng.seed(9);
  for (int i = 0; i < j; ++i) filter.add(sample_at(flight, i, rng));
  // Spikes a wrong VALID sample could carry: 1 deg on flap, 0.5 deg on pitch, 0.3 deg on lag (each > 10 sigma).
  const std::array<std::array<double, 3>, 3> spikes{{{1.0, 0.0, 0.0}, {0.0, 0.0, 0.5}, {0.0, 0.3, 0.0}}};
  std::uint64_t expected_gated = 0;
  for (const auto& spike : spikes) {
    BladeSample s = sample_at(flight, j++, rng);
    for (int a = 0; a < kAngleCount; ++a)
      s.value_deg[static_cast<std::size_t>(a)] += spike[static_cast<std::size_t>(a)];
    BladeFilter twin = filter;  // the same filter, told the trigger had no data
    BladeSample nothing = s;
    nothing.status = SampleStatus::kMissing;
    EXPECT_EQ(twin.add(nothing), SampleOutcome::kCoasted);
    EXPECT_EQ(filter.add(s), SampleOutcome::kGated);
    ++expected_gated;
    EXPECT_EQ(filter.gated(), expected_gated);
    const auto after = filter.filters_at(s.time);
    const auto untouched = twin.filters_at(s.time);
    for (int a = 0; a < kAngleCount; ++a) {
      const auto i = static_cast<std::size_t>(a);
      EXPECT_EQ(after[i].state(), untouched[i].state()) << a;  // bit for bit
      EXPECT_EQ(after[i].covariance(), untouched[i].covariance()) << a;
    }
    // A few good samples between spikes: isolated spikes never make the filter reacquire.
    for (int i = 0; i < 3; ++i) EXPECT_EQ(filter.add(sample_at(flight, j++, rng)), SampleOutcome::kUpdated);
  }
  EXPECT_EQ(filter.reacquisitions(), 0u);
  // The same 1 deg on an unusable sample is not a spike: it is not looked at.
  BladeSample invalid = sample_at(flight, j++, rng);
  invalid.status = SampleStatus::kInvalid;
  invalid.value_deg[kFlap] += 1.0;
  EXPECT_EQ(filter.add(invalid), SampleOutcome::kCoasted);
  EXPECT_EQ(filter.gated(), expected_gated);
  // A sample older than the filter's time is ignored.
  EXPECT_EQ(filter.add(sample_at(flight, 0, rng)), SampleOutcome::kOutOfOrder);
}

TEST(BladeFilter, TracksAOneDegreeCyclicStepWithBoundedSettlingTime) {
  RSMS_VERIFIES("LLR-ROT-025", "HLR-RSF-003");
  for (const int n : {7, 61}) {
    Flight flight;
    flight.triggers_per_rev = n;
    flight.step_time_s = 5.0;
    flight.after[kFlap].c1 += 1.0;   // the tip-path plane tilts 1 deg forward ...
    flight.after[kPitch].s1 -= 1.0;  // ... after 1 deg of longitudinal cyclic
    std::mt19937_64 rng(11);
    BladeFilter filter(defaults());
    double settled_at = -1.0, worst_after_settling = 0.0;
    for (int j = 0;; ++j) {
      const BladeSample s = sample_at(flight, j, rng);
      const double t = seconds(s.time);
      if (t > 8.0) break;
      filter.add(s);
      if (t < flight.step_time_s) continue;
      const auto r = estimate(filter, s.time);
      const double error = std::max(std::abs(r.angles[kFlap].cyclic_cos[0].value_deg - flight.after[kFlap].c1),
                                    std::abs(r.angles[kPitch].cyclic_sin[0].value_deg - flight.after[kPitch].s1));
      // Settled: within 0.1 deg (the step's 10 %, the desired accuracy) from here to the end.
      if (error > 0.1) {
        settled_at = -1.0;
      } else if (settled_at < 0.0) {
        settled_at = t;
      }
      if (settled_at >= 0.0) worst_after_settling = std::max(worst_after_settling, error);
    }
    const double settling_s = settled_at - flight.step_time_s;
    const double rev_s = 60.0 / flight.rpm;
    std::printf(
        "[ numbers ] 1 deg cyclic step, N=%d: settled within 0.1 deg after %.3f s (%.2f rev); reacquired %d "
        "times, %d samples gated\n",
        n, settling_s, settling_s / rev_s, static_cast<int>(filter.reacquisitions()), static_cast<int>(filter.gated()));
    ASSERT_GE(settled_at, 0.0) << n;
    EXPECT_LT(settling_s, 2.0 * rev_s) << n;  // bounded: two revolutions
    EXPECT_LE(worst_after_settling, 0.1);
    EXPECT_GE(filter.reacquisitions(), 1u) << n;  // the gate let the step in, it did not keep it out
  }
}

TEST(BladeFilter, TracksAOnePercentPerSecondRpmRamp) {
  RSMS_VERIFIES("LLR-ROT-025", "HLR-RSF-003");
  Flight flight;
  flight.ramp_per_s = 0.01;  // 293 -> 322 rpm in 10 s
  BladeFilter filter(defaults());
  std::mt19937_64 rng(13);
  ErrorStats x1c, angle;
  for (int j = 0;; ++j) {
    const BladeSample s = sample_at(flight, j, rng);
    const double t = seconds(s.time);
    if (t > 13.0) break;
    filter.add(s);
    if (t < 3.0) continue;
    const auto c = first_coordinates(estimate(filter, s.time), flight, kFlap, t);
    x1c.add(c.value[1] - c.truth[1], c.sigma[1]);
    // The rotor speed the filter holds places its predictions between triggers.
    const double half = seconds(s.time) + 0.5 * 60.0 / (flight.rpm * flight.triggers_per_rev);
    const BladePrediction p = filter.predict(to_ns(half));
    angle.add(p.angles[kFlap].value_deg - flight.truth(kFlap, half), std::sqrt(p.angles[kFlap].covariance(0, 0)));
    EXPECT_NEAR(p.omega_rad_s, flight.omega(t), 0.001 * flight.omega(t));
  }
  std::printf(
      "[ numbers ] 1 %%/s rpm ramp: flap x1c rms %.4f max %.4f deg (rms/sigma %.2f); flap half a trigger "
      "ahead rms %.4f max %.4f deg (rms/sigma %.2f)\n",
      x1c.rms(), x1c.max_abs, x1c.rms_normalised(), angle.rms(), angle.max_abs, angle.rms_normalised());
  EXPECT_LT(x1c.rms_normalised(), 1.5);
  EXPECT_LT(x1c.max_abs, 0.1);
  EXPECT_LT(angle.rms_normalised(), 1.5);
  EXPECT_EQ(filter.gated(), 0u);
}

TEST(BladeFilter, RefusesParametersOutOfBoundsNamingThem) {
  RSMS_VERIFIES("LLR-ROT-020");
  BladeFilterParameters p = defaults();
  p.gate_chi2 = 0.0;
  try {
    BladeFilter f(p);
    FAIL() << "accepted gate_chi2 = 0";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("gate_chi2 = 0"), std::string::npos) << e.what();
  }
  p = defaults();
  p.harmonics = 5;
  EXPECT_THROW(BladeFilter{p}, std::invalid_argument);
  p = defaults();
  p.reacquire_samples = 9;
  EXPECT_THROW(BladeFilter{p}, std::invalid_argument);
}
