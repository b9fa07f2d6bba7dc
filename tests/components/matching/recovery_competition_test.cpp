// The competition between disk sets that decides recovery's answer (outlier_recovery.cpp, decide_fitted and
// decide): an alternative set whose pose differs from the best's, on each angle alone; within the residual bound
// or within ambiguity_ratio of the best, each alone; a set agreeing with the best that uses more disks; a set
// whose distance check passes but whose fit does not; a blob pair that does not triangulate; a target whose columns
// are not straight; and a refined triangulation that ends where no point can be. Each test derives the
// parameters from the disk sets it solves itself (solve_assignment on the true labels), so that the condition it
// names decides the outcome, and asserts the outcome. Found by the MC/DC report (certification/docs/README.md):
// before these tests no core test reached the ambiguity competition.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "components/estimation/disk_matcher.hpp"
#include "components/estimation/outlier_recovery.hpp"
#include "components/estimation/sample_estimator.hpp"
#include "components/estimation/triangulator.hpp"
#include "components/estimation/undistorted_blobs.hpp"
#include "simulation/accuracy_campaign.hpp"
#include "tests/support/requirement_tag.hpp"

using namespace rsms;
namespace est = rsms::estimation;

namespace {

using Points = std::vector<Eigen::Vector2d>;

struct Rig {
  simulation::VirtualInstallation installation = simulation::default_virtual_installation();
  est::TargetModel target = simulation::target_for(installation, est::Pattern::C);
  est::MatchingLayout layout = est::make_matching_layout(installation.stereo, target);

  // Disk centres of both images at a blade pose (deg), kDiskLetters order, each moved by a fixed pattern of
  // about `wobble_px` (a deterministic stand-in for centroid noise: the best fit then has a residual > 0).
  std::array<Points, 2> centres(double lag, double flap, double pitch, double wobble_px = 0.05) const {
    const simulation::CentroidProjector projector(installation.stereo, target);
    const auto uv = projector.project_centres(simulation::blade_rotation(lag, flap, pitch), {0, 0, 0});
    std::array<Points, 2> out{Points(uv[0].begin(), uv[0].end()), Points(uv[1].begin(), uv[1].end())};
    for (std::size_t side = 0; side < 2; ++side) {
      for (std::size_t i = 0; i < out[side].size(); ++i) {
        const double a = 1.7 * static_cast<double>(i) + 2.9 * static_cast<double>(side);
        out[side][i] += wobble_px * Eigen::Vector2d(std::cos(a), std::sin(1.3 * a));
      }
    }
    return out;
  }
  est::RecoveryResult recover(const Points& left, const Points& right, const est::RecoveryParameters& p) const {
    return est::recover_sample(installation.stereo, target, layout, left, right, p);
  }
  // The fit of one labelling: blob left_of[i] / right_of[i] for disk i (-1: not used).
  est::AttitudeFit solve(const Points& left, const Points& right, const std::array<int, 8>& left_of,
                         const std::array<int, 8>& right_of) const {
    est::DiskAssignment a;
    a.left = left_of;
    a.right = right_of;
    const auto& st = installation.stereo;
    return est::solve_assignment(st, target, est::undistort_blobs(st.left, left), est::undistort_blobs(st.right, right),
                                 a, est::TriangulationMethod::kLinear)
        .fit;
  }
};

constexpr std::array<int, 8> kAll{0, 1, 2, 3, 4, 5, 6, 7};

std::array<int, 8> without(std::array<int, 8> labels, std::size_t disk) {
  labels[disk] = -1;
  return labels;
}

std::array<double, 3> angle_differences(const est::AttitudeFit& a, const est::AttitudeFit& b) {
  return {std::abs(a.angles.lag_deg - b.angles.lag_deg), std::abs(a.angles.flap_deg - b.angles.flap_deg),
          std::abs(a.angles.pitch_deg - b.angles.pitch_deg)};
}

bool starts_with(const std::string& s, const char* prefix) { return s.rfind(prefix, 0) == 0; }

// Two 8-disk sets compete: the true one (T) and the one that takes a spurious blob S of the right image, next to
// disk X, for X (H). min_disks 8 keeps the 7-disk sets out (the prediction from the clean left image drops X,
// whose prediction has two blobs near it), so that T and H are the only sets that can fit.
struct Competition {
  Points left, right;
  est::AttitudeFit t, h;      // T's and H's fits
  std::array<double, 3> d{};  // |H - T| per angle (lag, flap, pitch), deg
};

Competition competition(const Rig& rig, std::size_t x, const Eigen::Vector2d& offset_px) {
  Competition c;
  auto [left, right] = rig.centres(3, 5, -8);
  right.push_back(right[x] + offset_px);
  c.left = left;
  c.right = right;
  c.t = rig.solve(left, right, kAll, kAll);
  auto h_right = kAll;
  h_right[x] = 8;
  c.h = rig.solve(left, right, kAll, h_right);
  c.d = angle_differences(c.h, c.t);
  return c;
}

est::RecoveryParameters eight_disks() {
  est::RecoveryParameters p;
  p.min_disks = 8;
  return p;
}

}  // namespace

