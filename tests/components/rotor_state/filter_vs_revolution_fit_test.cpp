// The filter beside the per-revolution least squares RSMS already publishes (RotorHarmonics, harmonics.hpp), on the
// same flights: error in trimmed flight, delay after a cyclic step, behaviour through a drop-out. The numbers are
// printed ("[ numbers ]") for components/rotor_state/docs/README.md.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "components/estimation/harmonics.hpp"
#include "components/rotor_state/rotor_coordinates.hpp"
#include "components/rotor_state/rotor_state_config.hpp"
#include "tests/components/rotor_state/blade_stream.hpp"
#include "tests/support/requirement_tag.hpp"

namespace {

using namespace rsms::rotor_state;
using namespace rsms::rotor_state::testing;

struct Comparison {
  double filter_rms = 0.0, fit_rms = 0.0;            // flap x1c error, trimmed part (before the step)
  double filter_delay_s = -1.0, fit_delay_s = -1.0;  // step to within 0.1 deg for good
  int fit_undetermined = 0;                          // revolutions without a fit (the drop-out)
  double filter_worst_in_dropout_sigma = 0.0;        // worst |error| / sigma while coasting
};

// 7/rev, 0.05 px; trimmed until 10 s, blade stalled (MISSING) 10.0 .. 10.5 s, flap x1c +1 deg at 15 s, end at 20 s.
Comparison fly() {
  Flight flight;
  flight.step_time_s = 15.0;
  flight.after[kFlap].c1 += 1.0;
  std::mt19937_64 rng(17);
  BladeFilter filter(RotorStateConfig().filter_parameters());
  std::vector<rsms::estimation::AzimuthSample> revolution;
  int current_rev = 0;
  double filter_sq = 0.0, fit_sq = 0.0;
  int filter_n = 0, fit_n = 0;
  Comparison run;
  for (int j = 0;; ++j) {
    BladeSample s = sample_at(flight, j, rng);
    const double t = seconds(s.time);
    if (t > 20.0) break;
    const bool stalled = t >= 10.0 && t < 10.5;
    if (stalled) s.status = SampleStatus::kMissing;
    // The per-revolution fit: published when the revolution's last trigger has been seen.
    const int rev = j / flight.triggers_per_rev;
    if (rev != current_rev) {
      const auto fit = rsms::estimation::analyze_revolution(revolution, flight.triggers_per_rev);
      const double end = t;  // available now, at the next revolution's first trigger
      const double truth = flight.motion(kFlap, end - 1e-9).c1;
      if (!fit.determined) {
        ++run.fit_undetermined;
      } else {
        const double error = fit.flap.cos_deg[0] - truth;
        if (end < 10.0 && end > 3.0) {
          fit_sq += error * error;
          ++fit_n;
        }
        if (end > flight.step_time_s) {
          if (std::abs(error) > 0.1)
            run.fit_delay_s = -1.0;
          else if (run.fit_delay_s < 0.0)
            run.fit_delay_s = end - flight.step_time_s;
        }
      }
      revolution.clear();
      current_rev = rev;
    }
    if (!stalled) {
      revolution.push_back({s.azimuth_rad, {s.value_deg[kLag], s.value_deg[kFlap], s.value_deg[kPitch]}});
    }
    filter.add(s);
    if (t < 3.0) continue;
    const auto z = single_blade_estimate(filter, s.time, 0, 5).angles[kFlap].cyclic_cos[0];
    const double error = z.value_deg - flight.motion(kFlap, t).c1;
    if (t < 10.0) {
      filter_sq += error * error;
      ++filter_n;
    }
    if (stalled)
      run.filter_worst_in_dropout_sigma = std::max(run.filter_worst_in_dropout_sigma, std::abs(error) / z.sigma_deg);
    if (t >= flight.step_time_s) {
      if (std::abs(error) > 0.1)
        run.filter_delay_s = -1.0;
      else if (run.filter_delay_s < 0.0)
        run.filter_delay_s = t - flight.step_time_s;
    }
  }
  run.filter_rms = std::sqrt(filter_sq / filter_n);
  run.fit_rms = std::sqrt(fit_sq / fit_n);
  return run;
}

}  // namespace

TEST(FilterVsRevolutionFit, TheFilterIsAsRightInTrimAndFasterAfterAStepAndRidesThroughADropOut) {
  RSMS_VERIFIES("LLR-ROT-026", "HLR-RSF-003");
  const Comparison run = fly();
  std::printf(
      "[ numbers ] flap x1c, 7/rev, 0.05 px: trimmed rms filter %.4f deg (every trigger), per-revolution fit "
      "%.4f deg (once per revolution); 1 deg step to within 0.1 deg: filter %.3f s, fit %.3f s; 0.5 s "
      "drop-out: fit undetermined for %d revolutions, filter worst %.2f sigma while coasting\n",
      run.filter_rms, run.fit_rms, run.filter_delay_s, run.fit_delay_s, run.fit_undetermined,
      run.filter_worst_in_dropout_sigma);
  const double rev_s = 60.0 / 293.0;
  EXPECT_LT(run.filter_rms, 1.2 * run.fit_rms);
  ASSERT_GE(run.filter_delay_s, 0.0);
  ASSERT_GE(run.fit_delay_s, 0.0);
  EXPECT_LT(run.filter_delay_s, run.fit_delay_s);
  EXPECT_GE(run.fit_delay_s, rev_s);  // a fit waits for its revolution to end
  EXPECT_GE(run.fit_undetermined, 2);
  EXPECT_LT(run.filter_worst_in_dropout_sigma, 4.0);
}
