// The refusals of the measurement core, each driven to its own reason: recovery's INVALID decisions (too many or
// too few blobs, an implausible best pose, no consistent disk set), the installations the matcher cannot
// work with, and estimator parameters out of range. Found by the structural-coverage report (certification/).
#include <gtest/gtest.h>

#include <array>
#include <functional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "components/estimation/disk_matcher.hpp"
#include "components/estimation/outlier_recovery.hpp"
#include "components/estimation/sample_estimator.hpp"
#include "components/estimation/undistorted_blobs.hpp"
#include "simulation/accuracy_campaign.hpp"
#include "tests/support/requirement_tag.hpp"

using namespace rsms;

namespace {

struct Rig {
  simulation::VirtualInstallation installation = simulation::default_virtual_installation();
  estimation::TargetModel target = simulation::target_for(installation, estimation::Pattern::C);
  estimation::MatchingLayout layout = estimation::make_matching_layout(installation.stereo, target);

  // Exact disk centres of both images at a blade pose (deg), kDiskLetters order.
  std::array<std::vector<Eigen::Vector2d>, 2> centres(double lag, double flap, double pitch) const {
    const simulation::CentroidProjector projector(installation.stereo, target);
    const auto uv = projector.project_centres(simulation::blade_rotation(lag, flap, pitch), {0, 0, 0});
    return {std::vector<Eigen::Vector2d>(uv[0].begin(), uv[0].end()),
            std::vector<Eigen::Vector2d>(uv[1].begin(), uv[1].end())};
  }
  estimation::RecoveryResult recover(const std::vector<Eigen::Vector2d>& left,
                                     const std::vector<Eigen::Vector2d>& right,
                                     const estimation::RecoveryParameters& p = {}) const {
    return estimation::recover_sample(installation.stereo, target, layout, left, right, p);
  }
};

template <typename F>
std::string thrown_message(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(nothing thrown)";
}

}  // namespace

TEST(RecoveryDecisions, TooManyOrTooFewBlobsAreRefusedWithTheCounts) {
  RSMS_VERIFIES("LLR-EST-072");
  const Rig rig;
  auto [left, right] = rig.centres(3, 5, -8);
  const std::vector<Eigen::Vector2d> six(left.begin(), left.begin() + 6);
  auto r = rig.recover(six, right);
  EXPECT_FALSE(r.recovered);
  EXPECT_EQ(r.reason, "too few blobs (left 6, right 8, at least 7)");
  std::vector<Eigen::Vector2d> eleven = right;
  for (int i = 0; i < 3; ++i) eleven.push_back({50.0 + 40 * i, 60.0});
  r = rig.recover(left, eleven);
  EXPECT_FALSE(r.recovered);
  EXPECT_EQ(r.reason, "too many blobs (left 8, right 11, at most 10)");
  // Each image alone, both ways.
  std::vector<Eigen::Vector2d> eleven_left = left;
  for (int i = 0; i < 3; ++i) eleven_left.push_back({50.0 + 40 * i, 60.0});
  EXPECT_EQ(rig.recover(eleven_left, right).reason, "too many blobs (left 11, right 8, at most 10)");
  const std::vector<Eigen::Vector2d> six_right(right.begin(), right.begin() + 6);
  EXPECT_EQ(rig.recover(left, six_right).reason, "too few blobs (left 8, right 6, at least 7)");
  // The same refusal from blobs already undistorted (the estimator's call).
  const auto& stereo = rig.installation.stereo;
  r = estimation::recover_sample(stereo, rig.target, rig.layout, estimation::undistort_blobs(stereo.left, six),
                                 estimation::undistort_blobs(stereo.right, right), {});
  EXPECT_FALSE(r.recovered);
  EXPECT_EQ(r.reason, "too few blobs (left 6, right 8, at least 7)");
}

TEST(RecoveryDecisions, EveryMatchingMethodHasItsName) {
  RSMS_VERIFIES("LLR-EST-050");
  EXPECT_STREQ(estimation::matching_method_name(estimation::MatchingMethod::kSplittingLine), "splitting-line");
  EXPECT_STREQ(estimation::matching_method_name(estimation::MatchingMethod::kHorizontalSpacing), "horizontal-spacing");
  EXPECT_STREQ(estimation::matching_method_name(estimation::MatchingMethod::kLineFit), "line-fit");
  EXPECT_EQ(estimation::to_string(estimation::MatchingMethod::kLineFit), "line-fit");
}

