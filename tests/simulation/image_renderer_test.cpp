// The target renderer of the virtual rig: disk centroids where the perspective truth puts them, the
// illumination error source, blur and jitter, the sunlight positions, determinism, the configuration.
#include <gtest/gtest.h>
#include <unistd.h>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "simulation/centroid_projector.hpp"
#include "simulation/image_renderer.hpp"
#include "simulation/table3_poses.hpp"
#include "simulation/virtual_installation.hpp"
#include "tests/support/requirement_tag.hpp"

using namespace rsms;

namespace {

constexpr int kMinArea = 20, kMaxArea = 5000;  // the smart camera's default blob selection
constexpr int kCameraThreshold = 110;          // the smart camera's default fixed threshold

struct Blob {
  Eigen::Vector2d uv;
  int area;
};

// Below-threshold connected components within the area bounds, as the smart camera selects them.
std::vector<Blob> blobs(const cv::Mat& img, double threshold) {
  cv::Mat labels, stats, centroids;
  const cv::Mat dark = img < threshold;
  const int n = cv::connectedComponentsWithStats(dark, labels, stats, centroids, 8, CV_32S);
  std::vector<Blob> out;
  for (int i = 1; i < n; ++i) {
    const int area = stats.at<int>(i, cv::CC_STAT_AREA);
    if (area >= kMinArea && area <= kMaxArea)
      out.push_back({{centroids.at<double>(i, 0), centroids.at<double>(i, 1)}, area});
  }
  return out;
}

// Exact centroid of a disk's image (perspective and distortion): the area centroid of the polygon of 2000
// projected rim points. Not the projection of the disk's centre.
Eigen::Vector2d true_disk_centroid(const estimation::CameraIntrinsics& cam, const Eigen::Isometry3d& cam_T_hub,
                                   const Eigen::Vector3d& c_hub, const Eigen::Vector3d& u_hub,
                                   const Eigen::Vector3d& v_hub, double radius) {
  constexpr int kN = 2000;
  std::vector<Eigen::Vector2d> p;
  for (int k = 0; k < kN; ++k) {
    const double a = 2.0 * std::numbers::pi * k / kN;
    p.push_back(
        simulation::project_distorted(cam, cam_T_hub * (c_hub + radius * (std::cos(a) * u_hub + std::sin(a) * v_hub))));
  }
  double area2 = 0.0;
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (int k = 0; k < kN; ++k) {
    const auto& a = p[static_cast<std::size_t>(k)];
    const auto& b = p[static_cast<std::size_t>((k + 1) % kN)];
    const double cross = a.x() * b.y() - b.x() * a.y();
    area2 += cross;
    c += (a + b) * cross;
  }
  return c / (3.0 * area2);
}

struct Truth {
  std::array<std::array<Eigen::Vector2d, 8>, 2> centroid;  // exact image centroid
  std::array<std::array<Eigen::Vector2d, 8>, 2> centre;    // projection of the disk centre
};

Truth truth_at(const simulation::VirtualInstallation& rig, const estimation::TargetModel& target,
               const simulation::Table3Pose& pose) {
  const Eigen::Matrix3d R = simulation::blade_rotation(pose.lag_deg, pose.flap_deg, pose.pitch_deg);
  const Eigen::Vector3d u = R * (target.p_f0_hub[3] - target.p_f0_hub[0]).normalized();
  const Eigen::Vector3d v = R * (target.p_f0_hub[4] - target.p_f0_hub[0]).normalized();
  const std::array<Eigen::Isometry3d, 2> cam_T_hub{rig.stereo.hub_T_left.inverse(),
                                                   rig.stereo.left_T_right.inverse() * rig.stereo.hub_T_left.inverse()};
  const std::array<estimation::CameraIntrinsics, 2> cams{rig.stereo.left, rig.stereo.right};
  Truth t;
  for (std::size_t s = 0; s < 2; ++s) {
    for (std::size_t i = 0; i < 8; ++i) {
      const Eigen::Vector3d c = R * target.p_f0_hub[i];
      t.centroid[s][i] = true_disk_centroid(cams[s], cam_T_hub[s], c, u, v, 0.5 * target.L2_mm);
      t.centre[s][i] = simulation::project_distorted(cams[s], cam_T_hub[s] * c);
    }
  }
  return t;
}

// The blob nearest each true disk centroid (px away), or -1 when none is within 5 px.
int nearest(const std::vector<Blob>& b, const Eigen::Vector2d& uv) {
  int best = -1;
  double d = 5.0;
  for (std::size_t i = 0; i < b.size(); ++i) {
    if ((b[i].uv - uv).norm() < d) {
      d = (b[i].uv - uv).norm();
      best = static_cast<int>(i);
    }
  }
  return best;
}

// True when the blobs are exactly one per disk (8, each within 5 px of its disk).
bool blob_set_is_the_eight_disks(const std::vector<Blob>& b, const std::array<Eigen::Vector2d, 8>& disks) {
  if (b.size() != 8) return false;
  for (const auto& d : disks) {
    if (nearest(b, d) < 0) return false;
  }
  return true;
}

simulation::RenderOptions ideal() {
  simulation::RenderOptions o;
  o.uniform_lighting = true;
  o.noise = false;
  o.jitter = false;
  return o;
}

}  // namespace

