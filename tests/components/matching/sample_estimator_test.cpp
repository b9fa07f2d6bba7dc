// Disk matching, 7-of-8 recovery and the sample estimator on the virtual rig's Table 3 campaign.
#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <sstream>

#include "components/estimation/disk_matcher.hpp"
#include "simulation/accuracy_campaign.hpp"
#include "tests/support/requirement_tag.hpp"

using namespace rsms;
using estimation::MatchingMethod;

namespace {

// Table 3 cases (with 'L'/'R') where `method` mislabels an image at zero noise.
std::vector<std::string> failures(const simulation::VirtualInstallation& rig, MatchingMethod method,
                                  estimation::Pattern pattern = estimation::Pattern::C) {
  const auto target = simulation::target_for(rig, pattern);
  const simulation::CentroidProjector proj(rig.stereo, target);
  const auto layout = estimation::make_matching_layout(rig.stereo, target);
  std::vector<std::string> out;
  for (const auto& p : simulation::table3_poses()) {
    const auto uv = proj.project_centres(simulation::blade_rotation(p.lag_deg, p.flap_deg, p.pitch_deg), {0, 0, 0});
    for (int c = 0; c < 2; ++c) {
      const auto labels =
          estimation::match_disks(uv[static_cast<std::size_t>(c)], c == 0 ? layout.left : layout.right, method);
      bool ok = labels.has_value();
      for (int i = 0; ok && i < 8; ++i) ok = (*labels)[static_cast<std::size_t>(i)] == i;
      if (!ok) out.push_back(std::to_string(p.case_number) + (c == 0 ? "L" : "R"));
    }
  }
  return out;
}

// Cases (with 'L'/'R') where `method` mislabels an image at `pose` (case_number 0 for a pose outside Table 3).
std::vector<std::string> failures_at(const simulation::VirtualInstallation& rig, MatchingMethod method,
                                     const simulation::Table3Pose& p,
                                     estimation::Pattern pattern = estimation::Pattern::C) {
  const auto target = simulation::target_for(rig, pattern);
  const simulation::CentroidProjector proj(rig.stereo, target);
  const auto layout = estimation::make_matching_layout(rig.stereo, target);
  const auto uv = proj.project_centres(simulation::blade_rotation(p.lag_deg, p.flap_deg, p.pitch_deg), {0, 0, 0});
  std::vector<std::string> out;
  for (int c = 0; c < 2; ++c) {
    const auto labels =
        estimation::match_disks(uv[static_cast<std::size_t>(c)], c == 0 ? layout.left : layout.right, method);
    bool ok = labels.has_value();
    for (int i = 0; ok && i < 8; ++i) ok = (*labels)[static_cast<std::size_t>(i)] == i;
    if (!ok) out.push_back(std::to_string(p.case_number) + (c == 0 ? "L" : "R"));
  }
  return out;
}

// Measured in the nominal virtual rig, pattern C, zero noise (see docs/matching-and-recovery.md).
// 32 of the 40 right images (H leftmost, leaning ~30 deg) and the left images of 8 pitch +21 deg cases.
constexpr std::array<const char*, 40> kHorizontalSpacingFailures{
    "1R",  "2R",  "3R",  "4R",  "5R",  "6L",  "6R",  "7R",  "8R",  "9R",  "10R", "11R", "12L", "12R",
    "13R", "14L", "15R", "16L", "16R", "17R", "19R", "20L", "21R", "23R", "24L", "24R", "25R", "27R",
    "28L", "28R", "29R", "31R", "32L", "33R", "35R", "36L", "36R", "37R", "39R", "40R"};

std::string rig_variant(const std::string& from, const std::string& to) {
  std::ifstream in(simulation::default_virtual_rig_path());
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos);
  text.replace(pos, from.size(), to);
  // Per process and variant: CTest runs tests in parallel processes, which must not share files.
  static int variant = 0;
  const std::string path =
      ::testing::TempDir() + "rig_variant_" + std::to_string(getpid()) + "_" + std::to_string(variant++) + ".yaml";
  std::ofstream(path) << text;
  return path;
}

}  // namespace

