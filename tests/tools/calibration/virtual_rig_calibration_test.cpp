#include "tools/calibration/virtual_rig_calibration.hpp"

#include <gtest/gtest.h>

#include <cstdio>

#include "tests/support/requirement_tag.hpp"

namespace {

// The chain render -> calibrate runs without hand-made files: rendered chessboards give the stereo
// calibration (issue 4: stereo RMS < 0.2 px, baseline within 0.5 %), rendered fixture views through the
// smart-camera model give hub_T_left.
TEST(VirtualRigCalibration, RenderedChessboardsAndFixtureViewsCalibrateTheRig) {
  RSMS_VERIFIES("LLR-CAL-005", "LLR-CAL-001", "LLR-CAL-003");
  const auto rig = rsms::simulation::default_virtual_installation();
  const auto r = rsms::calibration::calibrate_virtual_rig(rig);
  std::printf(
      "virtual rig: %d board views, rms left %.4f right %.4f stereo %.4f px; baseline error %+.4f %%, focal "
      "error max %.4f %%; hub registration %d views, residual rms %.4f mm max %.4f mm; hub_T_left error "
      "%.4f deg %.4f mm\n",
      r.stereo.views_used, r.stereo.rms_left_px, r.stereo.rms_right_px, r.stereo.rms_stereo_px,
      r.baseline_error_percent, r.focal_error_percent_max, r.hub.views_used, r.hub.rms_residual_mm,
      r.hub.max_residual_mm, r.hub_rotation_error_deg, r.hub_translation_error_mm);
  EXPECT_EQ(r.stereo.views_used, 20);
  EXPECT_LT(r.stereo.rms_stereo_px, 0.2);
  EXPECT_LT(std::abs(r.baseline_error_percent), 0.5);
  EXPECT_EQ(r.hub.views_used, 27);
  EXPECT_LT(r.hub_rotation_error_deg, 0.05);
  EXPECT_LT(r.hub_translation_error_mm, 0.2);
}

}  // namespace