TEST(RecoveryDecisions, ABestPoseOutsideThePlausibleRangeIsInvalid) {
  RSMS_VERIFIES("LLR-EST-071", "HLR-REC-002");
  const Rig rig;
  const auto [left, right] = rig.centres(10, 15, -20);
  estimation::RecoveryParameters p;
  p.max_abs_angle_deg = 12.0;  // the true pose (pitch -20 deg) is outside: no answer, not a guess
  const auto r = rig.recover(left, right, p);
  EXPECT_FALSE(r.recovered);
  EXPECT_NE(r.reason.find("implausible pose (lag 10.0, flap 15.0, pitch -20.0 deg)"), std::string::npos) << r.reason;
}

TEST(RecoveryDecisions, SwappedImagesGiveNoConsistentDiskSet) {
  RSMS_VERIFIES("LLR-EST-071", "HLR-REC-002");
  const Rig rig;
  auto [left, right] = rig.centres(3, 5, -8);
  left.push_back({20.0, 20.0});
  // Each image's blobs given as the other camera's: no labelling of them fits the rigid target.
  const auto r = rig.recover(right, left);
  EXPECT_FALSE(r.recovered);
  EXPECT_NE(r.reason.find("no consistent disk set: best rigid-fit residual"), std::string::npos) << r.reason;
}

// Seven blobs in each image, but not of the same seven disks: at most six disks are seen by both cameras, so no
// hypothesis reaches min_disks (issue 22: before this test only the integration tests reached this refusal, and
// the package's coverage depended on whether they happened to).
TEST(RecoveryDecisions, EachImageMissingAnotherDiskLeavesNoSetOfSevenDisks) {
  RSMS_VERIFIES("LLR-EST-071", "HLR-REC-002");
  const Rig rig;
  auto [left, right] = rig.centres(3, 5, -8);
  left.erase(left.begin());
  right.erase(right.begin() + 1);
  const auto r = rig.recover(left, right);
  EXPECT_FALSE(r.recovered);
  EXPECT_EQ(r.reason, "no disk set of at least 7 disks could be formed");
}

// The estimator's own path to INVALID after recovery (sample_estimator.cpp, step 5): the eight-disk fit fails and
// recovery finds nothing consistent; the sample is INVALID with recovery's reason, never a guess.
TEST(RecoveryDecisions, TheEstimatorMarksASampleInvalidWhenRecoveryFindsNoConsistentSet) {
  RSMS_VERIFIES("LLR-EST-071", "HLR-REC-002");
  const Rig rig;
  const auto [left, right] = rig.centres(3, 5, -8);
  std::vector<estimation::Blob> left_blobs, right_blobs;
  for (const auto& uv : right) left_blobs.push_back({uv, 400.0});  // each camera given the other's blobs
  for (const auto& uv : left) right_blobs.push_back({uv, 400.0});
  const estimation::SampleEstimator estimator(rig.installation.stereo, rig.target);
  const auto e = estimator.estimate(left_blobs, right_blobs);
  EXPECT_EQ(e.status, estimation::SampleStatus::kInvalid);
  EXPECT_NE(e.reason.find("no consistent disk set"), std::string::npos) << e.reason;
}

// The status names every record and log line carries, and the estimator's accessors: before this test only the
// integration tests called them, and a justification written for the switch's default edge (certification/
// coverage/justifications.csv) matched the whole uncovered function (issue 22).
TEST(RecoveryDecisions, EveryStatusHasItsNameAndTheEstimatorShowsWhatItWasMadeWith) {
  RSMS_VERIFIES("HLR-QLT-001");
  EXPECT_EQ(estimation::to_string(estimation::SampleStatus::kValid), "VALID");
  EXPECT_EQ(estimation::to_string(estimation::SampleStatus::kRecovered), "RECOVERED");
  EXPECT_EQ(estimation::to_string(estimation::SampleStatus::kDegraded), "DEGRADED");
  EXPECT_EQ(estimation::to_string(estimation::SampleStatus::kInvalid), "INVALID");
  EXPECT_EQ(estimation::to_string(estimation::SampleStatus::kMissing), "MISSING");
  const Rig rig;
  estimation::EstimatorParameters params;
  params.centroid_sigma_px = 0.07;
  const estimation::SampleEstimator estimator(rig.installation.stereo, rig.target, params);
  EXPECT_EQ(estimator.parameters().centroid_sigma_px, 0.07);
  EXPECT_EQ(estimator.model().image_width, rig.installation.stereo.image_width);
  EXPECT_EQ(estimator.target().p_f0_hub[3], rig.target.p_f0_hub[3]);
  EXPECT_EQ(estimator.layout().left.e_column_on_left, rig.layout.left.e_column_on_left);
  EXPECT_EQ(estimator.layout().right.first_row_on_top, rig.layout.right.first_row_on_top);
}