TEST(DiskMatcher, WhereEachMethodFailsOnTable3InTheVirtualRig) {
  RSMS_VERIFIES("LLR-EST-050", "LLR-EST-051");
  const auto rig = simulation::default_virtual_installation();
  // The paper's claim (§3.2): the splitting line labels every Table 3 case, in both images, for every pattern.
  for (auto pattern : {estimation::Pattern::A, estimation::Pattern::B, estimation::Pattern::C}) {
    EXPECT_EQ(failures(rig, MatchingMethod::kSplittingLine, pattern), std::vector<std::string>{})
        << estimation::pattern_letter(pattern);
  }
  // Horizontal spacing [31] fails wherever F falls left of H (the paper's criterion): in this rig the right
  // image leans by ~30 deg (H is its leftmost disk, as in the paper), so F is left of H there at almost every
  // pose; in the left image it happens at pitch +21 with flap <= 0. Not only #18 as in the paper's example.
  EXPECT_EQ(failures(rig, MatchingMethod::kHorizontalSpacing),
            (std::vector<std::string>{kHorizontalSpacingFailures.begin(), kHorizontalSpacingFailures.end()}));
  // ... and exactly there: the paper's criterion (F left of H, or G left of E in the other lean) holds in these
  // images and in no other.
  {
    const auto target = simulation::target_for(rig, estimation::Pattern::C);
    const simulation::CentroidProjector proj(rig.stereo, target);
    std::vector<std::string> f_left_of_h;
    for (const auto& p : simulation::table3_poses()) {
      const auto uv = proj.project_centres(simulation::blade_rotation(p.lag_deg, p.flap_deg, p.pitch_deg), {0, 0, 0});
      for (int c = 0; c < 2; ++c) {
        const auto& q = uv[static_cast<std::size_t>(c)];
        if (q[4].x() < q[3].x() || q[7].x() < q[0].x()) f_left_of_h.push_back(std::to_string(p.case_number) + "LR"[c]);
      }
    }
    EXPECT_EQ(f_left_of_h, failures(rig, MatchingMethod::kHorizontalSpacing));
  }
  // The least-squares line fit labels all of Table 3 in this geometry (the paper's Figure 3 bottom, #6, is
  // not reproduced); it first fails beyond the Table 1 range, at pitch 35 deg in the left image.
  EXPECT_EQ(failures(rig, MatchingMethod::kLineFit), std::vector<std::string>{});
  EXPECT_EQ(failures_at(rig, MatchingMethod::kLineFit, {0, 0, 0, 30}), std::vector<std::string>{});
  EXPECT_EQ(failures_at(rig, MatchingMethod::kLineFit, {0, 0, 0, 35}), std::vector<std::string>{"0L"});
}

TEST(DiskMatcher, SplittingLineLabelsTable3AtFiveHundredthsOfAPixel) {
  RSMS_VERIFIES("LLR-EST-050", "LLR-EST-051");
  const auto rig = simulation::default_virtual_installation();
  int images = 0, mislabelled = 0;
  for (auto pattern : {estimation::Pattern::A, estimation::Pattern::B, estimation::Pattern::C}) {
    const auto target = simulation::target_for(rig, pattern);
    const simulation::CentroidProjector proj(rig.stereo, target);
    const auto layout = estimation::make_matching_layout(rig.stereo, target);
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
      for (const auto& p : simulation::table3_poses()) {
        simulation::ProjectionOptions o;
        o.noise_sigma_px = 0.05;
        o.seed = seed * 1000 + static_cast<std::uint64_t>(p.case_number);
        const auto s = proj.project(simulation::blade_rotation(p.lag_deg, p.flap_deg, p.pitch_deg), {0, 0, 0}, o);
        for (const auto* cam : {&s.left, &s.right}) {
          std::vector<Eigen::Vector2d> uv;
          for (const auto& b : cam->blobs) uv.push_back(b.uv);
          const auto labels = estimation::match_disks(uv, cam == &s.left ? layout.left : layout.right);
          bool ok = labels.has_value();
          for (int i = 0; ok && i < 8; ++i) ok = cam->disk_of_blob[static_cast<std::size_t>((*labels)[i])] == i;
          ++images;
          if (!ok) {
            ++mislabelled;
            ADD_FAILURE() << "pattern " << estimation::pattern_letter(pattern) << " case " << p.case_number << " seed "
                          << seed << (cam == &s.left ? " left" : " right");
          }
        }
      }
    }
  }
  EXPECT_EQ(images, 3 * 5 * 40 * 2);
  EXPECT_EQ(mislabelled, 0);
}

