// The DEGRADED mode's core: the monocular pose of one camera against the known target (issue 7 item 5),
// driven by the virtual rig (Table 3 poses, trimmed flight, 0.05 px centroid noise).
#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <vector>

#include "components/estimation/monocular_estimator.hpp"
#include "components/estimation/sample_estimator.hpp"
#include "simulation/centroid_projector.hpp"
#include "simulation/rotor_model.hpp"
#include "simulation/table3_poses.hpp"
#include "simulation/virtual_installation.hpp"
#include "tests/support/allocation_counter.hpp"
#include "tests/support/requirement_tag.hpp"

namespace est = rsms::estimation;
namespace sim = rsms::simulation;
using est::CameraSide;
using est::SampleStatus;

namespace {

constexpr const char* kRightLost = "right: no frame within the timeout";
constexpr const char* kLeftLost = "left: no frame within the timeout";

struct Rig {
  sim::VirtualInstallation installation = sim::default_virtual_installation();
  est::TargetModel target = sim::target_for(installation, est::Pattern::C);
  sim::CentroidProjector projector{installation.stereo, target};
  est::MonocularEstimator mono{installation.stereo, target};
  est::SampleEstimator stereo{installation.stereo, target};

  sim::SimulatedSample project(double lag, double flap, double pitch, const Eigen::Vector3d& t, double noise_px,
                               std::uint64_t seed, sim::BlobFault fault = sim::BlobFault::kNone) const {
    sim::ProjectionOptions o;
    o.noise_sigma_px = noise_px;
    o.seed = seed;
    o.fault = fault;
    return projector.project(sim::blade_rotation(lag, flap, pitch), t, o);
  }
  est::MonocularEstimate estimate(CameraSide side, const sim::SimulatedSample& s) const {
    return side == CameraSide::kLeft ? mono.estimate(side, s.left.blobs, kRightLost)
                                     : mono.estimate(side, s.right.blobs, kLeftLost);
  }
};

std::array<double, 3> errors(const est::MonocularEstimate& e, double lag, double flap, double pitch) {
  return {e.angles.lag_deg - lag, e.angles.flap_deg - flap, e.angles.pitch_deg - pitch};
}

// The poses of the measurement: Table 3 and a trimmed-flight revolution sampled every 5 deg of azimuth.
std::vector<sim::BladePose> table3_and_flight() {
  std::vector<sim::BladePose> poses;
  for (const auto& p : sim::table3_poses()) poses.push_back({p.lag_deg, p.flap_deg, p.pitch_deg, {0.3, -0.1, 0.2}});
  const sim::BladeMotion trimmed_flight;
  constexpr int kAzimuths = 72;
  for (int i = 0; i < kAzimuths; ++i) {
    poses.push_back(sim::blade_pose_at(trimmed_flight, 2.0 * std::numbers::pi * i / kAzimuths));
  }
  return poses;
}

}  // namespace

TEST(MonocularEstimator, ZeroNoiseGivesEveryTable3PoseExactlyFromEitherCamera) {
  RSMS_VERIFIES("LLR-EST-080", "HLR-FLT-001");
  Rig rig;
  for (const auto& p : sim::table3_poses()) {
    const auto s = rig.project(p.lag_deg, p.flap_deg, p.pitch_deg, {0.4, -0.2, 0.3}, 0.0, 1);
    for (CameraSide side : {CameraSide::kLeft, CameraSide::kRight}) {
      const auto e = rig.estimate(side, s);
      ASSERT_EQ(e.status, SampleStatus::kDegraded) << p.case_number << " " << to_string(side) << ": " << e.reason();
      for (double err : errors(e, p.lag_deg, p.flap_deg, p.pitch_deg)) EXPECT_LT(std::abs(err), 1e-6) << p.case_number;
      EXPECT_NEAR(e.t_mm.x(), 0.4, 1e-6);
      EXPECT_NEAR(e.t_mm.z(), 0.3, 1e-6);
      EXPECT_EQ(e.disks_used, 8);
      EXPECT_LT(e.reprojection_rms_px, 1e-6);
    }
  }
}