// Coverage-weighted centroid of the dark blob nearest `near`: each pixel within 3 px of the thresholded blob
// weighs (white - I) / (white - black), clamped to [0, 1]. It measures the rendered area, without the
// binarisation's own digitisation error. (At the steep Table 3 poses neighbouring disks come within a few
// pixels and their rims enter the window: up to 0.05 px there, below 0.002 px at zero angles.)
Eigen::Vector2d weighted_centroid(const cv::Mat& img, double threshold, const Eigen::Vector2d& near, double white,
                                  double black) {
  cv::Mat labels;
  const int n = cv::connectedComponents(img < threshold, labels, 8, CV_32S);
  const int label = labels.at<int>(static_cast<int>(std::lround(near.y())), static_cast<int>(std::lround(near.x())));
  if (label <= 0 || label >= n) return {-1e9, -1e9};
  cv::Mat mask = labels == label;
  cv::dilate(mask, mask, cv::Mat::ones(7, 7, CV_8U));
  double sw = 0.0, sx = 0.0, sy = 0.0;
  for (int v = 0; v < img.rows; ++v) {
    for (int u = 0; u < img.cols; ++u) {
      if (mask.at<unsigned char>(v, u) == 0) continue;
      const double w = std::clamp((white - img.at<unsigned char>(v, u)) / (white - black), 0.0, 1.0);
      sw += w;
      sx += w * u;
      sy += w * v;
    }
  }
  return {sx / sw, sy / sw};
}

TEST(ImageRenderer, DiskImagesHaveThePerspectiveTruthsCentroidAndBinaryCentroidsItsDigitisationError) {
  RSMS_VERIFIES("LLR-IMG-001", "LLR-IMG-003");
  const auto rig = simulation::default_virtual_installation();
  const auto target = simulation::target_for(rig, estimation::Pattern::C);
  const simulation::StereoRenderer renderer(rig, target, ideal());
  const double white = renderer.config().white_peak_dn;
  const double black = white * 0.05 / 0.85;
  const double mid_grey = 0.5 * (white + black);  // 116.5 DN
  double worst_weighted = 0.0, worst_binary = 0.0, worst_offset = 0.0, centre_error_there = 0.0;
  std::vector<simulation::Table3Pose> poses{{0, 0.0, 0.0, 0.0}};
  for (const int c : {1, 6, 16, 28, 35, 40}) poses.push_back(simulation::table3_pose(c));
  for (const auto& pose : poses) {
    const auto images = renderer.render(pose.lag_deg, pose.flap_deg, pose.pitch_deg);
    const Truth truth = truth_at(rig, target, pose);
    for (std::size_t s = 0; s < 2; ++s) {
      const auto b = blobs(images[s], mid_grey);
      ASSERT_EQ(b.size(), 8u) << "case " << pose.case_number << " side " << s;
      for (std::size_t i = 0; i < 8; ++i) {
        const auto where = [&] {
          return "case " + std::to_string(pose.case_number) + " side " + std::to_string(s) + " disk " +
                 estimation::kDiskLetters[i];
        };
        const int k = nearest(b, truth.centroid[s][i]);
        ASSERT_GE(k, 0) << where();
        const Eigen::Vector2d weighted = weighted_centroid(images[s], mid_grey, truth.centroid[s][i], white, black);
        const double ew = (weighted - truth.centroid[s][i]).norm();
        const double eb = (b[static_cast<std::size_t>(k)].uv - truth.centroid[s][i]).norm();
        EXPECT_LT(ew, 0.05) << where();
        EXPECT_LT(eb, 0.35) << where();
        worst_weighted = std::max(worst_weighted, ew);
        worst_binary = std::max(worst_binary, eb);
        const double offset = (truth.centroid[s][i] - truth.centre[s][i]).norm();
        if (offset > worst_offset) {
          worst_offset = offset;
          centre_error_there = (weighted - truth.centre[s][i]).norm();
        }
      }
    }
  }
  std::printf(
      "disk centroids vs perspective truth: coverage-weighted worst %.4f px, binary (mid-grey) worst %.4f px; "
      "largest centroid-vs-centre offset %.4f px, the rendered centroid %.4f px from the centre's projection\n",
      worst_weighted, worst_binary, worst_offset, centre_error_there);
  // The projected circle's centroid is not the projection of its centre, and the renderer resolves it.
  EXPECT_GT(worst_offset, 0.1);
  EXPECT_GT(centre_error_there, 0.1);
}