// Condition (4) of the acceptance criterion (outlier_recovery.hpp), its two operands each alone: an alternative
// disk set whose pose differs from the best's is fatal when its residual is within max_residual_mm, or when it is
// less than ambiguity_ratio times the best's; when it is neither, the best set is accepted.
TEST(RecoveryCompetition, AnAlternativePoseWithinTheBoundOrWithinTheRatioIsAmbiguousEachAlone) {
  RSMS_VERIFIES("LLR-EST-071", "HLR-REC-002");
  const Rig rig;
  const Competition c = competition(rig, 2, {1.0, 0.0});
  const double rt = c.t.rms_residual_mm, rh = c.h.rms_residual_mm;
  ASSERT_TRUE(c.t.valid && c.h.valid);
  ASSERT_GT(rh, 3.0 * rt) << "H must fit clearly worse than T for the cases below";
  const double disagree = 0.5 * *std::max_element(c.d.begin(), c.d.end());  // H's pose differs from T's

  est::RecoveryParameters p = eight_disks();
  p.pose_agreement_deg = disagree;
  p.max_residual_mm = 0.5 * (rt + rh);  // T within, H beyond
  p.ambiguity_ratio = 0.5 * (3.0 + rh / rt);
  auto r = rig.recover(c.left, c.right, p);
  ASSERT_TRUE(r.recovered) << "neither operand true: T is accepted; " << r.reason;
  EXPECT_EQ(r.solution.fit.angles.pitch_deg, c.t.angles.pitch_deg);
  EXPECT_EQ(r.reason, "spurious blob rejected, solved from 8");

  p.max_residual_mm = 2.0 * rh;  // H within the bound alone
  r = rig.recover(c.left, c.right, p);
  EXPECT_FALSE(r.recovered);
  EXPECT_TRUE(starts_with(r.reason, "ambiguous: two disk sets fit")) << r.reason;

  p.max_residual_mm = 0.5 * (rt + rh);  // H beyond the bound, but within ambiguity_ratio of T alone
  p.ambiguity_ratio = 2.0 * rh / rt;
  r = rig.recover(c.left, c.right, p);
  EXPECT_FALSE(r.recovered);
  EXPECT_TRUE(starts_with(r.reason, "ambiguous: two disk sets fit")) << r.reason;
}

