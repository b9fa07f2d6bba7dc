// The paper's comparison (§3.1, Fig. 2) of the SVD and pseudoinverse attitude methods on simulated trimmed
// level flight at four airspeeds: blade angles = mean + 1/rev + 2/rev, N = 7 samples per revolution, noisy
// centroids through the realistic stereo rig, per-revolution harmonics of each method's angles against
// the truth. Reports the mean and first-harmonic errors of both methods.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "components/estimation/attitude_solver.hpp"
#include "components/estimation/harmonics.hpp"
#include "components/estimation/triangulator.hpp"
#include "tests/components/estimation/stereo_test_rig.hpp"
#include "tests/support/requirement_tag.hpp"

namespace rsms::estimation {
namespace {

// One angle's trim history: mean + c1 cos psi + s1 sin psi + c2 cos 2psi + s2 sin 2psi, degrees.
struct Trim {
  double mean, c1, s1, c2, s2;
  double at(double psi) const {
    return mean + c1 * std::cos(psi) + s1 * std::sin(psi) + c2 * std::cos(2 * psi) + s2 * std::sin(2 * psi);
  }
};

struct FlightCondition {
  const char* name;
  Trim lag, flap, pitch;
};

// Plausible articulated-rotor trims: cyclic pitch and flapping grow with airspeed (V1 < V2 < V3 < V4).
const FlightCondition kConditions[] = {
    {"V1", {-3.0, 0.3, 0.2, 0.05, 0.02}, {4.0, -0.6, 0.4, 0.10, 0.05}, {8.0, 1.0, -2.0, 0.05, 0.10}},
    {"V2", {-4.0, 0.5, 0.3, 0.08, 0.04}, {4.5, -1.0, 0.7, 0.15, 0.08}, {10.0, 1.5, -3.5, 0.08, 0.15}},
    {"V3", {-5.0, 0.7, 0.5, 0.10, 0.06}, {5.0, -1.5, 1.0, 0.20, 0.10}, {12.0, 2.0, -5.0, 0.10, 0.20}},
    {"V4", {-6.0, 0.9, 0.7, 0.15, 0.08}, {5.5, -2.0, 1.4, 0.30, 0.15}, {14.0, 2.5, -6.5, 0.15, 0.30}},
};

struct HarmonicErrors {
  // RMS over revolutions of the error in the mean and in the first harmonic (|(d cos, d sin)|), degrees.
  Eigen::Vector3d mean_rms = Eigen::Vector3d::Zero();
  Eigen::Vector3d first_rms = Eigen::Vector3d::Zero();
};

void accumulate(const RevolutionHarmonics& h, const FlightCondition& c, HarmonicErrors& e) {
  const AngleHarmonicsFit* fits[] = {&h.lag, &h.flap, &h.pitch};
  const Trim* truths[] = {&c.lag, &c.flap, &c.pitch};
  for (int k = 0; k < 3; ++k) {
    e.mean_rms(k) += std::pow(fits[k]->mean_deg - truths[k]->mean, 2);
    e.first_rms(k) +=
        std::pow(fits[k]->cos_deg[0] - truths[k]->c1, 2) + std::pow(fits[k]->sin_deg[0] - truths[k]->s1, 2);
  }
}

TEST(SvdVsPseudoinverse, TrimmedFlightMeanAndFirstHarmonicErrors) {
  RSMS_VERIFIES("LLR-EST-013", "LLR-EST-010", "HLR-ACC-002", "HLR-HRM-001");
  const StereoModel m = testing::make_test_rig();
  const TargetModel target = testing::make_test_target(Pattern::C);
  constexpr int kRevolutions = 300;
  constexpr int kPerRev = 7;
  constexpr double kSigmaPx = 0.1;  // vibration-level centroid noise, the regime where the methods differ
  const Eigen::Vector3d bearing_t(1.5, 0.2, -0.4);  // centrifugal stretch of the elastomeric bearing, mm
  std::mt19937_64 rng(31);
  std::printf("SVD vs pseudoinverse, pattern C, %.2f px noise, %d revolutions x %d samples (RMS errors, deg)\n",
              kSigmaPx, kRevolutions, kPerRev);
  std::printf("cond  method   mean: lag    flap   pitch | 1st harmonic: lag    flap   pitch\n");
  for (const FlightCondition& c : kConditions) {
    HarmonicErrors svd_e, pinv_e;
    for (int rev = 0; rev < kRevolutions; ++rev) {
      std::vector<AzimuthSample> svd_s, pinv_s;
      for (int k = 0; k < kPerRev; ++k) {
        const double psi = 2.0 * std::numbers::pi * k / kPerRev;
        const BladeAngles truth{c.lag.at(psi), c.flap.at(psi), c.pitch.at(psi)};
        auto px = testing::project_stereo(m, testing::posed_points(target, rotation_from_angles(truth), bearing_t));
        testing::add_pixel_noise(px, kSigmaPx, rng);
        std::array<TriangulatedPoint, kDiskCount> points;
        triangulate_hub(m, px.left, px.right, points);
        std::array<Eigen::Vector3d, kDiskCount> p_hub;
        for (std::size_t i = 0; i < points.size(); ++i) p_hub[i] = points[i].p_hub;
        svd_s.push_back({psi, fit_attitude_svd(target.p_f0_hub, p_hub).angles});
        pinv_s.push_back({psi, fit_attitude_pseudoinverse(target.p_f0_hub, p_hub).angles});
      }
      accumulate(analyze_revolution(svd_s, kPerRev), c, svd_e);
      accumulate(analyze_revolution(pinv_s, kPerRev), c, pinv_e);
    }
    for (HarmonicErrors* e : {&svd_e, &pinv_e}) {
      e->mean_rms = (e->mean_rms / kRevolutions).cwiseSqrt();
      e->first_rms = (e->first_rms / kRevolutions).cwiseSqrt();
    }
    std::printf("%s    SVD      %.4f %.4f %.4f | %.4f %.4f %.4f\n", c.name, svd_e.mean_rms(0), svd_e.mean_rms(1),
                svd_e.mean_rms(2), svd_e.first_rms(0), svd_e.first_rms(1), svd_e.first_rms(2));
    std::printf("%s    pinv     %.4f %.4f %.4f | %.4f %.4f %.4f\n", c.name, pinv_e.mean_rms(0), pinv_e.mean_rms(1),
                pinv_e.mean_rms(2), pinv_e.first_rms(0), pinv_e.first_rms(1), pinv_e.first_rms(2));
    // The paper's finding, as far as it holds here: SVD no worse on flap and pitch, both within the mandatory
    // accuracy on the means. Lag is not asserted either way (the paper found SVD slightly worse on lag).
    for (int k = 1; k < 3; ++k) {
      EXPECT_LE(svd_e.first_rms(k), pinv_e.first_rms(k) * 1.02) << c.name << " angle " << k;
      EXPECT_LE(svd_e.mean_rms(k), pinv_e.mean_rms(k) * 1.02) << c.name << " angle " << k;
    }
    EXPECT_LT(svd_e.mean_rms.maxCoeff(), 0.5);
  }
}

}  // namespace
}  // namespace rsms::estimation