TEST(RecoveryDecisions, AnInstallationTheMatcherCannotUseIsRefusedNamingTheImage) {
  RSMS_VERIFIES("LLR-EST-052", "HLR-CFG-001");
  const Rig rig;
  const Eigen::Isometry3d left_T_hub = rig.installation.stereo.hub_T_left.inverse();
  estimation::TargetModel behind = rig.target;
  for (auto& p : behind.p_f0_hub) {  // the target moved to 2 m behind the left camera
    p = rig.installation.stereo.hub_T_left * (left_T_hub * p - Eigen::Vector3d(0, 0, 2000.0));
  }
  EXPECT_EQ(thrown_message([&] { (void)estimation::make_matching_layout(rig.installation.stereo, behind); }),
            "matching layout: disk E is behind the left camera at zero angles");
  estimation::TargetModel turned = rig.target;  // turned a quarter in its own plane: the columns are now rows
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const auto& p : turned.p_f0_hub) centre += p / estimation::kDiskCount;
  const Eigen::Vector3d normal =
      (turned.p_f0_hub[1] - turned.p_f0_hub[0]).cross(turned.p_f0_hub[4] - turned.p_f0_hub[0]).normalized();
  for (auto& p : turned.p_f0_hub) p = centre + Eigen::AngleAxisd(M_PI / 2, normal) * (p - centre);
  EXPECT_NE(thrown_message([&] {
              (void)estimation::make_matching_layout(rig.installation.stereo, turned);
            }).find("do not appear side by side in the left image"),
            std::string::npos);
}

TEST(RecoveryDecisions, EstimatorParametersOutOfRangeAreRefusedNamingTheBound) {
  RSMS_VERIFIES("HLR-CFG-001");
  const Rig rig;
  auto refused = [&](auto change) {
    estimation::EstimatorParameters p;
    change(p);
    return thrown_message([&] { (void)estimation::SampleEstimator(rig.installation.stereo, rig.target, p); });
  };
  EXPECT_EQ(refused([](auto& p) { p.min_area_px = 10, p.max_area_px = 5; }),
            "estimator: area limits must satisfy 0 <= min_area_px < max_area_px");
  EXPECT_EQ(refused([](auto& p) { p.centroid_sigma_px = 0; }), "estimator: centroid_sigma_px must be > 0");
  EXPECT_EQ(refused([](auto& p) { p.recovery.min_disks = 3; }), "estimator: min_disks must be 4..8");
  EXPECT_EQ(refused([](auto& p) { p.recovery.max_blobs = 7; }),
            "estimator: recovery parameters out of range (see outlier_recovery.hpp)");
  EXPECT_EQ(refused([](auto&) {}), "(nothing thrown)");
}

