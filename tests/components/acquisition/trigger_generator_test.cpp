// TriggerGenerator against a simulated rotor: true azimuth as a function of time (piecewise constant angular
// acceleration), 1/rev pulses where the azimuth crosses 0, and the true azimuth at each trigger compared with
// its nominal psi_k. Time is injected; nothing sleeps.
#include "components/acquisition/trigger_generator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <iostream>
#include <map>
#include <numbers>
#include <random>
#include <set>
#include <sstream>
#include <vector>

#include "tests/support/requirement_tag.hpp"

namespace {

using namespace rsms::acquisition;
using std::chrono::nanoseconds;
constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kNominalRpm = 293.0;
constexpr double kNominalRate = kNominalRpm / 60.0 * kTwoPi;  // rad/s

// A rotor whose angular rate is piecewise linear in time.
class SimulatedRotor {
 public:
  SimulatedRotor(double rate_rad_s, double theta0_rad = -0.3) { segs_.push_back({0.0, theta0_rad, rate_rad_s, 0.0}); }
  SimulatedRotor& hold(double duration_s) { return add(duration_s, 0.0); }
  SimulatedRotor& ramp(double duration_s, double accel_rad_s2) { return add(duration_s, accel_rad_s2); }
  SimulatedRotor& step_to(double rate_rad_s) {  // instantaneous, at the end of the profile so far
    close_last();
    segs_.push_back({end_, theta_at(end_), rate_rad_s, 0.0});
    return *this;
  }
  double end_s() const { return end_; }
  double theta_at(double t) const {
    const Seg& s = seg_for_time(t);
    const double dt = t - s.t0;
    return s.theta0 + s.w0 * dt + 0.5 * s.a * dt * dt;
  }
  double rate_at(double t) const {
    const Seg& s = seg_for_time(t);
    return s.w0 + s.a * (t - s.t0);
  }
  // First time the azimuth reaches theta (monotonic rotor).
  double time_of(double theta) const {
    for (std::size_t i = 0; i < segs_.size(); ++i) {
      const Seg& s = segs_[i];
      const double t_end = i + 1 < segs_.size() ? segs_[i + 1].t0 : 1e300;
      const double d = theta - s.theta0;
      double dt = s.a == 0.0 ? d / s.w0 : 2.0 * d / (s.w0 + std::sqrt(s.w0 * s.w0 + 2.0 * s.a * d));
      if (s.t0 + dt <= t_end) return s.t0 + dt;
    }
    return 1e300;
  }