// The peer: OpenCV's own PnP (IPPE, then its Levenberg-Marquardt refinement) on the same pixels, turned into
// the hub-frame pose through the same camera pose. Same minimum, so the same angles.
TEST(MonocularEstimator, AgreesWithOpenCvSolvePnPOnTheSamePixels) {
  RSMS_VERIFIES("LLR-EST-080");
  Rig rig;
  const auto& st = rig.installation.stereo;
  const Eigen::Isometry3d left_T_hub = st.hub_T_left.inverse();
  for (int c : {1, 6, 18, 33, 40}) {
    const auto& p = sim::table3_pose(c);
    const auto s = rig.project(p.lag_deg, p.flap_deg, p.pitch_deg, {0.3, 0.1, -0.2}, 0.05, 7);
    const auto e = rig.estimate(CameraSide::kLeft, s);
    ASSERT_EQ(e.status, SampleStatus::kDegraded) << e.reason();
    std::vector<cv::Point3d> object;
    std::vector<cv::Point2d> image;
    for (std::size_t b = 0; b < s.left.blobs.size(); ++b) {
      const auto& q = rig.target.p_f0_hub[static_cast<std::size_t>(s.left.disk_of_blob[b])];
      object.emplace_back(q.x(), q.y(), q.z());
      image.emplace_back(s.left.blobs[b].uv.x(), s.left.blobs[b].uv.y());
    }
    cv::Matx33d K;
    cv::Matx<double, 1, 5> D;
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 3; ++k) K(r, k) = st.left.K(r, k);
    for (int i = 0; i < 5; ++i) D(0, i) = st.left.D(i);
    // OpenCV's default PnP (iterative Levenberg-Marquardt, its own start) and SQPnP (a global solver) as peers.
    // (IPPE, which recovery uses for its prediction, ends 4 px off on cases 1, 33 and 40 in this rig even after
    // cv::solvePnPRefineLM: docs/monocular-mode.md.)
    cv::Mat rvec, tvec, rvec_sq, tvec_sq;
    ASSERT_TRUE(cv::solvePnP(object, image, K, D, rvec, tvec, false, cv::SOLVEPNP_ITERATIVE));
    ASSERT_TRUE(cv::solvePnP(object, image, K, D, rvec_sq, tvec_sq, false, cv::SOLVEPNP_SQPNP));
    const auto hub_angles = [&](const cv::Mat& r) {
      cv::Matx33d Rcv;
      cv::Rodrigues(r, Rcv);
      Eigen::Matrix3d cam_R_obj;
      for (int i = 0; i < 3; ++i)
        for (int k = 0; k < 3; ++k) cam_R_obj(i, k) = Rcv(i, k);
      // p_cam = cam_R_obj p_f0 + tvec = left_T_hub (R p_f0 + t), so R = left_R_hub^T cam_R_obj.
      return est::angles_from_rotation(left_T_hub.linear().transpose() * cam_R_obj);
    };
    const est::BladeAngles it = hub_angles(rvec), sq = hub_angles(rvec_sq);
    // The same minimum of the same distorted-pixel error: the same angles.
    EXPECT_NEAR(e.angles.lag_deg, it.lag_deg, 1e-5) << c;
    EXPECT_NEAR(e.angles.flap_deg, it.flap_deg, 1e-5) << c;
    EXPECT_NEAR(e.angles.pitch_deg, it.pitch_deg, 1e-5) << c;
    // SQPnP minimises in undistorted normalised coordinates: the same pose to well within the noise.
    EXPECT_NEAR(e.angles.lag_deg, sq.lag_deg, 0.01) << c;
    EXPECT_NEAR(e.angles.flap_deg, sq.flap_deg, 0.01) << c;
    EXPECT_NEAR(e.angles.pitch_deg, sq.pitch_deg, 0.01) << c;
  }
}