// Which sets are "the same answer" (pose_agreement_deg on every angle): each angle alone differing by more than the
// tolerance makes H a different pose, which is ambiguous when H fits within the bound; agreeing on all three, H is
// the same answer and T is returned. The spurious blob's offset is chosen per case so that the angle named
// differs most (the tolerance then sits between it and the others).
TEST(RecoveryCompetition, EachAngleAloneDifferingBeyondTheToleranceMakesAnotherPose) {
  RSMS_VERIFIES("LLR-EST-071", "HLR-REC-002");
  const Rig rig;
  std::array<std::optional<Competition>, 3> by_angle;  // the case where angle k differs most
  for (std::size_t x = 0; x < 8; ++x) {
    for (int dir = 0; dir < 8; ++dir) {
      const double a = dir * std::acos(-1.0) / 4.0;
      const Competition c = competition(rig, x, 1.0 * Eigen::Vector2d(std::cos(a), std::sin(a)));
      if (!c.t.valid || !c.h.valid) continue;
      // lag && flap && pitch is evaluated in that order: flap decides alone when lag agrees, pitch when both
      // others do (what comes after the first disagreeing angle is not evaluated).
      for (std::size_t k = 0; k < 3; ++k) {
        const bool before_smaller = std::all_of(c.d.begin(), c.d.begin() + static_cast<std::ptrdiff_t>(k),
                                                [&](double v) { return v < 0.8 * c.d[k]; });
        if (!by_angle[k] && before_smaller) by_angle[k] = c;
      }
    }
  }
  for (std::size_t k = 0; k < 3; ++k) {
    SCOPED_TRACE(k == 0 ? "lag" : k == 1 ? "flap" : "pitch");
    ASSERT_TRUE(by_angle[k].has_value()) << "no offset of the spurious blob makes this angle differ more";
    const Competition& c = *by_angle[k];
    double others = 0.0;
    for (std::size_t j = 0; j < k; ++j) others = std::max(others, c.d[j]);
    est::RecoveryParameters p = eight_disks();
    p.max_residual_mm = 2.0 * std::max(c.h.rms_residual_mm, c.t.rms_residual_mm);  // both within the bound
    p.pose_agreement_deg = 0.5 * (others + c.d[k]);  // angle k alone beyond (those before it within)
    auto r = rig.recover(c.left, c.right, p);
    EXPECT_FALSE(r.recovered);
    EXPECT_TRUE(starts_with(r.reason, "ambiguous: two disk sets fit")) << r.reason;
    p.pose_agreement_deg = 2.0 * *std::max_element(c.d.begin(), c.d.end());  // every angle within: one answer
    r = rig.recover(c.left, c.right, p);
    EXPECT_TRUE(r.recovered) << r.reason;
  }
}

// Among the disk sets that agree with the best pose, the answer is the one that uses most disks, if it fits within
// the bound: a spurious blob 4 px from disk X of the right image (outside the prediction gate, inside twice it)
// makes the prediction from the clean left image drop X (two blobs near its prediction: no blob is labelled X),
// while removing the extra blob gives the eight-disk set. X is the disk whose dropping fits best, so the 7-disk
// set is the best fit; the 8-disk set agrees with it and is returned when within the bound, and not when beyond.
TEST(RecoveryCompetition, TheAgreeingSetWithMoreDisksIsTheAnswerOnlyWithinTheBound) {
  RSMS_VERIFIES("LLR-EST-071", "HLR-REC-001");
  const Rig rig;
  const auto [left, clean_right] = rig.centres(3, 5, -8);
  const double r8 = rig.solve(left, clean_right, kAll, kAll).rms_residual_mm;
  std::size_t x = 0;
  double r7 = 1e9;
  for (std::size_t d = 0; d < 8; ++d) {
    const double r = rig.solve(left, clean_right, without(kAll, d), without(kAll, d)).rms_residual_mm;
    if (r < r7) r7 = r, x = d;
  }
  ASSERT_LT(r7, r8) << "dropping some disk must fit better than all eight for the case below";
  Points right = clean_right;
  right.push_back(right[x] + Eigen::Vector2d(4.0, 0.0));

  est::RecoveryParameters p;  // default bound: both sets within it
  ASSERT_LT(r8, p.max_residual_mm);
  auto r = rig.recover(left, right, p);
  ASSERT_TRUE(r.recovered) << r.reason;
  EXPECT_EQ(r.dropped, '\0');
  EXPECT_EQ(r.reason, "spurious blob rejected, solved from 8");

  p.max_residual_mm = 0.5 * (r7 + r8);  // the 8-disk set agrees but is beyond the bound: the 7-disk set
  r = rig.recover(left, right, p);
  ASSERT_TRUE(r.recovered) << r.reason;
  EXPECT_EQ(r.dropped, est::kDiskLetters[x]);
  EXPECT_EQ(r.reason, std::string("disk ") + est::kDiskLetters[x] + " dropped, solved from 7");
}

