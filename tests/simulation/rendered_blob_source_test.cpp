#include "simulation/rendered_blob_source.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include "simulation/centroid_projector.hpp"
#include "tests/support/requirement_tag.hpp"

namespace {

using rsms::simulation::RenderedBlobSource;

// Each trigger index gets the firmware's frame of the target rendered at its nominal azimuth: eight blobs
// near the disks' projections at the trimmed-flight pose of psi_k, the draws taken in turn by revolution.
TEST(RenderedBlobSource, EachTriggerIndexSendsTheFirmwareFrameOfItsRenderedPose) {
  RSMS_VERIFIES("LLR-SIM-024");
  const auto rig = rsms::simulation::default_virtual_installation();
  rsms::simulation::RenderedBlobSourceOptions o;
  o.frames = 2;
  const RenderedBlobSource source(rig, o);
  EXPECT_EQ(source.images(), 7 * 2 * 2);
  const rsms::simulation::CentroidProjector truth(rig.stereo, rsms::simulation::target_for(rig, o.pattern));
  for (std::uint16_t k = 0; k < 7; ++k) {
    const auto pose = rsms::simulation::blade_pose_at(o.motion, 2.0 * std::numbers::pi * k / 7.0);
    const auto centres =
        truth.project_centres(rsms::simulation::blade_rotation(pose.lag_deg, pose.flap_deg, pose.pitch_deg), pose.t_mm);
    for (std::uint8_t cam = 0; cam < 2; ++cam) {
      rsms::acquisition::Trigger t;
      t.k = k;
      t.revolution = 10;
      rsms::acquisition::CameraFrame f, g;
      source(t, cam, f);
      t.revolution = 11;
      source(t, cam, g);
      ASSERT_EQ(f.blob_count, 8) << "k " << k << " camera " << int{cam};
      EXPECT_EQ(f.flags, 0);
      bool draws_differ = false;
      for (int b = 0; b < 8; ++b) {
        double nearest = 1e9;
        for (const auto& c : centres[cam]) {
          nearest = std::min(nearest, (Eigen::Vector2d(f.blobs[b].x_px, f.blobs[b].y_px) - c).norm());
        }
        EXPECT_LT(nearest, 1.0) << "k " << k << " blob " << b;  // illumination, perspective, jitter: < 1 px
        draws_differ = draws_differ || !(f.blobs[b] == g.blobs[b]);
      }
      EXPECT_TRUE(draws_differ);  // another revolution, another noise draw
    }
  }
  o.frames = 0;
  EXPECT_THROW(RenderedBlobSource(rig, o), std::invalid_argument);
}

}  // namespace