TEST(ImageRenderer, EveryDiskIsOneBlobOverTable3AndTheTable1ExtremesWithTheStrobeAndNoise) {
  RSMS_VERIFIES("LLR-IMG-003");
  const auto rig = simulation::default_virtual_installation();
  const auto target = simulation::target_for(rig, estimation::Pattern::C);
  const simulation::StereoRenderer renderer(rig, target);  // strobe, noise, jitter, no sun
  std::vector<simulation::Table3Pose> poses(simulation::table3_poses().begin(), simulation::table3_poses().end());
  for (const double lag : {-13.5, 10.3}) {
    for (const double flap : {-6.0, 18.0}) {
      for (const double pitch : {-22.0, 20.0}) poses.push_back({0, lag, flap, pitch});
    }
  }
  std::uint64_t frame = 0;
  for (const auto& pose : poses) {
    const auto images = renderer.render(pose.lag_deg, pose.flap_deg, pose.pitch_deg, Eigen::Vector3d::Zero(), frame++);
    const Truth truth = truth_at(rig, target, pose);
    for (std::size_t s = 0; s < 2; ++s) {
      for (const auto& uv : truth.centroid[s]) {
        EXPECT_TRUE(uv.x() > 10 && uv.y() > 10 && uv.x() < 629 && uv.y() < 469) << uv.transpose();
      }
      EXPECT_TRUE(blob_set_is_the_eight_disks(blobs(images[s], kCameraThreshold), truth.centroid[s]))
          << "lag " << pose.lag_deg << " flap " << pose.flap_deg << " pitch " << pose.pitch_deg << " side " << s;
    }
  }
}

TEST(ImageRenderer, TheStrobesUnevenLightShiftsTheCentroidsUnderTheFixedThreshold) {
  RSMS_VERIFIES("LLR-IMG-004");
  const auto rig = simulation::default_virtual_installation();
  for (const auto pattern : {estimation::Pattern::A, estimation::Pattern::C}) {
    const auto target = simulation::target_for(rig, pattern);
    auto lit = ideal();
    lit.uniform_lighting = false;
    const simulation::StereoRenderer uniform(rig, target, ideal()), strobe(rig, target, lit);
    const simulation::Table3Pose pose{0, 0.0, 0.0, 0.0};
    const auto a = uniform.render(0, 0, 0), b = strobe.render(0, 0, 0);
    const Truth truth = truth_at(rig, target, pose);
    double worst = 0.0;
    for (std::size_t s = 0; s < 2; ++s) {
      const auto ba = blobs(a[s], kCameraThreshold), bb = blobs(b[s], kCameraThreshold);
      std::printf("pattern %c %s:", estimation::pattern_letter(pattern), s == 0 ? "left " : "right");
      for (std::size_t i = 0; i < 8; ++i) {
        const int ka = nearest(ba, truth.centroid[s][i]), kb = nearest(bb, truth.centroid[s][i]);
        ASSERT_TRUE(ka >= 0 && kb >= 0);
        const Eigen::Vector2d d = bb[static_cast<std::size_t>(kb)].uv - ba[static_cast<std::size_t>(ka)].uv;
        const Eigen::Vector3d p_hub = target.p_f0_hub[i];
        std::printf(" %c %.3f px (light %.2f)", estimation::kDiskLetters[i], d.norm(),
                    strobe.relative_irradiance(p_hub, Eigen::Vector3d(0, 0, -1)));
        worst = std::max(worst, d.norm());
      }
      std::printf("\n");
    }
    EXPECT_GT(worst, 0.05) << "the error source must exist";
    EXPECT_LT(worst, 1.0) << "but not dominate";
  }
}