// The residual bound is checked on the fit, not on the distance check that decides which sets are fitted (a lower
// bound on every fit's residual): with the bound just below the best fit's residual, sets pass the distance check
// and are fitted, none fits within the bound, and the sample is refused with the best residual.
TEST(RecoveryCompetition, ASetPassingTheDistanceCheckButNotTheFitIsRefused) {
  RSMS_VERIFIES("LLR-EST-071", "HLR-REC-002");
  const Rig rig;
  const auto [left, right] = rig.centres(3, 5, -8, 0.3);
  double best = rig.solve(left, right, kAll, kAll).rms_residual_mm;
  for (std::size_t d = 0; d < 8; ++d) {
    best = std::min(best, rig.solve(left, right, without(kAll, d), without(kAll, d)).rms_residual_mm);
  }
  est::RecoveryParameters p;
  p.max_residual_mm = 0.9 * best;
  const auto r = rig.recover(left, right, p);
  EXPECT_FALSE(r.recovered);
  EXPECT_TRUE(starts_with(r.reason, "no consistent disk set: best rigid-fit residual")) << r.reason;
  // The same sample with the best set now within the bound: accepted (the other sets of this noisy sample are
  // taken as the same answer, so that the bound alone decides).
  p.max_residual_mm = 1.1 * best;
  p.pose_agreement_deg = 1.0;
  const auto accepted = rig.recover(left, right, p);
  EXPECT_TRUE(accepted.recovered) << accepted.reason;
}

// A blob pair that does not triangulate (disk E of the left image 1000 px above its place: the matcher still labels
// it E, its ray meets the right one behind the cameras) is not a point of any set: the eight-disk fit of the
// estimator has seven points and is refused, and recovery's sets that keep E have six points, fewer than
// min_disks, so they take no part; the set without E is the answer.
TEST(RecoveryCompetition, APairThatDoesNotTriangulateLeavesItsSetsShortOfDisks) {
  RSMS_VERIFIES("LLR-EST-071", "LLR-EST-012", "HLR-REC-002");
  const Rig rig;
  auto [left, right] = rig.centres(3, 5, -8);
  left[0].y() -= 1000.0;
  ASSERT_EQ(est::match_disks(left, rig.layout.left), std::optional<est::DiskLabels>(kAll));
  ASSERT_FALSE(est::triangulate_point(rig.installation.stereo, left[0], right[0]).valid);
  const auto r = rig.recover(left, right, {});
  ASSERT_TRUE(r.recovered) << r.reason;
  EXPECT_EQ(r.dropped, 'E');
  EXPECT_EQ(r.reason, "disk E dropped, solved from 7");

  std::vector<est::Blob> left_blobs, right_blobs;
  for (const auto& uv : left) left_blobs.push_back({uv, 200.0});
  for (const auto& uv : right) right_blobs.push_back({uv, 200.0});
  const est::SampleEstimator estimator(rig.installation.stereo, rig.target);
  const auto e = estimator.estimate(left_blobs, right_blobs);
  EXPECT_EQ(e.status, est::SampleStatus::kRecovered) << e.reason;
  EXPECT_EQ(e.dropped, 'E');
  EXPECT_EQ(e.disks_used, 7);
}

