// The virtual rig: Table 3 as in the paper, and every pose of Table 3 and of the Table 1 range in view.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>

#include "components/estimation/attitude_solver.hpp"
#include "components/estimation/pose_uncertainty.hpp"
#include "components/estimation/triangulator.hpp"
#include "simulation/centroid_projector.hpp"
#include "simulation/table3_poses.hpp"
#include "simulation/virtual_installation.hpp"
#include "tests/support/requirement_tag.hpp"

using namespace rsms;

TEST(Table3, CasesAreThePapersInOrder) {
  RSMS_VERIFIES("LLR-SIM-002");
  const auto& t = simulation::table3_poses();
  for (int i = 0; i < simulation::kTable3CaseCount; ++i) EXPECT_EQ(t[static_cast<std::size_t>(i)].case_number, i + 1);
  EXPECT_EQ(simulation::table3_pose(6).pitch_deg, 21);  // the paper's pure-pitch case of Figure 11
  EXPECT_EQ(simulation::table3_pose(18).flap_deg, 8);
  EXPECT_EQ(simulation::table3_pose(21).lag_deg, -3);  // first row of the table's second column
  EXPECT_EQ(simulation::table3_pose(38).lag_deg, 6);
  EXPECT_THROW(simulation::table3_pose(41), std::out_of_range);
}

TEST(VirtualRig, PatternAStaysInsideBothImagesOverTable3AndTable1Range) {
  RSMS_VERIFIES("LLR-SIM-001", "HLR-RNG-001");
  const auto rig = simulation::default_virtual_installation();
  const auto target = simulation::target_for(rig, estimation::Pattern::A);
  const simulation::CentroidProjector proj(rig.stereo, target);
  double min_margin = 1e9;
  auto check = [&](double lag, double flap, double pitch) {
    const auto R = simulation::blade_rotation(lag, flap, pitch);
    const auto uv = proj.project_centres(R, Eigen::Vector3d::Zero());
    const auto area = proj.project_areas(R, Eigen::Vector3d::Zero());
    for (int c = 0; c < 2; ++c) {
      for (std::size_t i = 0; i < 8; ++i) {
        const double r = std::sqrt(area[static_cast<std::size_t>(c)][i] / 3.14159265358979);
        const auto& q = uv[static_cast<std::size_t>(c)][i];
        min_margin = std::min({min_margin, q.x() - r, rig.stereo.image_width - 1 - q.x() - r, q.y() - r,
                               rig.stereo.image_height - 1 - q.y() - r});
      }
    }
  };
  for (const auto& p : simulation::table3_poses()) check(p.lag_deg, p.flap_deg, p.pitch_deg);
  for (int a = 0; a <= 6; ++a)
    for (int b = 0; b <= 6; ++b)
      for (int c = 0; c <= 6; ++c) check(-13.5 + 23.8 * a / 6, -6 + 24.0 * b / 6, -22 + 42.0 * c / 6);
  EXPECT_GE(min_margin, 15.0) << "closest disk edge to an image border, px";
}

TEST(VirtualRig, LoaderNamesFileAndKeyOnError) {
  RSMS_VERIFIES("LLR-SIM-001");
  try {
    simulation::load_virtual_installation("/nonexistent/rig.yaml");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/rig.yaml"), std::string::npos);
  }
}

TEST(VirtualRig, IdealPipelinePitchSigmaIsWithinTheDesignBudget) {
  RSMS_VERIFIES("LLR-SIM-004", "HLR-ACC-002");
  // The geometry is chosen for this (simulation/docs/README.md): with 0.05 px centroid noise the ideal
  // pipeline's 1-sigma pitch (the worst angle) is <= 0.030 deg at zero angles and <= 0.033 deg over Table 3.
  const auto rig = simulation::default_virtual_installation();
  const auto target = simulation::target_for(rig, estimation::Pattern::C);
  const simulation::CentroidProjector proj(rig.stereo, target);
  auto sigma_at = [&](double lag, double flap, double pitch) {
    const auto uv = proj.project_centres(simulation::blade_rotation(lag, flap, pitch), Eigen::Vector3d::Zero());
    std::array<estimation::TriangulatedPoint, 8> pts;
    std::array<Eigen::Vector3d, 8> p_hub;
    for (std::size_t i = 0; i < 8; ++i) {
      pts[i] = estimation::triangulate_point(rig.stereo, uv[0][i], uv[1][i]);
      p_hub[i] = pts[i].p_hub;
    }
    const auto fit = estimation::fit_attitude_svd(target.p_f0_hub, p_hub);
    return estimation::propagate_pose_uncertainty(fit, target.p_f0_hub, pts, 0.05).sigma;
  };
  const auto s0 = sigma_at(0, 0, 0);
  EXPECT_LE(s0.pitch_deg, 0.0305);
  EXPECT_LE(s0.flap_deg, 0.02);
  EXPECT_LE(s0.lag_deg, 0.02);
  double worst_pitch = 0.0;
  for (const auto& p : simulation::table3_poses()) {
    worst_pitch = std::max(worst_pitch, sigma_at(p.lag_deg, p.flap_deg, p.pitch_deg).pitch_deg);
  }
  EXPECT_LE(worst_pitch, 0.033);
  EXPECT_GT(worst_pitch, 0.02);  // physics: a 15 mm column spacing seen from ~150 mm cannot do much better
  // The documented distances: 200 mm baseline, 115 mm from the rig centre to the target.
  EXPECT_NEAR(rig.baseline_mm, 200.0, 1e-9);
  EXPECT_NEAR(rig.standoff_mm, 115.0, 0.1);
}