TEST(ImageRenderer, MotionBlurOfTheTenMicrosecondExposureIsTinyAndJitterMovesTheWholeImage) {
  RSMS_VERIFIES("LLR-IMG-003");
  const auto rig = simulation::default_virtual_installation();
  const auto target = simulation::target_for(rig, estimation::Pattern::C);
  const simulation::Table3Pose pose = simulation::table3_pose(6);
  const Truth truth = truth_at(rig, target, pose);
  auto centroid_shift = [&](const simulation::RenderOptions& o, std::uint64_t frame) {
    const simulation::StereoRenderer still(rig, target, ideal()), moved(rig, target, o);
    const auto a = still.render(pose.lag_deg, pose.flap_deg, pose.pitch_deg);
    const auto b = moved.render(pose.lag_deg, pose.flap_deg, pose.pitch_deg, Eigen::Vector3d::Zero(), frame);
    double worst = 0.0;
    for (std::size_t s = 0; s < 2; ++s) {
      const auto ba = blobs(a[s], 117), bb = blobs(b[s], 117);
      for (const auto& uv : truth.centroid[s]) {
        const int ka = nearest(ba, uv), kb = nearest(bb, uv);
        if (ka < 0 || kb < 0) return 1e9;
        worst = std::max(worst, (bb[static_cast<std::size_t>(kb)].uv - ba[static_cast<std::size_t>(ka)].uv).norm());
      }
    }
    return worst;
  };
  auto o = ideal();
  o.rates_deg_s = {20.0, 100.0, 190.0};  // the rotor model's trimmed flight, generously
  const double flight = centroid_shift(o, 0);
  o.rates_deg_s = {0.0, 0.0, 2.0e5};  // 1000 x the pitch rate: a visible smear over 10 us (0.02 deg)
  const double extreme = centroid_shift(o, 0);
  o.rates_deg_s.setZero();
  o.jitter = true;
  const double jitter = centroid_shift(o, 3);
  std::printf("centroid shift: flight rates %.4f px, 2e5 deg/s %.4f px, vibration jitter %.4f px\n", flight, extreme,
              jitter);
  EXPECT_LT(flight, 0.01);
  EXPECT_GT(extreme, 0.02);
  EXPECT_GT(jitter, 0.02);
  EXPECT_LT(jitter, 1.0);
}