// The shortcut that skips a labelling's monocular PnP when its columns are provably too far from straight lines
// (surely_inconsistent) holds only for straight target columns; a target whose left or right column is bowed
// (one middle disk 1 mm off the line, either column alone) takes the PnP path, and a spurious blob is still
// rejected with all eight disks.
TEST(RecoveryCompetition, ATargetWithABowedColumnIsStillRecoveredThroughThePrediction) {
  RSMS_VERIFIES("LLR-EST-070", "HLR-REC-001");
  const Rig straight;
  for (std::size_t disk : {1u, 5u}) {  // A (left column, E A D H), B (right column, F B C G)
    SCOPED_TRACE(est::kDiskLetters[disk]);
    Rig rig;
    const Eigen::Vector3d along = (rig.target.p_f0_hub[3] - rig.target.p_f0_hub[0]).normalized();
    const Eigen::Vector3d across = (rig.target.p_f0_hub[4] - rig.target.p_f0_hub[0]).normalized();
    rig.target.p_f0_hub[disk] += 1.0 * (across - across.dot(along) * along).normalized();
    rig.layout = est::make_matching_layout(rig.installation.stereo, rig.target);
    auto [left, right] = rig.centres(3, 5, -8);
    right.push_back({60.0, 50.0});
    const auto r = rig.recover(left, right, {});
    ASSERT_TRUE(r.recovered) << r.reason;
    EXPECT_EQ(r.reason, "spurious blob rejected, solved from 8");
    // LLR-EST-070's bound for a recovered sample: 0.15 deg on each angle (the centres are wobbled by 0.05 px).
    EXPECT_NEAR(r.solution.fit.angles.lag_deg, 3.0, 0.15);
    EXPECT_NEAR(r.solution.fit.angles.flap_deg, 5.0, 0.15);
    EXPECT_NEAR(r.solution.fit.angles.pitch_deg, -8.0, 0.15);
  }
  auto [left, right] = straight.centres(3, 5, -8);
  right.push_back({60.0, 50.0});
  EXPECT_TRUE(straight.recover(left, right, {}).recovered);
}

// The refined triangulation keeps the validity of its end point, not of its start (LLR-EST-012): a right pixel far
// outside the image (where the lens model folds over) gives a linear point in front of both cameras from which
// Gauss-Newton leaves. Found by scanning the right pixel over a 6,600 x 6,500 px plane for disk E's left pixel at
// zero angles; the three kept end, in this order, non-finite, behind the left camera, and in front of the left
// camera but behind the right one: each of the end point's checks alone makes the point invalid, with NaN.
TEST(TriangulatorRefinement, ARefinementEndingNonFiniteOrBehindEitherCameraIsInvalid) {
  RSMS_VERIFIES("LLR-EST-012", "LLR-EST-008", "HLR-REC-002");
  const Rig rig;
  const auto& st = rig.installation.stereo;
  const Eigen::Vector2d uv_left = rig.centres(0, 0, 0, 0.0)[0][0];
  for (const Eigen::Vector2d& uv_right :
       {Eigen::Vector2d(-2900, -2500), Eigen::Vector2d(-2800, -1500), Eigen::Vector2d(-3000, -1100)}) {
    SCOPED_TRACE(testing::Message() << uv_right.transpose());
    const auto linear = est::triangulate_point(st, uv_left, uv_right, est::TriangulationMethod::kLinear);
    ASSERT_TRUE(linear.valid) << "the refinement starts from a valid linear point";
    const auto refined = est::triangulate_point(st, uv_left, uv_right, est::TriangulationMethod::kRefined);
    EXPECT_FALSE(refined.valid);
    EXPECT_TRUE(refined.p_hub.array().isNaN().all()) << refined.p_hub.transpose();
  }
  // Disk E's own right pixel: valid either way, the same point to well within a micrometre.
  const Eigen::Vector2d uv_right = rig.centres(0, 0, 0, 0.0)[1][0];
  const auto linear = est::triangulate_point(st, uv_left, uv_right, est::TriangulationMethod::kLinear);
  const auto refined = est::triangulate_point(st, uv_left, uv_right, est::TriangulationMethod::kRefined);
  ASSERT_TRUE(linear.valid && refined.valid);
  EXPECT_LT((linear.p_hub - refined.p_hub).norm(), 1e-6);
}
