// Disk matching, 7-of-8 recovery and the sample estimator on the virtual rig's Table 3 campaign.
#include <gtest/gtest.h>

#include <cmath>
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

std::string rig_variant(const std::string& from, const std::string& to) {
  std::ifstream in(simulation::default_virtual_rig_path());
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos);
  text.replace(pos, from.size(), to);
  const std::string path = ::testing::TempDir() + "rig_variant.yaml";
  std::ofstream(path) << text;
  return path;
}

}  // namespace

TEST(DiskMatcher, WhereEachMethodFailsOnTable3InTheVirtualRig) {
  RSMS_VERIFIES("LLR-EST-050", "LLR-EST-051");
  const auto rig = simulation::default_virtual_installation();
  // Measured, not the paper's Figure 3: in this geometry the left camera sees the target at grazing incidence
  // at pitch 21 deg, where the columns come within ~20 px of each other (see docs/matching-and-recovery.md).
  EXPECT_EQ(failures(rig, MatchingMethod::kHorizontalSpacing), (std::vector<std::string>{"20L", "32L"}));
  EXPECT_EQ(failures(rig, MatchingMethod::kLineFit), std::vector<std::string>{});
  EXPECT_EQ(failures(rig, MatchingMethod::kSplittingLine), (std::vector<std::string>{"20L", "38L"}));
}

TEST(DiskMatcher, LayoutComesFromTheInstallationNotFromCode) {
  RSMS_VERIFIES("LLR-EST-052");
  const auto nominal = simulation::default_virtual_installation();
  const auto flipped =
      simulation::load_virtual_installation(rig_variant("image_roll_deg_left: -32.0\nimage_roll_deg_right: 32.0",
                                                        "image_roll_deg_left: 148.0\nimage_roll_deg_right: -148.0"));
  const auto mirrored =
      simulation::load_virtual_installation(rig_variant("image_right_sign: 1.0", "image_right_sign: -1.0"));
  const auto target = simulation::target_for(nominal, estimation::Pattern::C);
  const auto l0 = estimation::make_matching_layout(nominal.stereo, target);
  const auto l1 = estimation::make_matching_layout(flipped.stereo, target);
  EXPECT_TRUE(l0.left.e_column_on_left && l0.left.first_row_on_top);
  EXPECT_TRUE(!l1.left.e_column_on_left && !l1.left.first_row_on_top);
  // A camera rotated 180 deg mislabels the same poses the nominal one does; a mirrored pair works too.
  EXPECT_EQ(failures(flipped, MatchingMethod::kLineFit), std::vector<std::string>{});
  EXPECT_EQ(failures(mirrored, MatchingMethod::kLineFit), std::vector<std::string>{});
  simulation::CampaignOptions o;
  o.noise_px = 0.0;
  for (const auto* rig : {&flipped, &mirrored}) {
    const auto run = simulation::run_centroid_campaign(*rig, o);
    EXPECT_EQ(run.summary.invalid, 0);
    EXPECT_LT(run.summary.max_abs_error_deg[2], 1e-6);
  }
}

TEST(SampleEstimator, ZeroNoiseRecoversEveryTable3PoseExactly) {
  RSMS_VERIFIES("LLR-EST-060", "HLR-ACC-002");
  simulation::CampaignOptions o;
  o.noise_px = 0.0;
  for (auto pattern : {estimation::Pattern::A, estimation::Pattern::B, estimation::Pattern::C}) {
    o.pattern = pattern;
    const auto run = simulation::run_centroid_campaign(simulation::default_virtual_installation(), o);
    EXPECT_EQ(run.summary.invalid, 0);
    for (const auto& e : run.summary.max_abs_error_deg) EXPECT_LT(e, 1e-6);
  }
}

TEST(SampleEstimator, PatternCAtFiveHundredthsOfAPixel) {
  RSMS_VERIFIES("LLR-EST-061", "HLR-ACC-002", "HLR-QLT-001");
  const auto run = simulation::run_centroid_campaign(simulation::default_virtual_installation(), {});
  EXPECT_EQ(run.summary.invalid, 0);
  EXPECT_EQ(run.summary.valid + run.summary.recovered, 40);
  for (const auto& e : run.summary.max_abs_error_deg) EXPECT_LE(e, 0.1);
  for (const auto& c : run.cases) {
    for (std::size_t k = 0; k < 3; ++k)
      EXPECT_LE(std::abs(c.error_deg[k]), std::abs(c.ideal_error_deg[k]) + 0.005) << c.pose.case_number;
    EXPECT_GT(c.estimate.sigma.pitch_deg, 0.0);
    EXPECT_EQ(c.estimate.disks_used, 8);
  }
}

TEST(OutlierRecovery, SpuriousAndMissingDisksAreRecoveredNeverWrong) {
  RSMS_VERIFIES("LLR-EST-070", "LLR-EST-071", "HLR-REC-001", "HLR-REC-002");
  for (auto fault : {simulation::BlobFault::kSpurious, simulation::BlobFault::kMissing}) {
    simulation::CampaignOptions o;
    o.fault = fault;
    const auto run = simulation::run_centroid_campaign(simulation::default_virtual_installation(), o);
    EXPECT_GE(run.summary.recovered, 39);
    EXPECT_EQ(run.summary.wrong, 0);
    for (const auto& e : run.summary.max_abs_error_deg) EXPECT_LE(e, 0.15);
    for (const auto& c : run.cases) {
      if (c.estimate.status == estimation::SampleStatus::kInvalid) {
        EXPECT_FALSE(c.estimate.reason.empty());
      }
    }
  }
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