// The measurement of docs/monocular-mode.md: max |error| per angle and camera over Table 3 and trimmed flight at
// the rig's 0.05 px, and the ratio of the monocular sigma to the stereo one. Whatever comes out DEGRADED is
// within 0.5 deg on every angle (HLR-REC-002); what could not be is INVALID. At 0.05 px every one of these poses
// reaches 0.5 deg monocularly with a wide margin (docs/monocular-mode.md), so every sample must come out DEGRADED:
// an INVALID one is a sample of the lost camera's outage thrown away (HLR-FLT-001), and a check of the DEGRADED
// samples alone would pass when the estimator made them all INVALID.
TEST(MonocularEstimator, FiveHundredthsOfAPixelNoDegradedSampleIsOffByMoreThanHalfADegree) {
  RSMS_VERIFIES("LLR-EST-081", "LLR-EST-082", "HLR-ACC-001", "HLR-REC-002");
  Rig rig;
  const auto poses = table3_and_flight();
  for (CameraSide side : {CameraSide::kLeft, CameraSide::kRight}) {
    for (int set = 0; set < 2; ++set) {
      std::array<double, 3> max_err{}, max_ratio{}, min_ratio{1e9, 1e9, 1e9};
      int degraded = 0, invalid = 0, total = 0;
      const std::size_t from = set == 0 ? 0 : 40, to = set == 0 ? 40 : poses.size();
      for (std::size_t i = from; i < to; ++i) {
        const auto& p = poses[i];
        for (std::uint64_t seed = 1; seed <= 10; ++seed) {
          const auto s = rig.project(p.lag_deg, p.flap_deg, p.pitch_deg, p.t_mm, 0.05, seed * 1000 + i);
          const auto e = rig.estimate(side, s);
          ++total;
          if (e.status != SampleStatus::kDegraded) {
            ++invalid;
            if (invalid <= 3) std::printf("  INVALID: %s\n", e.reason().data());
            EXPECT_EQ(e.status, SampleStatus::kInvalid);
            EXPECT_NE(e.reason().find(std::string(to_string(side)) + " camera only: "), std::string::npos);
            continue;
          }
          ++degraded;
          const auto err = errors(e, p.lag_deg, p.flap_deg, p.pitch_deg);
          const auto st = rig.stereo.estimate(s.left.blobs, s.right.blobs);
          ASSERT_NE(st.status, SampleStatus::kInvalid);
          const std::array<double, 3> ms{e.sigma.lag_deg, e.sigma.flap_deg, e.sigma.pitch_deg};
          const std::array<double, 3> ss{st.sigma.lag_deg, st.sigma.flap_deg, st.sigma.pitch_deg};
          for (std::size_t k = 0; k < 3; ++k) {
            EXPECT_LE(std::abs(err[k]), 0.5) << "pose " << i << " seed " << seed;
            max_err[k] = std::max(max_err[k], std::abs(err[k]));
            // Honest: one camera never claims the stereo pair's precision.
            EXPECT_GT(ms[k], ss[k]) << "pose " << i << " angle " << k;
            max_ratio[k] = std::max(max_ratio[k], ms[k] / ss[k]);
            min_ratio[k] = std::min(min_ratio[k], ms[k] / ss[k]);
          }
        }
      }
      EXPECT_EQ(degraded, total) << to_string(side) << (set == 0 ? ", Table 3" : ", trimmed flight");
      std::printf(
          "%s camera, %s: %d/%d DEGRADED, %d INVALID; max |error| lag %.3f flap %.3f pitch %.3f deg; "
          "sigma mono/stereo lag %.1f..%.1f flap %.1f..%.1f pitch %.1f..%.1f\n",
          to_string(side), set == 0 ? "Table 3" : "trimmed flight", degraded, total, invalid, max_err[0], max_err[1],
          max_err[2], min_ratio[0], max_ratio[0], min_ratio[1], max_ratio[1], min_ratio[2], max_ratio[2]);
    }
  }
}

// The reported 1-sigma is the scatter of the monocular angles under the centroid noise (500 draws per pose).
TEST(MonocularEstimator, SigmaMatchesMonteCarloScatter) {
  RSMS_VERIFIES("LLR-EST-082", "HLR-QLT-001");
  Rig rig;
  for (int c : {1, 18, 27, 40}) {
    const auto& p = sim::table3_pose(c);
    for (CameraSide side : {CameraSide::kLeft, CameraSide::kRight}) {
      std::array<double, 3> sum_sq{};
      est::AngleSigma reported;
      int n = 0;
      for (std::uint64_t seed = 1; seed <= 500; ++seed) {
        const auto s = rig.project(p.lag_deg, p.flap_deg, p.pitch_deg, {0, 0, 0}, 0.05, seed);
        const auto e = rig.estimate(side, s);
        if (e.status != SampleStatus::kDegraded) continue;
        const auto err = errors(e, p.lag_deg, p.flap_deg, p.pitch_deg);
        for (std::size_t k = 0; k < 3; ++k) sum_sq[k] += err[k] * err[k];
        reported = e.sigma;
        ++n;
      }
      ASSERT_GT(n, 400) << c;
      const std::array<double, 3> rep{reported.lag_deg, reported.flap_deg, reported.pitch_deg};
      for (std::size_t k = 0; k < 3; ++k) {
        const double mc = std::sqrt(sum_sq[k] / n);
        EXPECT_NEAR(rep[k] / mc, 1.0, 0.2) << "case " << c << " " << to_string(side) << " angle " << k;
      }
    }
  }
}