 private:
  struct Seg {
    double t0, theta0, w0, a;
  };
  SimulatedRotor& add(double duration, double accel) {
    close_last();
    Seg& s = segs_.back();
    if (s.t0 < end_)
      segs_.push_back({end_, theta_at(end_), rate_at(end_), accel});
    else
      s.a = accel;
    end_ += duration;
    return *this;
  }
  void close_last() {}
  const Seg& seg_for_time(double t) const {
    std::size_t i = 0;
    while (i + 1 < segs_.size() && segs_[i + 1].t0 <= t) ++i;
    return segs_[i];
  }
  std::vector<Seg> segs_;
  double end_ = 0.0;
};

nanoseconds ns(double s) { return nanoseconds(std::llround(s * 1e9)); }
double to_s(nanoseconds t) { return static_cast<double>(t.count()) * 1e-9; }

struct Shot {
  Trigger trigger;
  double error_deg;       // true azimuth minus nominal psi_k, wrapped to +-180
  std::int64_t true_rev;  // the revolution the rotor was in at the trigger (nearest to its nominal azimuth)
};

// Runs the generator over the rotor's profile. `drop(m)` loses the m-th pulse; `extra` adds pulses.
std::vector<Shot> run(TriggerGenerator& gen, const SimulatedRotor& rotor,
                      const std::function<bool(std::int64_t)>& drop = {}, std::vector<double> extra = {}) {
  std::vector<Shot> shots;
  std::int64_t m = 0;
  std::size_t e = 0;
  const auto record = [&](const Trigger& t) {
    const double theta = rotor.theta_at(to_s(t.time));
    double err = std::remainder(theta - t.azimuth_deg * std::numbers::pi / 180.0, kTwoPi) * 180.0 / std::numbers::pi;
    const double nominal = t.azimuth_deg * std::numbers::pi / 180.0;
    shots.push_back({t, err, static_cast<std::int64_t>(std::floor((theta - nominal) / kTwoPi + 0.5))});
  };
  while (true) {
    const double pulse_pure = rotor.time_of(kTwoPi * static_cast<double>(m));
    const double pulse_s = e < extra.size() ? std::min(pulse_pure, extra[e]) : pulse_pure;
    if (pulse_s > rotor.end_s()) break;
    const nanoseconds pulse = ns(pulse_s);
    const auto next = gen.next_event_time();
    if (next && *next <= pulse) {
      if (auto t = gen.poll(*next)) record(*t);
      continue;
    }
    while (auto t = gen.poll(pulse)) record(*t);
    const bool is_extra = e < extra.size() && extra[e] < pulse_pure;
    if (is_extra) {
      ++e;
      gen.on_pulse(pulse);
      continue;
    }
    if (!drop || !drop(m)) gen.on_pulse(pulse);
    ++m;
  }
  return shots;
}

double max_abs_error(const std::vector<Shot>& shots, const std::function<bool(const Shot&)>& which) {
  double worst = 0.0;
  for (const Shot& s : shots) {
    if (which(s)) worst = std::max(worst, std::abs(s.error_deg));
  }
  return worst;
}

TriggerGenerator make(PeriodPredictor p, int max_extrapolated = 2) {
  TriggerGeneratorConfig c;
  c.predictor = p;
  c.max_extrapolated_revolutions = max_extrapolated;
  return TriggerGenerator(c);
}

const char* name(PeriodPredictor p) { return p == PeriodPredictor::kTrend ? "trend" : "one-period-behind"; }

TEST(TriggerGenerator, ConstantRpmFrom50To150PercentHitsNominalAzimuths) {
  RSMS_VERIFIES("HLR-TRG-001", "LLR-ACQ-006", "LLR-ACQ-010");
  for (PeriodPredictor p : {PeriodPredictor::kOnePeriodBehind, PeriodPredictor::kTrend}) {
    for (double fraction : {0.5, 0.75, 1.0, 1.25, 1.5}) {
      TriggerGenerator gen = make(p);
      SimulatedRotor rotor(fraction * kNominalRate);
      rotor.hold(20.0);
      const auto shots = run(gen, rotor);
      ASSERT_GT(shots.size(), 7u * 40);
      const double worst = max_abs_error(shots, [](const Shot&) { return true; });
      std::cout << "[constant " << fraction * 100 << " %, " << name(p) << "] max |azimuth error| = " << worst
                << " deg over " << shots.size() << " triggers\n";
      EXPECT_LT(worst, 0.1);
      EXPECT_LT(worst, 1e-4);  // exact up to the 1 ns time quantum
      for (std::size_t i = 0; i < shots.size(); ++i) {
        const Trigger& t = shots[i].trigger;
        ASSERT_EQ(t.seq_no, i);
        EXPECT_EQ(t.k, i % 7);
        EXPECT_EQ(t.revolution, 1 + i / 7);  // revolution 0 measures the first period
        EXPECT_EQ(t.revolution, shots[i].true_rev);
        EXPECT_DOUBLE_EQ(t.azimuth_deg, 360.0 * t.k / 7);
        EXPECT_FALSE(t.extrapolated);
        if (i > 0) {
          EXPECT_GT(t.time, shots[i - 1].trigger.time);
        }
      }
      EXPECT_EQ(gen.counters().triggers_skipped, 0u);
      EXPECT_EQ(gen.state(), TriggerState::kRunning);
    }
  }
}

TEST(TriggerGenerator, NonDefaultNAndPsi0) {
  RSMS_VERIFIES("HLR-TRG-001", "LLR-ACQ-006");
  TriggerGeneratorConfig c;
  c.triggers_per_rev = 4;
  c.psi0_deg = 30.0;
  TriggerGenerator gen(c);
  SimulatedRotor rotor(kNominalRate);
  rotor.hold(5.0);
  const auto shots = run(gen, rotor);
  ASSERT_GT(shots.size(), 40u);
  for (const Shot& s : shots) {
    EXPECT_DOUBLE_EQ(s.trigger.azimuth_deg, 30.0 + 90.0 * s.trigger.k);
    EXPECT_LT(std::abs(s.error_deg), 1e-4);
  }
}

// 1 % of nominal rpm per second, from 100 % up for 20 s.
TEST(TriggerGenerator, RampTrendPredictorStaysBelowATenthWhileOnePeriodBehindDrifts) {
  RSMS_VERIFIES("LLR-ACQ-007", "LLR-ACQ-006");
  const double accel = 0.01 * kNominalRate;
  double worst[2] = {0, 0};
  for (PeriodPredictor p : {PeriodPredictor::kOnePeriodBehind, PeriodPredictor::kTrend}) {
    TriggerGenerator gen = make(p);
    SimulatedRotor rotor(kNominalRate);
    rotor.ramp(20.0, accel);
    const auto shots = run(gen, rotor);
    // Established ramp: from the 5th revolution (the trend needs four measured periods).
    worst[p == PeriodPredictor::kTrend] = max_abs_error(shots, [](const Shot& s) { return s.trigger.revolution >= 5; });
    std::cout << "[ramp +1 %/s from 100 %, " << name(p)
              << "] max |azimuth error| = " << worst[p == PeriodPredictor::kTrend] << " deg\n";
    EXPECT_EQ(gen.counters().triggers_extrapolated, 0u);
  }
  EXPECT_LT(worst[1], 0.1);
  EXPECT_LT(worst[1], 0.01);
  EXPECT_GT(worst[0], 0.5);  // the paper's scheme drifts, as issue 5 says it does
  EXPECT_LT(worst[0], 1.0);
}

TEST(TriggerGenerator, TrendPredictorTracksRampsAcrossTheWholeRange) {
  RSMS_VERIFIES("LLR-ACQ-007");
  const double accel = 0.01 * kNominalRate;
  struct Case {
    const char* what;
    double start_fraction, accel;
  };
  for (const Case& c : {Case{"up 50 -> 150 %", 0.5, accel}, Case{"down 150 -> 50 %", 1.5, -accel}}) {
    double worst_opb = 0.0;
    for (PeriodPredictor p : {PeriodPredictor::kOnePeriodBehind, PeriodPredictor::kTrend}) {
      TriggerGenerator gen = make(p);
      SimulatedRotor rotor(c.start_fraction * kNominalRate);
      rotor.ramp(99.0, c.accel);
      const auto shots = run(gen, rotor);
      const double worst = max_abs_error(shots, [](const Shot& s) { return s.trigger.revolution >= 5; });
      std::cout << "[ramp " << c.what << " at 1 %/s, " << name(p) << "] max |azimuth error| = " << worst << " deg\n";
      if (p == PeriodPredictor::kTrend) {
        EXPECT_LT(worst, 0.1) << c.what;
        EXPECT_EQ(gen.counters().triggers_extrapolated, 0u) << c.what;  // pulses come when predicted
        EXPECT_GT(worst_opb, 10 * worst) << c.what;
      } else {
        worst_opb = worst;
      }
    }
  }
}

// A step from 100 % to 110 % (and back) at several phases within a revolution.
TEST(TriggerGenerator, AfterAStepErrorIsBelowATenthFromTheSecondRevolution) {
  RSMS_VERIFIES("LLR-ACQ-008");
  for (PeriodPredictor p : {PeriodPredictor::kOnePeriodBehind, PeriodPredictor::kTrend}) {
    for (double from_to : {1.1, 1.0 / 1.1}) {
      for (double phase : {0.1, 0.5, 0.9}) {
        TriggerGenerator gen = make(p);
        const double w0 = (from_to > 1.0 ? 1.0 : 1.1) * kNominalRate;
        SimulatedRotor rotor(w0, -0.3);
        const double t_step = rotor.time_of(kTwoPi * (20.0 + phase));  // inside revolution 20
        rotor.hold(t_step).step_to(w0 * from_to).hold(10.0);
        const auto shots = run(gen, rotor);
        const double before = max_abs_error(shots, [](const Shot& s) { return s.trigger.revolution < 20; });
        const double first = max_abs_error(shots, [](const Shot& s) { return s.trigger.revolution == 21; });
        // A slower rotor brings its pulse late: the k = 0 trigger, due when the pulse was expected, fires
        // speculatively and is flagged; the late pulse then re-anchors the revolution.
        const double later =
            max_abs_error(shots, [](const Shot& s) { return s.trigger.revolution >= 22 && !s.trigger.extrapolated; });
        std::cout << "[step x" << from_to << " at phase " << phase << ", " << name(p) << "] max |error| before "
                  << before << ", 1st rev after " << first << ", from 2nd rev " << later << " deg (unflagged), "
                  << gen.counters().triggers_extrapolated << " flagged\n";
        EXPECT_LT(before, 0.1);
        EXPECT_LT(later, 0.1) << name(p) << " phase " << phase;
        if (phase == 0.5) {
          EXPECT_GT(first, 0.1);  // the step is seen: the test can fail
        }
        for (const Shot& s : shots) {
          if (!s.trigger.extrapolated) continue;
          EXPECT_TRUE(from_to < 1.0 && s.trigger.k == 0 && (s.trigger.revolution == 21 || s.trigger.revolution == 22))
              << "flagged seq " << s.trigger.seq_no;
        }
        EXPECT_EQ(gen.counters().pulses_missing, 0u);
        for (const Shot& s : shots) EXPECT_EQ(s.trigger.revolution, s.true_rev) << s.trigger.seq_no;
      }
    }
  }
}

TEST(TriggerGenerator, ALostPulseExtrapolatesOneRevolutionAndFlagsItsTriggers) {
  RSMS_VERIFIES("LLR-ACQ-009", "LLR-ACQ-010");
  TriggerGenerator gen = make(PeriodPredictor::kTrend);
  SimulatedRotor rotor(kNominalRate);
  rotor.hold(10.0);
  const auto shots = run(gen, rotor, [](std::int64_t m) { return m == 10; });
  std::size_t flagged = 0;
  for (std::size_t i = 0; i < shots.size(); ++i) {
    const Shot& s = shots[i];
    ASSERT_EQ(s.trigger.seq_no, i);
    EXPECT_EQ(s.trigger.revolution, s.true_rev);
    EXPECT_EQ(s.trigger.extrapolated, s.trigger.revolution == 10) << "seq " << i;
    flagged += s.trigger.extrapolated;
    // k = 0 of the extrapolated revolution fires after the short wait for a late pulse (0.1 % of a period).
    EXPECT_LT(std::abs(s.error_deg), s.trigger.extrapolated && s.trigger.k == 0 ? 0.5 : 0.1) << "seq " << i;
  }
  EXPECT_EQ(flagged, 7u);
  EXPECT_EQ(gen.counters().pulses_missing, 1u);
  EXPECT_EQ(gen.counters().triggers_extrapolated, 7u);
  EXPECT_EQ(gen.counters().stops, 0u);
  EXPECT_EQ(gen.state(), TriggerState::kRunning);
}

TEST(TriggerGenerator, BeyondTheBoundTriggersStopAndAPulseResumesThem) {
  RSMS_VERIFIES("LLR-ACQ-009");
  TriggerGenerator gen = make(PeriodPredictor::kOnePeriodBehind, /*max_extrapolated=*/2);
  SimulatedRotor rotor(kNominalRate);
  rotor.hold(10.0);
  std::vector<TriggerState> states;
  const auto shots = run(gen, rotor, [&](std::int64_t m) {
    states.push_back(gen.state());
    return m >= 10 && m < 15;  // five pulses lost
  });
  std::set<std::uint32_t> revs;
  for (const Shot& s : shots) {
    revs.insert(s.trigger.revolution);
    EXPECT_EQ(s.trigger.revolution, s.true_rev);
    EXPECT_EQ(s.trigger.extrapolated, s.trigger.revolution == 10 || s.trigger.revolution == 11);
  }
  // Revolutions 10, 11 extrapolated; 12..14 nothing (stopped); 15 measures afresh; 16 on resumes.
  for (std::uint32_t r : {10u, 11u, 16u, 17u}) EXPECT_EQ(revs.count(r), 1u) << r;
  for (std::uint32_t r : {12u, 13u, 14u, 15u}) EXPECT_EQ(revs.count(r), 0u) << r;
  EXPECT_EQ(states.at(13), TriggerState::kStopped);
  EXPECT_EQ(gen.counters().stops, 1u);
  EXPECT_EQ(gen.counters().revolutions_extrapolated, 2u);
  EXPECT_EQ(gen.counters().triggers_extrapolated, 14u);
  EXPECT_EQ(gen.state(), TriggerState::kRunning);
  for (std::size_t i = 1; i < shots.size(); ++i) EXPECT_EQ(shots[i].trigger.seq_no, shots[i - 1].trigger.seq_no + 1);
}

TEST(TriggerGenerator, ZeroExtrapolationStopsAtTheFirstMissingPulse) {
  RSMS_VERIFIES("LLR-ACQ-009");
  TriggerGenerator gen = make(PeriodPredictor::kTrend, /*max_extrapolated=*/0);
  SimulatedRotor rotor(kNominalRate);
  rotor.hold(5.0);
  const auto shots = run(gen, rotor, [](std::int64_t m) { return m == 8; });
  for (const Shot& s : shots) {
    EXPECT_FALSE(s.trigger.extrapolated);
    EXPECT_NE(s.trigger.revolution, 8u);
  }
  EXPECT_EQ(gen.counters().stops, 1u);
}

TEST(TriggerGenerator, ALatePulseReanchorsTheRevolution) {
  RSMS_VERIFIES("LLR-ACQ-009");
  // A step down 110 % -> 100 % at the very start of a revolution: its pulse comes 10 % of a period late.
  TriggerGenerator gen = make(PeriodPredictor::kOnePeriodBehind);
  SimulatedRotor rotor(1.1 * kNominalRate);
  rotor.hold(rotor.time_of(kTwoPi * 20.0 + 1e-6)).step_to(kNominalRate).hold(5.0);
  const auto shots = run(gen, rotor);
  EXPECT_EQ(gen.counters().pulses_late, 1u);
  EXPECT_EQ(gen.counters().pulses_missing, 0u);
  for (const Shot& s : shots) {
    EXPECT_EQ(s.trigger.revolution, s.true_rev);
    // Only the speculative k = 0 of revolution 21 is flagged; after the late pulse the revolution is re-anchored.
    EXPECT_EQ(s.trigger.extrapolated, s.trigger.revolution == 21 && s.trigger.k == 0) << s.trigger.seq_no;
    if (s.trigger.revolution >= 22) {
      EXPECT_LT(std::abs(s.error_deg), 0.1);
    }
  }
}

TEST(TriggerGenerator, ASpuriousPulseIsIgnoredAndCounted) {
  RSMS_VERIFIES("LLR-ACQ-006");
  TriggerGenerator gen = make(PeriodPredictor::kTrend);
  SimulatedRotor rotor(kNominalRate);
  rotor.hold(5.0);
  const double mid = rotor.time_of(kTwoPi * 10.3);
  const auto shots = run(gen, rotor, {}, {mid});
  EXPECT_EQ(gen.counters().pulses_spurious, 1u);
  EXPECT_LT(max_abs_error(shots, [](const Shot&) { return true; }), 0.1);
}

TEST(TriggerGenerator, NoTriggersBeforeAPeriodHasBeenMeasured) {
  RSMS_VERIFIES("LLR-ACQ-006");
  TriggerGenerator gen;
  EXPECT_EQ(gen.state(), TriggerState::kAcquiring);
  EXPECT_FALSE(gen.next_event_time());
  gen.on_pulse(nanoseconds(1'000'000));
  EXPECT_FALSE(gen.poll(nanoseconds(100'000'000'000)));
  gen.on_pulse(nanoseconds(205'000'000));
  ASSERT_TRUE(gen.next_event_time());
  EXPECT_EQ(*gen.next_event_time(), nanoseconds(205'000'000));
  const auto t = gen.poll(nanoseconds(205'000'000));
  ASSERT_TRUE(t);
  EXPECT_EQ(t->seq_no, 0u);
  EXPECT_EQ(t->k, 0u);
  EXPECT_EQ(t->revolution, 1u);
  EXPECT_FALSE(gen.poll(nanoseconds(205'000'001)));  // k = 1 is a seventh of a period later
}

TEST(TriggerGenerator, InvalidConfigurationIsRefusedWithValueAndBound) {
  RSMS_VERIFIES("LLR-ACQ-006");
  TriggerGeneratorConfig c;
  c.triggers_per_rev = 0;
  EXPECT_NE(validate(c).find("triggers_per_rev = 0"), std::string::npos);
  EXPECT_THROW(TriggerGenerator{c}, std::invalid_argument);
  c = {};
  c.psi0_deg = 60.0;
  EXPECT_NE(validate(c).find("psi0_deg = 60"), std::string::npos);
  c = {};
  c.pulse_wait_fraction = 0.2;
  EXPECT_FALSE(validate(c).empty());
  EXPECT_TRUE(validate(TriggerGeneratorConfig{}).empty());
}

// --- trigger identity under pulse jitter -----------------------------------------------------------------
// The rotor turns at a constant rate; its 1/rev pulses reach the generator displaced by a jitter (the latch
// or the thread that delivers them), a fraction of the period. The rotor itself is exact, so each trigger's
// true revolution is known from its time. Whatever the jitter, a trigger is identified by (revolution, k):
// (revolution, k), seq_no and time strictly increase, at most N triggers fall in one true revolution and the
// revolution a trigger carries is the one the rotor is in (LLR-ACQ-025).

struct JitterCase {
  double rpm;
  std::vector<double> offsets;  // per pulse, fraction of the period (+ late, - early); pulse m at (m + off) P
  TriggerGeneratorConfig config;
};

struct IdentityReport {
  std::size_t triggers = 0;
  std::size_t max_per_true_rev = 0;
  std::size_t identity_violations = 0;  // (revolution, k) not strictly increasing
  std::size_t time_violations = 0;      // time not strictly increasing
  std::size_t seq_violations = 0;
  std::size_t wrong_revolution = 0;  // revolution number differs from the rotor's
  std::string first_violation;
  TriggerCounters counters;
};

// Runs the generator over the pulses (the loop of run(): events before a pulse are polled at their own time).
IdentityReport check_identity(const JitterCase& c, std::vector<Trigger>* out = nullptr) {
  TriggerGenerator gen(c.config);
  const double period_s = 60.0 / c.rpm;
  const double t0_s = 1.0;  // pulse 0 (the rotor at azimuth 0) at t0 + offset
  const int n = c.config.triggers_per_rev;
  std::vector<Trigger> shots;
  const auto pulse_at = [&](std::size_t m) { return ns(t0_s + (static_cast<double>(m) + c.offsets[m]) * period_s); };
  for (std::size_t m = 0; m < c.offsets.size();) {
    const nanoseconds pulse = pulse_at(m);
    const auto next = gen.next_event_time();
    if (next && *next <= pulse) {
      if (auto t = gen.poll(*next)) shots.push_back(*t);
      continue;
    }
    while (auto t = gen.poll(pulse)) shots.push_back(*t);
    gen.on_pulse(pulse);
    ++m;
  }
  IdentityReport r;
  r.triggers = shots.size();
  std::map<std::int64_t, std::size_t> per_rev;
  for (std::size_t i = 0; i < shots.size(); ++i) {
    const Trigger& t = shots[i];
    // True azimuth (turns since pulse 0's true time) at the trigger, minus the nominal psi_k.
    const double turns = (to_s(t.time) - t0_s) / period_s - t.azimuth_deg / 360.0;
    const auto rev = static_cast<std::int64_t>(std::floor(turns + 0.5));
    ++per_rev[rev];
    std::ostringstream what;
    what << "seq " << t.seq_no << " (rev " << t.revolution << ", k " << t.k << ", t " << to_s(t.time) - t0_s
         << " s, true rev " << rev << ")";
    const auto note = [&](std::size_t& counter, const char* why) {
      if (counter++ == 0 && r.first_violation.empty()) {
        const Trigger& p = shots[i - 1];
        std::ostringstream prev;
        prev << " after seq " << p.seq_no << " (rev " << p.revolution << ", k " << p.k << ", t " << to_s(p.time) - t0_s
             << " s)";
        r.first_violation = std::string(why) + ": " + what.str() + prev.str();
      }
    };
    if (t.seq_no != i) ++r.seq_violations;
    if (rev != static_cast<std::int64_t>(t.revolution)) {
      if (r.wrong_revolution++ == 0 && r.first_violation.empty()) r.first_violation = "wrong revolution: " + what.str();
    }
    if (i > 0) {
      const Trigger& p = shots[i - 1];
      if (!(t.revolution > p.revolution || (t.revolution == p.revolution && t.k > p.k)))
        note(r.identity_violations, "(revolution, k) not increasing");
      if (!(t.time > p.time)) note(r.time_violations, "time not increasing");
    }
  }
  for (const auto& [rev, count] : per_rev) r.max_per_true_rev = std::max(r.max_per_true_rev, count);
  (void)n;
  r.counters = gen.counters();
  if (out) *out = std::move(shots);
  return r;
}

// Uniform jitter in [-j, +j] of the period, deterministic (seeded; mapped from the raw 64-bit draws).
std::vector<double> uniform_jitter(std::size_t pulses, double j, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<double> off(pulses);
  for (double& o : off) o = j * (2.0 * static_cast<double>(rng() >> 11) * 0x1.0p-53 - 1.0);
  return off;
}

TriggerGeneratorConfig config_of(PeriodPredictor p, double wait) {
  TriggerGeneratorConfig c;
  c.predictor = p;
  c.pulse_wait_fraction = wait;
  return c;
}

// Jitter a realistic fraction of the period (0.1 %, 1 %, 5 %) and single late / early pulses, at 50, 100 and
// 150 % of 293 rpm and at the throughput tool's 85,714 rpm (0.7 ms revolution): never more than N triggers in
// a revolution, no (revolution, k) twice, seq no, (revolution, k) and time strictly increasing, and every
// trigger numbered with the rotor's own revolution.
TEST(TriggerGenerator, TriggerIdentityHoldsUnderRealisticPulseJitterAndLateOrEarlyPulses) {
  RSMS_VERIFIES("LLR-ACQ-025", "LLR-ACQ-010");
  std::size_t cases = 0;
  for (double rpm : {0.5 * kNominalRpm, kNominalRpm, 1.5 * kNominalRpm, 85714.0}) {
    for (double wait : {0.001, 0.07}) {
      for (PeriodPredictor p : {PeriodPredictor::kOnePeriodBehind, PeriodPredictor::kTrend}) {
        std::vector<std::pair<std::string, std::vector<double>>> pulses;
        for (double j : {0.001, 0.01, 0.05}) {
          pulses.emplace_back("jitter " + std::to_string(j), uniform_jitter(2000, j, 7 + static_cast<int>(j * 1e3)));
        }
        for (double off : {0.02, 0.1, 0.3, -0.02, -0.1, -0.05}) {
          std::vector<double> o(60, 0.0);
          o[20] = off;
          pulses.emplace_back("pulse 20 displaced by " + std::to_string(off), o);
        }
        for (const auto& [what, offsets] : pulses) {
          const JitterCase c{rpm, offsets, config_of(p, wait)};
          const IdentityReport r = check_identity(c);
          const std::string where = what + " at " + std::to_string(rpm) + " rpm, " + name(p) + ", wait " +
                                    std::to_string(wait) + ": " + r.first_violation;
          ASSERT_GT(r.triggers, 7 * (offsets.size() - 3) * 99 / 100) << where;
          EXPECT_LE(r.max_per_true_rev, 7u) << where;
          EXPECT_EQ(r.identity_violations, 0u) << where;
          EXPECT_EQ(r.time_violations, 0u) << where;
          EXPECT_EQ(r.seq_violations, 0u) << where;
          EXPECT_EQ(r.wrong_revolution, 0u) << where;
          ++cases;
        }
      }
    }
  }
  EXPECT_EQ(cases, 4u * 2 * 2 * 9);
}

// One displaced pulse, early or late by any fraction of a period (0.51 late was once ambiguous), two displaced
// in a row, and a lasting shift of the pulse's phase: the revolution count stays the rotor's and no revolution
// gets more than N triggers. Before the fix a pulse 20 to 30 % early was measured as a whole revolution; the
// period collapsed to 0.7 P, one revolution of the rotor got 15 to 27 triggers and every later trigger carried
// a revolution number one too high (LLR-ACQ-025).
TEST(TriggerGenerator, DisplacedPulsesNeverChangeTheRevolutionCount) {
  RSMS_VERIFIES("LLR-ACQ-025");
  std::vector<std::pair<std::string, std::vector<double>>> pulses;
  for (double off : {-0.45, -0.3, -0.2, -0.16, 0.16, 0.2, 0.3, 0.45, 0.51, 0.6, 0.8, 0.95}) {
    std::vector<double> o(60, 0.0);
    o[20] = off;
    pulses.emplace_back("pulse 20 displaced by " + std::to_string(off), o);
  }
  for (auto [a, b] : std::vector<std::pair<double, double>>{{-0.3, -0.3}, {0.3, -0.3}, {-0.3, 0.3}, {0.45, 0.45}}) {
    std::vector<double> o(60, 0.0);
    o[20] = a;
    o[21] = b;
    pulses.emplace_back("pulses 20, 21 displaced by " + std::to_string(a) + ", " + std::to_string(b), o);
  }
  for (double shift : {-0.3, 0.3}) {
    std::vector<double> o(60, 0.0);
    std::fill(o.begin() + 20, o.end(), shift);
    pulses.emplace_back("pulse phase shifted by " + std::to_string(shift) + " from pulse 20", o);
  }
  std::uint64_t outliers = 0;
  for (double rpm : {0.5 * kNominalRpm, kNominalRpm, 1.5 * kNominalRpm, 85714.0}) {
    for (PeriodPredictor p : {PeriodPredictor::kOnePeriodBehind, PeriodPredictor::kTrend}) {
      for (const auto& [what, offsets] : pulses) {
        const IdentityReport r = check_identity({rpm, offsets, config_of(p, 0.001)});
        const std::string where = what + " at " + std::to_string(rpm) + " rpm, " + name(p) + ": " + r.first_violation;
        EXPECT_LE(r.max_per_true_rev, 7u) << where;
        EXPECT_EQ(r.wrong_revolution, 0u) << where;
        EXPECT_EQ(r.identity_violations, 0u) << where;
        EXPECT_GT(r.triggers, 7u * 50) << where;
        outliers += r.counters.pulses_outlier;
      }
    }
  }
  EXPECT_GT(outliers, 0u);  // the displaced pulses were seen as such
}

// Realistic 1/rev jitter (5 % of a period and less) is never taken for an outlier: every revolution is timed
// from its own pulse. (A pulse later than the wait still flags its k = 0, fired speculatively.)
TEST(TriggerGenerator, RealisticJitterIsNeverAnOutlier) {
  RSMS_VERIFIES("LLR-ACQ-025");
  for (double j : {0.001, 0.01, 0.05}) {
    const IdentityReport r =
        check_identity({kNominalRpm, uniform_jitter(3000, j, 11), config_of(PeriodPredictor::kTrend, 0.001)});
    EXPECT_EQ(r.counters.pulses_outlier, 0u) << j;
    EXPECT_EQ(r.counters.relocks, 0u) << j;
    EXPECT_EQ(r.counters.pulses_missing, 0u) << j;
    EXPECT_EQ(r.wrong_revolution, 0u) << j;
  }
}

// Whatever the pulses do (here jitter of 20 to 60 % of the period, far outside what a 1/rev sensor gives),
// the triggers keep their identity: seq no +1, (revolution, k) and time strictly increasing. Before the fix
// the trend predictor, fed such noisy periods, could find three agreeing slopes of a deceleration that
// would stop the rotor within the revolution; the timing quadratic then had no root for the late k and
// their times went backwards (e.g. 20 % jitter, seed 42: k = 5 at 104.391 periods after k = 4 at 104.717).
TEST(TriggerGenerator, TriggerTimesAndIdentityNeverGoBackwardsWhateverThePulses) {
  RSMS_VERIFIES("LLR-ACQ-025", "LLR-ACQ-010");
  for (double rpm : {kNominalRpm, 85714.0}) {
    for (PeriodPredictor p : {PeriodPredictor::kOnePeriodBehind, PeriodPredictor::kTrend}) {
      for (double j : {0.2, 0.3, 0.45, 0.6}) {
        for (std::uint64_t seed : {42u, 43u, 44u}) {
          const JitterCase c{rpm, uniform_jitter(3000, j, seed), config_of(p, 0.001)};
          const IdentityReport r = check_identity(c);
          const std::string where = "jitter " + std::to_string(j) + " seed " + std::to_string(seed) + " " + name(p);
          ASSERT_GT(r.triggers, 1000u) << where;
          EXPECT_EQ(r.identity_violations, 0u) << where << ": " << r.first_violation;
          EXPECT_EQ(r.time_violations, 0u) << where << ": " << r.first_violation;
          EXPECT_EQ(r.seq_violations, 0u) << where;
        }
      }
    }
  }
}

}  // namespace
