// The sunlight positions at centroid level: the lower sun saturates the right image at one trigger per
// revolution and covers disks there, and nowhere else; the middle sun's ghost comes at its rate; the upper
// sun only shades the centroids.
#include "simulation/sun_glare.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "simulation/projected_blob_source.hpp"
#include "simulation/rotor_model.hpp"
#include "simulation/virtual_installation.hpp"
#include "tests/support/requirement_tag.hpp"

namespace {

using rsms::simulation::SunPosition;

struct Scene {
  rsms::simulation::VirtualInstallation rig = rsms::simulation::default_virtual_installation();
  rsms::simulation::CentroidProjector projector{rig.stereo,
                                                rsms::simulation::target_for(rig, rsms::estimation::Pattern::C)};
  rsms::simulation::CameraBlobs at(double psi_deg, int camera) const {
    const auto pose = rsms::simulation::blade_pose_at(rsms::simulation::BladeMotion{}, psi_deg * M_PI / 180.0);
    const auto sample =
        projector.project(rsms::simulation::blade_rotation(pose.lag_deg, pose.flap_deg, pose.pitch_deg), pose.t_mm, {});
    return camera == 0 ? sample.left : sample.right;
  }
};

}  // namespace

TEST(SunGlare, TheLowerSunCoversDisksOfTheRightImageAtOneTriggerPerRevolution) {
  RSMS_VERIFIES("LLR-CMP-003");
  const Scene scene;
  int triggers_hit = 0;
  for (int k = 0; k < 7; ++k) {
    const double psi = 360.0 * k / 7.0;
    for (int camera = 0; camera < 2; ++camera) {
      auto blobs = scene.at(psi, camera);
      const auto effect = rsms::simulation::apply_sun(SunPosition::kLower, psi, camera, scene.rig.stereo, 1, blobs);
      if (camera == 0) {
        EXPECT_FALSE(effect.in_view) << "the light points at the right camera";
        continue;
      }
      if (effect.disks_covered > 0) {
        ++triggers_hit;
        EXPECT_EQ(k, 4);
        EXPECT_EQ(effect.flags, rsms::acquisition::kFlagOverexposed);
        EXPECT_EQ(blobs.blobs.size(), 8U - effect.disks_covered + 1U) << "the covered disks merged into one blob";
        EXPECT_NE(effect.description.find("lower sun"), std::string::npos);
      }
    }
  }
  EXPECT_EQ(triggers_hit, 1);
}

TEST(SunGlare, TheMiddleSunGhostComesAtItsRateAndTheUpperSunOnlyShades) {
  RSMS_VERIFIES("LLR-CMP-003");
  const Scene scene;
  const auto clean = scene.at(100.0, 1);
  int ghosts = 0;
  constexpr int kFrames = 20000;
  for (int seed = 0; seed < kFrames; ++seed) {
    auto blobs = clean;
    if (rsms::simulation::apply_sun(SunPosition::kMiddle, 100.0, 1, scene.rig.stereo, seed, blobs).in_view) ++ghosts;
  }
  // 1e-3 per frame: 20 expected; a Poisson count outside [5, 40] would mean the rate is not the model's.
  EXPECT_GE(ghosts, 5);
  EXPECT_LE(ghosts, 40);

  auto shaded = clean;
  const auto upper = rsms::simulation::apply_sun(SunPosition::kUpper, 100.0, 0, scene.rig.stereo, 1, shaded);
  EXPECT_EQ(upper.disks_covered, 0);
  ASSERT_EQ(shaded.blobs.size(), clean.blobs.size());
  for (std::size_t i = 0; i < clean.blobs.size(); ++i)
    EXPECT_NEAR(shaded.blobs[i].uv.x() - clean.blobs[i].uv.x(), rsms::simulation::kUpperBiasPx, 1e-12);
}
