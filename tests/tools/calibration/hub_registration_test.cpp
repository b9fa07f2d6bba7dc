#include "tools/calibration/hub_registration.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "simulation/centroid_projector.hpp"
#include "simulation/table3_poses.hpp"
#include "simulation/virtual_installation.hpp"
#include "tests/support/requirement_tag.hpp"

namespace {

using rsms::calibration::FixtureView;
using rsms::calibration::register_hub;
using rsms::estimation::BladeAngles;

constexpr double kPi = 3.14159265358979323846;

// Fixture poses: zero and the corners of a modest box inside Table 1 (a fixture holds a few such poses).
std::vector<BladeAngles> fixture_poses() {
  return {{0, 0, 0}, {8, 0, 0}, {-8, 0, 0}, {0, 10, 0}, {0, -5, 0}, {0, 0, 15}, {0, 0, -15}, {5, 8, 10}};
}

std::vector<FixtureView> views_of(const rsms::simulation::VirtualInstallation& rig,
                                  const rsms::estimation::TargetModel& target, double noise_px,
                                  const std::vector<BladeAngles>& poses) {
  rsms::simulation::CentroidProjector projector(rig.stereo, target);
  std::vector<FixtureView> views;
  std::uint64_t seed = 1;
  for (const BladeAngles& a : poses) {
    rsms::simulation::ProjectionOptions o;
    o.noise_sigma_px = noise_px;
    o.seed = seed++;
    const auto s = projector.project(rsms::estimation::rotation_from_angles(a), Eigen::Vector3d::Zero(), o);
    FixtureView v;
    v.name = "pose " + std::to_string(a.lag_deg) + "/" + std::to_string(a.flap_deg) + "/" + std::to_string(a.pitch_deg);
    v.left = s.left.blobs;
    v.right = s.right.blobs;
    v.pose = a;
    views.push_back(v);
  }
  return views;
}

double rotation_error_deg(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle() * 180.0 / kPi;
}

// A nominal hub_T_left off by 3 deg and 5 mm (an installation drawing's accuracy) only labels the disks:
// the registration recovers the true one exactly from exact centroids, and within 0.02 deg and 0.05 mm from
// centroids with 0.05 px noise.
TEST(HubRegistration, RecoversHubTLeftFromTargetViewsAtKnownFixturePoses) {
  RSMS_VERIFIES("LLR-CAL-003");
  const auto rig = rsms::simulation::default_virtual_installation();
  const auto target = rsms::simulation::target_for(rig, rsms::estimation::Pattern::C);
  Eigen::Isometry3d nominal = rig.stereo.hub_T_left;
  nominal.rotate(Eigen::AngleAxisd(3.0 * kPi / 180.0, Eigen::Vector3d(1, 2, 3).normalized()));
  nominal.pretranslate(Eigen::Vector3d(3.0, -4.0, 0.0));
  rsms::estimation::StereoModel calibrated = rig.stereo;
  calibrated.hub_T_left = Eigen::Isometry3d::Identity();  // what a chessboard calibration knows

  const auto exact = register_hub(calibrated, nominal, target, views_of(rig, target, 0.0, fixture_poses()));
  EXPECT_EQ(exact.views_used, 8);
  EXPECT_LT(exact.rms_residual_mm, 1e-6);
  EXPECT_LT(rotation_error_deg(exact.hub_T_left, rig.stereo.hub_T_left), 1e-7);
  EXPECT_LT((exact.hub_T_left.translation() - rig.stereo.hub_T_left.translation()).norm(), 1e-6);

  const auto noisy = register_hub(calibrated, nominal, target, views_of(rig, target, 0.05, fixture_poses()));
  std::printf("0.05 px noise: rms %.4f mm, max %.4f mm, rotation error %.4f deg, translation error %.4f mm\n",
              noisy.rms_residual_mm, noisy.max_residual_mm, rotation_error_deg(noisy.hub_T_left, rig.stereo.hub_T_left),
              (noisy.hub_T_left.translation() - rig.stereo.hub_T_left.translation()).norm());
  EXPECT_LT(rotation_error_deg(noisy.hub_T_left, rig.stereo.hub_T_left), 0.02);
  EXPECT_LT((noisy.hub_T_left.translation() - rig.stereo.hub_T_left.translation()).norm(), 0.05);
  EXPECT_GT(noisy.rms_residual_mm, 0.0);
}

// A view with a blob missing is left out with the reason; a wrong fixture pose makes the residual exceed
// its bound and the registration is refused naming the view, never returned.
TEST(HubRegistration, BadViewsAreRejectedAndAWrongFixturePoseIsRefused) {
  RSMS_VERIFIES("LLR-CAL-003");
  const auto rig = rsms::simulation::default_virtual_installation();
  const auto target = rsms::simulation::target_for(rig, rsms::estimation::Pattern::C);
  auto views = views_of(rig, target, 0.0, fixture_poses());
  views[2].right.pop_back();
  const auto r = register_hub(rig.stereo, rig.stereo.hub_T_left, target, views);
  EXPECT_EQ(r.views_used, 7);
  ASSERT_EQ(r.rejected.size(), 1u);
  EXPECT_EQ(r.rejected[0].name, views[2].name);
  EXPECT_EQ(r.rejected[0].reason, "8 left and 7 right blobs within the area bounds; 8 each are needed");

  views = views_of(rig, target, 0.0, fixture_poses());
  views[5].pose.pitch_deg += 2.0;  // the fixture was not where the operator said
  try {
    register_hub(rig.stereo, rig.stereo.hub_T_left, target, views);
    ADD_FAILURE() << "expected a refusal";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("exceeds the bound 0.2 mm (worst view: " + views[5].name), std::string::npos) << what;
  }
  for (auto& v : views) v.left.clear();
  EXPECT_THROW(register_hub(rig.stereo, rig.stereo.hub_T_left, target, views), std::runtime_error);
}

}  // namespace
