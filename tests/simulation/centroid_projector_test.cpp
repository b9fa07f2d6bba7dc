// The centroid projector: exact projections, seeded noise, the two faults.
#include <gtest/gtest.h>

#include "components/estimation/lens_model.hpp"
#include "simulation/centroid_projector.hpp"
#include "simulation/virtual_installation.hpp"
#include "tests/support/requirement_tag.hpp"

using namespace rsms;

TEST(CentroidProjector, MatchesTheEstimationLensModelAndFaultsAreAsAsked) {
  RSMS_VERIFIES("LLR-SIM-003");
  const auto rig = simulation::default_virtual_installation();
  const auto target = simulation::target_for(rig, estimation::Pattern::C);
  const simulation::CentroidProjector proj(rig.stereo, target);
  const auto R = simulation::blade_rotation(3, 8, -8);
  const auto uv = proj.project_centres(R, {0.5, -0.2, 0.1});
  const Eigen::Vector3d p_left =
      rig.stereo.hub_T_left.inverse() * (R * target.p_f0_hub[2] + Eigen::Vector3d(0.5, -0.2, 0.1));
  EXPECT_LT((estimation::project_to_pixel(rig.stereo.left, p_left).uv - uv[0][2]).norm(), 1e-9);

  simulation::ProjectionOptions o;
  o.noise_sigma_px = 0.05;
  const auto a = proj.project(R, Eigen::Vector3d::Zero(), o), b = proj.project(R, Eigen::Vector3d::Zero(), o);
  ASSERT_EQ(a.left.blobs.size(), 8u);
  EXPECT_EQ(a.left.blobs[3].uv, b.left.blobs[3].uv);  // same seed, same sample
  o.fault = simulation::BlobFault::kMissing;
  const auto m = proj.project(R, Eigen::Vector3d::Zero(), o);
  EXPECT_EQ(m.left.blobs.size() + m.right.blobs.size(), 15u);
  o.fault = simulation::BlobFault::kSpurious;
  int extra = 0, displaced = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    o.seed = seed;
    const auto s = proj.project(R, Eigen::Vector3d::Zero(), o);
    const auto n = s.left.blobs.size() + s.right.blobs.size();
    EXPECT_TRUE(n == 16u || n == 17u);
    (n == 17u ? extra : displaced) += 1;
  }
  EXPECT_GT(extra, 0);
  EXPECT_GT(displaced, 0);
}