// Noisier images than the assumed 0.05 px: the sigma follows the noise the fit shows, the sigma gate and the
// reprojection gate take over, and no DEGRADED sample is ever off by more than 0.5 deg. The bound must be shown on
// samples that exist: up to 0.2 px some of them stay DEGRADED (docs/monocular-mode.md: 340, 103 and 21 of 400 at
// 0.10, 0.15 and 0.20 px), so none there would be the gates throwing away what they should pass.
TEST(MonocularEstimator, NoisierImagesAreGatedNeverWrong) {
  RSMS_VERIFIES("LLR-EST-083", "HLR-REC-002");
  Rig rig;
  for (double noise : {0.1, 0.15, 0.2, 0.3, 0.5, 1.0}) {
    int degraded = 0, total = 0;
    double worst = 0.0;
    for (const auto& p : sim::table3_poses()) {
      for (std::uint64_t seed = 1; seed <= 5; ++seed) {
        const auto s = rig.project(p.lag_deg, p.flap_deg, p.pitch_deg, {0, 0, 0}, noise, seed * 100 + p.case_number);
        for (CameraSide side : {CameraSide::kLeft, CameraSide::kRight}) {
          const auto e = rig.estimate(side, s);
          ++total;
          if (e.status != SampleStatus::kDegraded) {
            EXPECT_EQ(e.status, SampleStatus::kInvalid);
            EXPECT_FALSE(e.reason().empty());
            continue;
          }
          ++degraded;
          for (double err : errors(e, p.lag_deg, p.flap_deg, p.pitch_deg)) {
            EXPECT_LE(std::abs(err), 0.5) << noise << " px, case " << p.case_number << " " << to_string(side);
            worst = std::max(worst, std::abs(err));
          }
          EXPECT_LE(std::max({e.sigma.lag_deg, e.sigma.flap_deg, e.sigma.pitch_deg}),
                    rig.mono.parameters().max_sigma_deg);
        }
      }
    }
    std::printf("noise %.2f px: %d/%d DEGRADED, worst |error| %.3f deg\n", noise, degraded, total, worst);
    if (noise <= 0.2) {
      EXPECT_GT(degraded, 0) << noise << " px";
    }
  }
}

// Wrong blobs: one disk displaced by 0.1..60 px in eight directions, the projector's spurious and missing
// faults. Either the sample is INVALID with the reason, or its angles are within 0.5 deg.
TEST(MonocularEstimator, WrongBlobsAreInvalidOrHarmless) {
  RSMS_VERIFIES("LLR-EST-083", "HLR-REC-002");
  Rig rig;
  int invalid = 0, degraded = 0;
  double worst = 0.0;
  for (int c : {1, 9, 18, 27, 33, 40}) {
    const auto& p = sim::table3_pose(c);
    const auto clean = rig.project(p.lag_deg, p.flap_deg, p.pitch_deg, {0, 0, 0}, 0.05, 3);
    for (CameraSide side : {CameraSide::kLeft, CameraSide::kRight}) {
      for (std::size_t blob = 0; blob < 8; ++blob) {
        for (double d : {0.1, 0.2, 0.3, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 60.0}) {
          for (int dir = 0; dir < 8; ++dir) {
            auto s = clean;
            auto& blobs = side == CameraSide::kLeft ? s.left.blobs : s.right.blobs;
            blobs[blob].uv +=
                d * Eigen::Vector2d(std::cos(dir * std::numbers::pi / 4), std::sin(dir * std::numbers::pi / 4));
            const auto e = rig.estimate(side, s);
            if (e.status == SampleStatus::kInvalid) {
              ++invalid;
              EXPECT_NE(e.reason().find("camera only: "), std::string::npos);
              continue;
            }
            ++degraded;
            for (double err : errors(e, p.lag_deg, p.flap_deg, p.pitch_deg)) {
              EXPECT_LE(std::abs(err), 0.5) << "case " << c << " blob " << blob << " by " << d << " px";
              worst = std::max(worst, std::abs(err));
            }
          }
        }
      }
    }
  }
  std::printf("displaced blob: %d INVALID, %d DEGRADED (worst |error| %.3f deg)\n", invalid, degraded, worst);
  EXPECT_GT(invalid, 0);
  EXPECT_GT(degraded, 0) << "a displaced blob of 0.1 px must not make every sample INVALID: the bound above then "
                            "holds on nothing";
  for (auto fault : {sim::BlobFault::kSpurious, sim::BlobFault::kMissing}) {
    int fault_invalid = 0;
    for (const auto& p : sim::table3_poses()) {
      for (std::uint64_t seed = 1; seed <= 3; ++seed) {
        const auto s = rig.project(p.lag_deg, p.flap_deg, p.pitch_deg, {0, 0, 0}, 0.05, seed, fault);
        for (CameraSide side : {CameraSide::kLeft, CameraSide::kRight}) {
          const auto e = rig.estimate(side, s);
          if (e.status == SampleStatus::kInvalid) {
            ++fault_invalid;
            continue;
          }
          for (double err : errors(e, p.lag_deg, p.flap_deg, p.pitch_deg)) {
            EXPECT_LE(std::abs(err), 0.5) << s.fault_description << " case " << p.case_number;
          }
        }
      }
    }
    // The fault is in one image; that image's samples (half of them) cannot be DEGRADED.
    EXPECT_GE(fault_invalid, 40 * 3) << (fault == sim::BlobFault::kMissing ? "missing" : "spurious");
  }
}