// MC/DC (certification/docs/README.md): each operand of the estimator's parameter checks acting alone.
TEST(RecoveryDecisions, EachEstimatorParameterAloneOutOfRangeIsRefused) {
  RSMS_VERIFIES("HLR-CFG-001");
  const Rig rig;
  const std::string out_of_range = "estimator: recovery parameters out of range (see outlier_recovery.hpp)";
  using Change = std::function<void(estimation::EstimatorParameters&)>;
  const std::vector<std::pair<Change, std::string>> cases{
      {[](auto& p) { p.min_area_px = -1.0; }, "estimator: area limits must satisfy 0 <= min_area_px < max_area_px"},
      {[](auto& p) { p.recovery.min_disks = 9; }, "estimator: min_disks must be 4..8"},
      {[](auto& p) { p.recovery.max_residual_mm = 0.0; }, out_of_range},
      {[](auto& p) { p.recovery.ambiguity_ratio = 1.0; }, out_of_range},
      {[](auto& p) { p.recovery.prediction_gate_px = 0.0; }, out_of_range},
      {[](auto& p) { p.recovery.pose_agreement_deg = 0.0; }, out_of_range},
      {[](auto& p) { p.recovery.max_blobs = estimation::kMaxSelectedBlobs + 1; }, out_of_range}};
  for (const auto& [change, expected] : cases) {
    estimation::EstimatorParameters params;
    change(params);
    EXPECT_EQ(thrown_message([&] { (void)estimation::SampleEstimator(rig.installation.stereo, rig.target, params); }),
              expected);
  }
}

// MC/DC: each image alone with too many blobs or too few disks makes the sample INVALID with the counts.
TEST(RecoveryDecisions, EachImageAloneWithTooManyOrTooFewBlobsIsInvalid) {
  RSMS_VERIFIES("LLR-EST-072");
  const Rig rig;
  const estimation::SampleEstimator estimator(rig.installation.stereo, rig.target, estimation::EstimatorParameters{});
  const auto [l, r] = rig.centres(0, 0, 0);
  auto blobs = [](const std::vector<Eigen::Vector2d>& uv, int count, int extra) {
    std::vector<estimation::Blob> out;
    for (int i = 0; i < count; ++i) out.push_back({uv[static_cast<std::size_t>(i)], 200.0});
    for (int i = 0; i < extra; ++i) out.push_back({Eigen::Vector2d(20.0 + 15.0 * i, 20.0), 200.0});
    return out;
  };
  EXPECT_EQ(estimator.estimate(blobs(l, 8, 0), blobs(r, 8, 0)).status, estimation::SampleStatus::kValid);
  auto reason_of = [&](const std::vector<estimation::Blob>& left, const std::vector<estimation::Blob>& right) {
    const auto e = estimator.estimate(left, right);
    EXPECT_EQ(e.status, estimation::SampleStatus::kInvalid);
    return e.reason;
  };
  EXPECT_NE(reason_of(blobs(l, 8, 3), blobs(r, 8, 0)).find("left 11, right 8"), std::string::npos);
  EXPECT_NE(reason_of(blobs(l, 8, 0), blobs(r, 8, 3)).find("left 8, right 11"), std::string::npos);
  EXPECT_NE(reason_of(blobs(l, 8, 0), blobs(r, 6, 0)).find("left 8, right 6"), std::string::npos);
}

// MC/DC: the eight-disk fit is accepted only at a plausible pose; each angle alone outside max_abs_angle_deg makes
// it implausible, and recovery (whose best pose is the same) then finds no plausible answer either.
TEST(RecoveryDecisions, EachAngleAloneOutsideThePlausibleRangeMakesTheSampleInvalid) {
  RSMS_VERIFIES("LLR-EST-071", "HLR-REC-002");
  const Rig rig;
  estimation::EstimatorParameters p;
  p.recovery.max_abs_angle_deg = 8.0;
  const estimation::SampleEstimator estimator(rig.installation.stereo, rig.target, p);
  auto estimate = [&](double lag, double flap, double pitch) {
    const auto [l, r] = rig.centres(lag, flap, pitch);
    std::vector<estimation::Blob> left, right;
    for (const auto& uv : l) left.push_back({uv, 200.0});
    for (const auto& uv : r) right.push_back({uv, 200.0});
    return estimator.estimate(left, right);
  };
  EXPECT_EQ(estimate(5, -5, 5).status, estimation::SampleStatus::kValid);
  for (const auto& [lag, flap, pitch] :
       {std::array{10.0, 0.0, 0.0}, std::array{0.0, 10.0, 0.0}, std::array{0.0, 0.0, -10.0}}) {
    const auto e = estimate(lag, flap, pitch);
    EXPECT_EQ(e.status, estimation::SampleStatus::kInvalid) << lag << " " << flap << " " << pitch;
    EXPECT_NE(e.reason.find("implausible pose"), std::string::npos) << e.reason;
  }
}