TEST(DiskMatcher, LayoutComesFromTheInstallationNotFromCode) {
  RSMS_VERIFIES("LLR-EST-052");
  const auto nominal = simulation::default_virtual_installation();
  const auto flipped =
      simulation::load_virtual_installation(rig_variant("image_roll_deg_left: -28.5\nimage_roll_deg_right: 12.0",
                                                        "image_roll_deg_left: 151.5\nimage_roll_deg_right: -168.0"));
  const auto mirrored =
      simulation::load_virtual_installation(rig_variant("image_right_sign: 1.0", "image_right_sign: -1.0"));
  const auto target = simulation::target_for(nominal, estimation::Pattern::C);
  const auto l0 = estimation::make_matching_layout(nominal.stereo, target);
  const auto l1 = estimation::make_matching_layout(flipped.stereo, target);
  const auto l2 = estimation::make_matching_layout(mirrored.stereo, target);
  EXPECT_TRUE(l0.left.e_column_on_left && l0.left.first_row_on_top);
  EXPECT_TRUE(!l1.left.e_column_on_left && !l1.left.first_row_on_top);
  EXPECT_FALSE(l2.left.e_column_on_left);  // image x against the baseline: the F column is on the image left
  EXPECT_EQ(failures(flipped, MatchingMethod::kLineFit), std::vector<std::string>{});
  EXPECT_EQ(failures(mirrored, MatchingMethod::kLineFit), std::vector<std::string>{});
  // Whatever the matcher makes of the other installations, the answer is exact or INVALID, never wrong.
  simulation::CampaignOptions o;
  o.noise_px = 0.0;
  for (const auto* rig : {&flipped, &mirrored}) {
    const auto run = simulation::run_centroid_campaign(*rig, o);
    EXPECT_EQ(run.summary.invalid, 0);
    for (const auto& e : run.summary.max_abs_error_deg) EXPECT_LT(e, 1e-6);
  }
}

TEST(SampleEstimator, ZeroNoiseRecoversEveryTable3PoseExactly) {
  RSMS_VERIFIES("LLR-EST-060", "HLR-ACC-002");
  simulation::CampaignOptions o;
  o.noise_px = 0.0;
  for (auto pattern : {estimation::Pattern::A, estimation::Pattern::B, estimation::Pattern::C}) {
    o.pattern = pattern;
    const auto run = simulation::run_centroid_campaign(simulation::default_virtual_installation(), o);
    // Clean data need no recovery: every case VALID from the 8/8 labelling.
    EXPECT_EQ(run.summary.valid, 40) << estimation::pattern_letter(pattern);
    for (const auto& e : run.summary.max_abs_error_deg) EXPECT_LT(e, 1e-6);
    for (const auto& c : run.cases) EXPECT_EQ(c.estimate.disks_used, 8) << c.pose.case_number;
  }
}

TEST(SampleEstimator, PatternCAtFiveHundredthsOfAPixel) {
  RSMS_VERIFIES("LLR-EST-061", "HLR-ACC-002", "HLR-QLT-001");
  const auto rig = simulation::default_virtual_installation();
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    simulation::CampaignOptions o;
    o.seed = seed;
    const auto run = simulation::run_centroid_campaign(rig, o);
    EXPECT_EQ(run.summary.valid, 40) << "seed " << seed;
    for (const auto& e : run.summary.max_abs_error_deg) EXPECT_LE(e, 0.1) << "seed " << seed;
    for (const auto& c : run.cases) {
      for (std::size_t k = 0; k < 3; ++k) {
        EXPECT_LE(std::abs(c.error_deg[k]), std::abs(c.ideal_error_deg[k]) + 0.005)
            << "seed " << seed << " case " << c.pose.case_number;
      }
      EXPECT_GT(c.estimate.sigma.pitch_deg, 0.0);
      EXPECT_EQ(c.estimate.disks_used, 8);
    }
  }
}