TEST(MonocularEstimator, TooFewOrTooManyBlobsAreInvalidWithTheCountAndTheCamera) {
  RSMS_VERIFIES("LLR-EST-083", "HLR-ACT-001");
  Rig rig;
  const auto s = rig.project(2, 4, 6, {0, 0, 0}, 0.05, 1);
  auto seven = s.left.blobs;
  seven.pop_back();
  auto e = rig.mono.estimate(CameraSide::kLeft, seven, kRightLost);
  EXPECT_EQ(e.status, SampleStatus::kInvalid);
  EXPECT_EQ(e.reason(), "left camera only: 7 blobs after area selection (need 8); right: no frame within the timeout");
  auto nine = s.right.blobs;
  nine.push_back({Eigen::Vector2d(30, 40), 200.0});
  e = rig.mono.estimate(CameraSide::kRight, nine, kLeftLost);
  EXPECT_EQ(e.status, SampleStatus::kInvalid);
  EXPECT_EQ(e.reason(), "right camera only: 9 blobs after area selection (need 8); left: no frame within the timeout");
  // A speck below the area limit is not a disk: still eight.
  nine.back().area_px = 5.0;
  e = rig.mono.estimate(CameraSide::kRight, nine, kLeftLost);
  EXPECT_EQ(e.status, SampleStatus::kDegraded) << e.reason();
  EXPECT_EQ(e.reason(), "right camera only: left: no frame within the timeout");
  // A very long reason from the acquisition is cut to fit BladeState.reason (128 characters).
  e = rig.mono.estimate(CameraSide::kLeft, s.left.blobs, std::string(400, 'x'));
  EXPECT_LT(e.reason().size(), 128u);
}

TEST(MonocularEstimator, ParametersOutOfRangeAreRefused) {
  RSMS_VERIFIES("LLR-EST-083");
  Rig rig;
  est::MonocularParameters m;
  m.max_sigma_deg = 0.0;
  EXPECT_THROW(est::MonocularEstimator(rig.installation.stereo, rig.target, {}, m), std::invalid_argument);
  m = {};
  m.max_reprojection_rms_px = -1.0;
  EXPECT_THROW(est::MonocularEstimator(rig.installation.stereo, rig.target, {}, m), std::invalid_argument);
  est::EstimatorParameters p;
  p.centroid_sigma_px = 0.0;
  EXPECT_THROW(est::MonocularEstimator(rig.installation.stereo, rig.target, p), std::invalid_argument);
  std::vector<Eigen::Vector3d> three(3);
  std::vector<Eigen::Vector2d> uv(3);
  EXPECT_THROW(est::solve_monocular_pose(rig.installation.stereo.left, Eigen::Isometry3d::Identity(), three, uv, 10),
               std::invalid_argument);
}

// Once warm, a monocular sample allocates nothing (the reason is a fixed buffer).
TEST(MonocularEstimator, NoHeapAllocationPerSample) {
  RSMS_VERIFIES("LLR-EST-084");
  Rig rig;
  const auto s = rig.project(-3, 7, 12, {0.1, 0, 0.2}, 0.05, 2);
  auto bad = s.left.blobs;
  bad[3].uv.x() += 20.0;
  (void)rig.mono.estimate(CameraSide::kLeft, s.left.blobs, kRightLost);
  const std::size_t before = rsms::test::allocation_count();
  for (int i = 0; i < 100; ++i) {
    const auto e = rig.mono.estimate(i % 2 ? CameraSide::kLeft : CameraSide::kRight,
                                     i % 2 ? s.left.blobs : s.right.blobs, kRightLost);
    EXPECT_EQ(e.status, SampleStatus::kDegraded);
    EXPECT_EQ(rig.mono.estimate(CameraSide::kLeft, bad, kRightLost).status, SampleStatus::kInvalid);
  }
  EXPECT_EQ(rsms::test::allocation_count() - before, 0u) << "heap allocations on the monocular path";
}
