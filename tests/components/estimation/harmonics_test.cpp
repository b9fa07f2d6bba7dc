// Per-revolution harmonics: exact on known signals, the harmonic count follows the usable samples, flags,
// and the tip-path-plane tilt from the flap first harmonic.
#include "components/estimation/harmonics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "tests/support/requirement_tag.hpp"

namespace rsms::estimation {
namespace {

constexpr double kPi = std::numbers::pi;

double signal(double psi, double mean, const std::vector<std::pair<double, double>>& h) {
  double v = mean;
  for (std::size_t n = 0; n < h.size(); ++n) {
    v += h[n].first * std::cos((n + 1) * psi) + h[n].second * std::sin((n + 1) * psi);
  }
  return v;
}

// N samples at psi_k = psi0 + 2 pi k / N, all three angles from the same kind of signal.
std::vector<AzimuthSample> revolution(int N, double psi0, const std::vector<std::pair<double, double>>& flap_h) {
  std::vector<AzimuthSample> s;
  for (int k = 0; k < N; ++k) {
    const double psi = psi0 + 2.0 * kPi * k / N;
    s.push_back({psi, {signal(psi, -2.0, {{0.4, -0.3}}), signal(psi, 5.0, flap_h), signal(psi, 9.0, {{1.5, -4.0}})}});
  }
  return s;
}

TEST(Harmonics, HarmonicCountIsFloorOfHalfTheUsableSamplesMinusOne) {
  RSMS_VERIFIES("LLR-EST-016");
  EXPECT_EQ(harmonic_count_for(0), 0);
  EXPECT_EQ(harmonic_count_for(2), 0);
  EXPECT_EQ(harmonic_count_for(3), 1);
  EXPECT_EQ(harmonic_count_for(6), 2);
  EXPECT_EQ(harmonic_count_for(7), 3);
  EXPECT_EQ(harmonic_count_for(8), 3);
  EXPECT_EQ(harmonic_count_for(100), kMaxHarmonics);
}

TEST(Harmonics, SevenSamplesDetermineThreeHarmonicsExactly) {
  RSMS_VERIFIES("LLR-EST-016", "HLR-HRM-001");
  const std::vector<std::pair<double, double>> flap_h{{-1.2, 0.8}, {0.3, -0.2}, {0.05, 0.07}};
  const RevolutionHarmonics h = analyze_revolution(revolution(7, 0.3, flap_h), 7);
  ASSERT_TRUE(h.determined);
  EXPECT_FALSE(h.samples_missing);
  EXPECT_EQ(h.samples_used, 7);
  EXPECT_EQ(h.flap.harmonic_count, 3);
  EXPECT_NEAR(h.flap.mean_deg, 5.0, 1e-12);
  for (int n = 0; n < 3; ++n) {
    EXPECT_NEAR(h.flap.cos_deg[n], flap_h[n].first, 1e-12) << n;
    EXPECT_NEAR(h.flap.sin_deg[n], flap_h[n].second, 1e-12) << n;
  }
  EXPECT_EQ(h.flap.cos_deg[3], 0.0);
  EXPECT_NEAR(h.lag.cos_deg[0], 0.4, 1e-12);
  EXPECT_NEAR(h.pitch.sin_deg[0], -4.0, 1e-12);
}

TEST(Harmonics, OneMissingSampleGivesTwoHarmonicsFlagged) {
  RSMS_VERIFIES("LLR-EST-016", "LLR-EST-017");
  const std::vector<std::pair<double, double>> flap_h{{-1.2, 0.8}, {0.3, -0.2}};
  for (int missing = 0; missing < 7; ++missing) {
    auto s = revolution(7, 0.0, flap_h);
    s.erase(s.begin() + missing);
    const RevolutionHarmonics h = analyze_revolution(s, 7);
    ASSERT_TRUE(h.determined) << missing;
    EXPECT_TRUE(h.samples_missing);
    EXPECT_EQ(h.samples_used, 6);
    EXPECT_EQ(h.flap.harmonic_count, 2);
    EXPECT_NEAR(h.flap.mean_deg, 5.0, 1e-12);
    EXPECT_NEAR(h.flap.cos_deg[0], -1.2, 1e-12);
    EXPECT_NEAR(h.flap.sin_deg[1], -0.2, 1e-12);
  }
}

TEST(Harmonics, TooFewOrCoincidentSamplesAreUndetermined) {
  RSMS_VERIFIES("LLR-EST-017");
  auto s = revolution(7, 0.0, {{1.0, 0.0}});
  s.resize(2);
  const RevolutionHarmonics two = analyze_revolution(s, 7);
  EXPECT_FALSE(two.determined);
  EXPECT_TRUE(two.samples_missing);
  EXPECT_EQ(two.flap.mean_deg, 0.0);
  EXPECT_EQ(two.tpp_longitudinal_tilt_deg, 0.0);
  // Three samples but two at the same azimuth: the first harmonic is not determined.
  std::vector<AzimuthSample> same{{0.0, {}}, {0.0, {}}, {1.0, {}}};
  EXPECT_FALSE(analyze_revolution(same, 7).determined);
  EXPECT_FALSE(analyze_revolution({}, 7).determined);
  const double psi[] = {0.0, 1.0}, v[] = {1.0, 2.0, 3.0};
  EXPECT_THROW(fit_harmonics(psi, std::span<const double>(v, 3), 0), std::invalid_argument);
  EXPECT_THROW(fit_harmonics(psi, std::span<const double>(v, 2), 9), std::invalid_argument);
  const double nan_v[] = {1.0, std::nan("")};
  EXPECT_FALSE(fit_harmonics(psi, nan_v, 0).has_value());
}

TEST(Harmonics, ThreeSamplesGiveTheFirstHarmonic) {
  RSMS_VERIFIES("LLR-EST-016", "LLR-EST-017");
  auto s = revolution(7, 0.0, {{-1.2, 0.8}});
  s.erase(s.begin() + 5, s.end());
  s.erase(s.begin() + 1);
  ASSERT_EQ(s.size(), 4u);
  const RevolutionHarmonics h = analyze_revolution(s, 7);
  ASSERT_TRUE(h.determined);
  EXPECT_EQ(h.flap.harmonic_count, 1);
  EXPECT_NEAR(h.flap.cos_deg[0], -1.2, 1e-12);
  EXPECT_NEAR(h.flap.sin_deg[0], 0.8, 1e-12);
}

TEST(Harmonics, LeastSquaresAveragesNoiseWithMoreSamples) {
  RSMS_VERIFIES("LLR-EST-016");
  std::mt19937_64 rng(4);
  std::normal_distribution<double> noise(0.0, 0.1);
  std::vector<double> psi, v;
  for (int k = 0; k < 400; ++k) {
    psi.push_back(2.0 * kPi * k / 400.0);
    v.push_back(signal(psi.back(), 3.0, {{1.0, -0.5}}) + noise(rng));
  }
  const auto fit = fit_harmonics(psi, v, 2);
  ASSERT_TRUE(fit.has_value());
  // Standard error of each coefficient ~ 0.1 * sqrt(2/400) = 0.007.
  EXPECT_NEAR(fit->mean_deg, 3.0, 0.03);
  EXPECT_NEAR(fit->cos_deg[0], 1.0, 0.03);
  EXPECT_NEAR(fit->sin_deg[0], -0.5, 0.03);
  EXPECT_NEAR(fit->cos_deg[1], 0.0, 0.03);
}

TEST(Harmonics, TipPathPlaneTiltIsTheFlapFirstHarmonic) {
  RSMS_VERIFIES("LLR-EST-018", "HLR-HRM-001");
  // Tip high over the tail (psi = 0) and low over the nose: beta_1c > 0, disk tilted forward.
  const RevolutionHarmonics fwd = analyze_revolution(revolution(7, 0.0, {{1.5, 0.0}}), 7);
  EXPECT_NEAR(fwd.tpp_longitudinal_tilt_deg, 1.5, 1e-12);
  EXPECT_NEAR(fwd.tpp_lateral_tilt_deg, 0.0, 1e-12);
  // Tip high at psi = 90 deg: beta_1s > 0.
  const RevolutionHarmonics lat = analyze_revolution(revolution(7, 0.2, {{0.0, -0.7}}), 7);
  EXPECT_NEAR(lat.tpp_longitudinal_tilt_deg, 0.0, 1e-12);
  EXPECT_NEAR(lat.tpp_lateral_tilt_deg, -0.7, 1e-12);
  // The flap at psi = 90 deg is mean + beta_1s: positive beta_1s means the tip is high there.
  EXPECT_GT(signal(kPi / 2, 0.0, {{0.0, 0.7}}), 0.0);
}

// MC/DC (certification/docs/README.md): the argument guard's negative operand, and a non-finite azimuth (finite
// values) acting alone in the finite-input guard.
TEST(Harmonics, ANegativeHarmonicCountIsRefusedAndANonFiniteAzimuthGivesNoFit) {
  RSMS_VERIFIES("LLR-EST-016");
  const std::vector<double> azimuth{0.0, 0.9, 1.8, 2.7, 3.6, 4.5, 5.4};
  const std::vector<double> value{1.0, 2.0, 3.0, 2.0, 1.0, 0.0, 1.0};
  EXPECT_THROW((void)fit_harmonics(azimuth, value, -1), std::invalid_argument);
  ASSERT_TRUE(fit_harmonics(azimuth, value, 2).has_value());
  std::vector<double> bad = azimuth;
  bad[3] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(fit_harmonics(bad, value, 2).has_value());
}

}  // namespace
}  // namespace rsms::estimation