TEST(OutlierRecovery, SpuriousAndMissingDisksAreRecoveredNeverWrong) {
  RSMS_VERIFIES("LLR-EST-070", "LLR-EST-071", "HLR-REC-001", "HLR-REC-002");
  for (auto fault : {simulation::BlobFault::kSpurious, simulation::BlobFault::kMissing}) {
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      simulation::CampaignOptions o;
      o.fault = fault;
      o.seed = seed;
      const auto run = simulation::run_centroid_campaign(simulation::default_virtual_installation(), o);
      EXPECT_GE(run.summary.recovered, 39) << "seed " << seed;
      EXPECT_EQ(run.summary.wrong, 0);
      for (const auto& e : run.summary.max_abs_error_deg) EXPECT_LE(e, 0.15);
      for (const auto& c : run.cases) {
        if (c.estimate.status == estimation::SampleStatus::kInvalid) {
          EXPECT_FALSE(c.estimate.reason.empty());
        }
        if (fault == simulation::BlobFault::kMissing && c.estimate.status == estimation::SampleStatus::kRecovered) {
          EXPECT_NE(c.estimate.dropped, '\0') << c.pose.case_number;  // the missing disk is named
          EXPECT_EQ(c.estimate.disks_used, 7);
        }
      }
    }
  }
}

// Sunlight can add a blob to both images at once (the virtual rig's lower sun position: a silhouette in front
// of the sun). No image is clean then; recovery predicts from each eight-blob subset that matches and fits a
// monocular pose. Before, every such sample was INVALID ("no disk set of at least 7 disks could be formed").
TEST(OutlierRecovery, OneExtraBlobInBothImagesIsRejected) {
  RSMS_VERIFIES("LLR-EST-073", "HLR-REC-001");
  const auto rig = simulation::default_virtual_installation();
  const auto target = simulation::target_for(rig, estimation::Pattern::C);
  const simulation::CentroidProjector projector(rig.stereo, target);
  const estimation::SampleEstimator est(rig.stereo, target);
  int recovered = 0;
  for (const auto& p : simulation::table3_poses()) {
    simulation::ProjectionOptions o;
    o.noise_sigma_px = 0.05;
    o.seed = static_cast<std::uint64_t>(p.case_number);
    auto s =
        projector.project(simulation::blade_rotation(p.lag_deg, p.flap_deg, p.pitch_deg), Eigen::Vector3d::Zero(), o);
    // An extra blob near the target in each image, where no disk is (35 px below the lowest disk).
    for (auto* cam : {&s.left, &s.right}) {
      Eigen::Vector2d low = cam->blobs[0].uv;
      for (const auto& b : cam->blobs) low = b.uv.y() > low.y() ? b.uv : low;
      cam->blobs.insert(cam->blobs.begin() + 3, estimation::Blob{low + Eigen::Vector2d(6.0, 35.0), 400.0});
    }
    const auto e = est.estimate(s.left.blobs, s.right.blobs);
    ASSERT_NE(e.status, estimation::SampleStatus::kInvalid) << p.case_number << ": " << e.reason;
    EXPECT_EQ(e.disks_used, 8) << p.case_number;
    EXPECT_NEAR(e.angles.lag_deg, p.lag_deg, 0.1) << p.case_number;
    EXPECT_NEAR(e.angles.flap_deg, p.flap_deg, 0.1) << p.case_number;
    EXPECT_NEAR(e.angles.pitch_deg, p.pitch_deg, 0.2) << p.case_number;
    recovered += e.status == estimation::SampleStatus::kRecovered ? 1 : 0;
  }
  EXPECT_EQ(recovered, simulation::kTable3CaseCount);
}

TEST(SampleEstimator, TooFewBlobsIsInvalidWithAReason) {
  RSMS_VERIFIES("LLR-EST-072");
  const auto rig = simulation::default_virtual_installation();
  const estimation::SampleEstimator est(rig.stereo, simulation::target_for(rig, estimation::Pattern::C));
  std::vector<estimation::Blob> six(6, estimation::Blob{{100, 100}, 500});
  const auto e = est.estimate(six, six);
  EXPECT_EQ(e.status, estimation::SampleStatus::kInvalid);
  EXPECT_NE(e.reason.find("left 6"), std::string::npos) << e.reason;
}