TEST(ImageRenderer, EachSunPositionChangesTheBlobSetForSomeTable3PoseAndNoSunNever) {
  RSMS_VERIFIES("LLR-IMG-005");
  const auto rig = simulation::default_virtual_installation();
  const auto target = simulation::target_for(rig, estimation::Pattern::C);
  for (const auto sun : {simulation::SunPosition::kNone, simulation::SunPosition::kUpper,
                         simulation::SunPosition::kMiddle, simulation::SunPosition::kLower}) {
    simulation::RenderOptions o;
    o.sun = sun;
    const simulation::StereoRenderer renderer(rig, target, o);
    int changed = 0, hidden = 0, extra = 0, examined = 0;
    for (const auto& pose : simulation::table3_poses()) {
      const auto images = renderer.render(pose.lag_deg, pose.flap_deg, pose.pitch_deg);
      const Truth truth = truth_at(rig, target, pose);
      bool any = false;
      for (std::size_t s = 0; s < 2; ++s) {
        const auto b = blobs(images[s], kCameraThreshold);
        int matched = 0;
        for (const auto& uv : truth.centroid[s]) matched += nearest(b, uv) >= 0 ? 1 : 0;
        hidden += 8 - matched;
        extra += static_cast<int>(b.size()) - matched;
        any = any || !blob_set_is_the_eight_disks(b, truth.centroid[s]);
      }
      changed += any ? 1 : 0;
      ++examined;
      // Sunlight: the first ten cases are enough to show it (the whole table takes 2 s per position).
      if (sun != simulation::SunPosition::kNone && changed > 0 && pose.case_number >= 10) break;
    }
    std::printf("sun %s: blob set changed in %d of the first %d Table 3 poses (hidden disks %d, extra blobs %d)\n",
                std::string(simulation::sun_position_name(sun)).c_str(), changed, examined, hidden, extra);
    if (sun == simulation::SunPosition::kNone) {
      EXPECT_EQ(changed, 0);
    } else {
      EXPECT_GT(changed, 0) << simulation::sun_position_name(sun);
    }
  }
}

TEST(ImageRenderer, EqualSeedsGiveEqualImagesAndOtherSeedsOrFramesOthers) {
  RSMS_VERIFIES("LLR-IMG-003");
  const auto rig = simulation::default_virtual_installation();
  const auto target = simulation::target_for(rig, estimation::Pattern::B);
  simulation::RenderOptions o;
  o.seed = 42;
  const simulation::StereoRenderer a(rig, target, o), b(rig, target, o);
  o.seed = 43;
  const simulation::StereoRenderer c(rig, target, o);
  const auto ia = a.render(2, 5, -8), ib = b.render(2, 5, -8), ic = c.render(2, 5, -8);
  const auto ia1 = a.render(2, 5, -8, Eigen::Vector3d::Zero(), 1);
  for (std::size_t s = 0; s < 2; ++s) {
    ASSERT_EQ(ia[s].size(), cv::Size(640, 480));
    EXPECT_EQ(cv::countNonZero(ia[s] != ib[s]), 0);
    EXPECT_GT(cv::countNonZero(ia[s] != ic[s]), 1000);
    EXPECT_GT(cv::countNonZero(ia[s] != ia1[s]), 1000);
  }
  EXPECT_EQ(simulation::parse_sun_position("lower"), simulation::SunPosition::kLower);
  EXPECT_THROW(simulation::parse_sun_position("noon"), std::invalid_argument);
}

TEST(ImageRenderer, ABadConfigurationNamesTheFileKeyValueAndBound) {
  RSMS_VERIFIES("LLR-IMG-006");
  std::ifstream in(simulation::default_render_config_path());
  std::stringstream text;
  text << in.rdbuf();
  const std::string original = text.str();
  const std::string path = "/tmp/rsms_render_config_test_" + std::to_string(::getpid()) + ".yaml";
  auto expect_error = [&](const std::string& from, const std::string& to, const std::vector<std::string>& parts) {
    std::string s = original;
    const auto at = s.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    s.replace(at, from.size(), to);
    std::ofstream(path) << s;
    try {
      simulation::load_render_config(path);
      ADD_FAILURE() << "accepted " << to;
    } catch (const std::runtime_error& e) {
      for (const auto& p : parts) EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
    }
  };
  expect_error("white_peak_dn: 220.0", "white_peak_dn: 300.0", {path, "white_peak_dn", "300", "[50, 255]"});
  expect_error("time_samples: 4 ", "time_samples: 0 ", {path, "time_samples", "(0, expected [1, 64]"});
  expect_error("led_beam_exponent: 1.0", "led_beam_exponent: x", {path, "led_beam_exponent", "not a number"});
  expect_error("sun_upper_lit_direction_hub: [0.8, 0.6, 0.0]", "sun_upper_lit_direction_hub: [0.8, 0.5, 0.0]",
               {path, "sun_upper_lit_direction_hub", "not a unit vector"});
  expect_error("background_dn: 150.0", "", {path, "background_dn", "missing"});
  std::remove(path.c_str());
  EXPECT_NO_THROW(simulation::default_render_config());
}
