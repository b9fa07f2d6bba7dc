#include "tools/calibration/virtual_rig_calibration.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <opencv2/imgcodecs.hpp>

#include "components/estimation/target_file.hpp"
#include "simulation/camera_blobs.hpp"
#include "simulation/image_renderer.hpp"
#include "tools/calibration/fixture_file.hpp"

namespace rsms::calibration {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

std::string png(const std::string& dir, const std::string& name) {
  return (std::filesystem::path(dir) / name).string();
}

void save(const std::string& dir, const std::string& name, const cv::Mat& image) {
  if (!cv::imwrite(png(dir, name), image)) throw std::runtime_error(png(dir, name) + ": cannot write the image");
}

}  // namespace

std::vector<estimation::BladeAngles> default_fixture_poses() {
  // Zero, each angle alone at about two thirds of its Table 1 extreme, and two combined poses.
  return {{0, 0, 0}, {-9, 0, 0}, {7, 0, 0}, {0, -4, 0}, {0, 12, 0}, {0, 0, -15}, {0, 0, 14}, {5, 8, 10}, {-6, -3, -12}};
}

VirtualCalibrationResult calibrate_virtual_rig(const simulation::VirtualInstallation& rig,
                                               const VirtualCalibrationOptions& options) {
  const bool saving = !options.save_images_dir.empty();
  if (saving) std::filesystem::create_directories(options.save_images_dir);
  VirtualCalibrationResult result;

  // 1. Chessboard views, each with its own noise draw.
  const simulation::StereoChessboardRenderer boards(rig);
  const auto poses = simulation::stereo_calibration_board_poses(rig, options.board, options.board_views, options.seed);
  std::vector<StereoView> views;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    simulation::ChessboardRenderOptions o;
    o.sensor.seed = options.seed * 1000 + 2 * i;
    auto images = boards.render(poses[i], options.board, o);
    const std::string n = std::to_string(100 + i).substr(1);
    views.push_back({images[0], images[1], "board-" + n + "-left.png", "board-" + n + "-right.png"});
    if (saving) {
      save(options.save_images_dir, views.back().left_name, images[0]);
      save(options.save_images_dir, views.back().right_name, images[1]);
    }
  }
  const BoardSpec board{options.board.cols, options.board.rows, options.board.square_mm};
  result.stereo = calibrate_stereo(views, board);

  // 2. Fixture views of the target (pattern C), ground test: no vibration, noise per frame.
  const auto target = simulation::target_for(rig, estimation::Pattern::C);
  simulation::RenderOptions ro;
  ro.jitter = false;
  ro.seed = options.seed;
  const simulation::StereoRenderer renderer(rig, target, ro);
  smart_camera::BlobExtractor extractor(smart_camera::BlobExtractorConfig{});
  const auto fixture_poses = options.fixture_poses.empty() ? default_fixture_poses() : options.fixture_poses;
  std::vector<FixtureView> fixture;
  FixtureSpec spec;  // written when saving, so that `rsms calibrate --fixture` can redo it from the files
  std::uint64_t frame = 0;
  for (std::size_t p = 0; p < fixture_poses.size(); ++p) {
    const auto& a = fixture_poses[p];
    for (int f = 0; f < options.frames_per_fixture_pose; ++f) {
      const auto images = renderer.render(a.lag_deg, a.flap_deg, a.pitch_deg, Eigen::Vector3d::Zero(), frame++);
      FixtureView v;
      const std::string n = std::to_string(100 + p).substr(1) + "-" + std::to_string(f);
      v.name = "fixture-" + n;
      v.pose = a;
      v.left = simulation::camera_blobs(images[0], extractor).blobs;
      v.right = simulation::camera_blobs(images[1], extractor).blobs;
      fixture.push_back(std::move(v));
      if (saving) {
        save(options.save_images_dir, "fixture-" + n + "-left.png", images[0]);
        save(options.save_images_dir, "fixture-" + n + "-right.png", images[1]);
        spec.views.push_back({"fixture-" + n + "-left.png", "fixture-" + n + "-right.png", a, Eigen::Vector3d::Zero()});
      }
    }
  }
  Eigen::Isometry3d nominal = rig.stereo.hub_T_left;
  nominal.rotate(Eigen::AngleAxisd(options.nominal_error_deg * kDegToRad, Eigen::Vector3d(1, -2, 2).normalized()));
  nominal.pretranslate(Eigen::Vector3d(2, 2, -1).normalized() * options.nominal_error_mm);
  result.hub = register_hub(result.stereo.model, nominal, target, fixture, options.registration);
  result.estimated = result.stereo.model;
  result.estimated.hub_T_left = result.hub.hub_T_left;
  if (saving) {
    estimation::save_target(png(options.save_images_dir, "target.yaml"), target);
    spec.target_path = "target.yaml";
    spec.nominal_hub_T_left = nominal;
    save_fixture(png(options.save_images_dir, "fixture.yaml"), spec);
  }

  // 3. Against the truth.
  const auto& truth = rig.stereo;
  result.baseline_error_percent = 100.0 * (result.stereo.baseline_mm() / truth.left_T_right.translation().norm() - 1.0);
  for (const auto& [est, tru] :
       {std::pair{&result.estimated.left, &truth.left}, std::pair{&result.estimated.right, &truth.right}}) {
    for (int i = 0; i < 2; ++i) {
      result.focal_error_percent_max =
          std::max(result.focal_error_percent_max, std::abs(100.0 * (est->K(i, i) / tru->K(i, i) - 1.0)));
    }
  }
  result.hub_rotation_error_deg =
      Eigen::AngleAxisd(truth.hub_T_left.linear().transpose() * result.hub.hub_T_left.linear()).angle() / kDegToRad;
  result.hub_translation_error_mm = (truth.hub_T_left.translation() - result.hub.hub_T_left.translation()).norm();
  return result;
}

}  // namespace rsms::calibration
