// The calibration file: exact keys, lossless round trip, and a ConfigError naming file, key, value and bound
// for every kind of bad value.
#include "components/estimation/calibration_file.hpp"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include <cmath>
#include <set>

#include "platform/config/config_error.hpp"
#include "tests/components/estimation/config_file_fixture.hpp"
#include "tests/components/estimation/stereo_test_rig.hpp"
#include "tests/support/requirement_tag.hpp"

namespace rsms::estimation {
namespace {

using config::ConfigError;

using Entries = std::vector<std::pair<std::string, std::string>>;

Entries valid_entries(const StereoModel& m) {
  return {{"image_width", std::to_string(m.image_width)},
          {"image_height", std::to_string(m.image_height)},
          {"K_left", testing::yaml_matrix(m.left.K)},
          {"K_right", testing::yaml_matrix(m.right.K)},
          {"D_left", testing::yaml_matrix(m.left.D.transpose())},
          {"D_right", testing::yaml_matrix(m.right.D.transpose())},
          {"left_T_right", testing::yaml_matrix(m.left_T_right.matrix())},
          {"hub_T_left", testing::yaml_matrix(m.hub_T_left.matrix())}};
}

Entries with(Entries e, const std::string& key, const std::string& value) {
  for (auto& [k, v] : e) {
    if (k == key) {
      v = value;
      return e;
    }
  }
  e.emplace_back(key, value);
  return e;
}

Entries without(Entries e, const std::string& key) {
  std::erase_if(e, [&](const auto& kv) { return kv.first == key; });
  return e;
}

TEST(CalibrationFile, RoundTripIsLosslessAndWritesExactlyTheKeys) {
  RSMS_VERIFIES("LLR-EST-002", "HLR-CFG-001");
  testing::TempDir dir;
  const std::string path = dir.file("calib.yaml");
  const StereoModel m = testing::make_test_rig();
  save_calibration(path, m);
  const StereoModel back = load_calibration(path);
  EXPECT_EQ(back.image_width, m.image_width);
  EXPECT_EQ(back.image_height, m.image_height);
  EXPECT_EQ(back.left.K, m.left.K);
  EXPECT_EQ(back.right.K, m.right.K);
  EXPECT_EQ(back.left.D, m.left.D);
  EXPECT_EQ(back.right.D, m.right.D);
  EXPECT_EQ(back.left_T_right.matrix(), m.left_T_right.matrix());
  EXPECT_EQ(back.hub_T_left.matrix(), m.hub_T_left.matrix());
  cv::FileStorage fs(path, cv::FileStorage::READ);
  std::set<std::string> keys;
  for (const cv::FileNode& n : fs.root()) keys.insert(n.name());
  EXPECT_EQ(keys, (std::set<std::string>{"image_width", "image_height", "K_left", "K_right", "D_left", "D_right",
                                         "left_T_right", "hub_T_left"}));
  cv::Mat D;
  fs["D_left"] >> D;
  EXPECT_EQ(D.rows, 1);
  EXPECT_EQ(D.cols, 5);
  // The file written by the test's own YAML writer (not by save_calibration) loads too.
  testing::write_yaml(dir.file("hand.yaml"), valid_entries(m));
  EXPECT_EQ(load_calibration(dir.file("hand.yaml")).hub_T_left.matrix(), m.hub_T_left.matrix());
}

TEST(CalibrationFile, RotationErrorNamesFileKeyValueAndBound) {
  RSMS_VERIFIES("LLR-EST-003", "HLR-CFG-001");
  testing::TempDir dir;
  const std::string path = dir.file("calib.yaml");
  const StereoModel m = testing::make_test_rig();
  Eigen::Matrix4d T = m.hub_T_left.matrix();
  T.topLeftCorner<3, 3>() *= std::cbrt(0.93);
  testing::write_yaml(path, with(valid_entries(m), "hub_T_left", testing::yaml_matrix(T)));
  try {
    load_calibration(path);
    FAIL() << "loaded a non-rotation";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), path + ": hub_T_left is not a rotation (det = 0.93, expected 1 +/- 1e-06)");
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.key(), "hub_T_left");
    EXPECT_EQ(e.value(), "det = 0.93");
    EXPECT_EQ(e.bound(), "1 +/- 1e-06");
  }
}

struct BadCase {
  const char* name;
  std::string key;      // the key the error must name
  Entries entries;      // the file content
  std::string message;  // expected substring of what(), after "<path>: "
};

TEST(CalibrationFile, EveryBadKeyIsRejectedWithItsName) {
  RSMS_VERIFIES("LLR-EST-003", "HLR-CFG-001", "HLR-FLT-001");
  const StereoModel m = testing::make_test_rig();
  const Entries ok = valid_entries(m);
  auto K_with = [&](int r, int c, double v) {
    Eigen::Matrix3d K = m.left.K;
    K(r, c) = v;
    return testing::yaml_matrix(K);
  };
  auto T_with = [&](const Eigen::Isometry3d& base, int r, int c, double v) {
    Eigen::Matrix4d T = base.matrix();
    T(r, c) = v;
    return testing::yaml_matrix(T);
  };
  Eigen::Matrix4d sheared = m.hub_T_left.matrix();
  sheared.topLeftCorner<3, 3>() =
      sheared.topLeftCorner<3, 3>() * (Eigen::Matrix3d() << 1, 0.01, 0, 0, 1, 0, 0, 0, 1).finished();
  Eigen::Matrix4d no_baseline = m.left_T_right.matrix();
  no_baseline.topRightCorner<3, 1>().setZero();
  Eigen::RowVectorXd folding(5);
  folding << -2.0, 0.0, 0.0, 0.0, 0.0;
  const std::vector<BadCase> cases = {
      {"missing width", "image_width", without(ok, "image_width"), "image_width is missing"},
      {"real width", "image_width", with(ok, "image_width", "640.5"), "image_width is not an integer"},
      {"tiny width", "image_width", with(ok, "image_width", "8"),
       "image_width is out of range (8, expected 16..16384 px)"},
      {"huge height", "image_height", with(ok, "image_height", "100000"), "image_height is out of range (100000"},
      {"missing K", "K_right", without(ok, "K_right"), "K_right is missing"},
      {"K not a matrix", "K_left", with(ok, "K_left", "5"), "K_left is not a matrix (expected 3x3 opencv-matrix)"},
      {"K wrong size", "K_left", with(ok, "K_left", testing::yaml_matrix(Eigen::MatrixXd::Ones(2, 3))),
       "K_left has the wrong size (2x3, expected 3x3)"},
      {"K nan", "K_left", with(ok, "K_left", K_with(0, 2, std::nan(""))), "K_left is not finite (element (0,2) = nan"},
      {"K inf", "K_left", with(ok, "K_left", K_with(1, 1, HUGE_VAL)), "K_left is not finite (element (1,1) = inf"},
      {"negative fx", "K_left", with(ok, "K_left", K_with(0, 0, -600.0)),
       "K_left has a bad focal length (fx = -600, expected 0 < f <= 1e+06 px)"},
      {"zero fy", "K_left", with(ok, "K_left", K_with(1, 1, 0.0)), "K_left has a bad focal length (fy = 0"},
      {"cx outside", "K_left", with(ok, "K_left", K_with(0, 2, 700.0)),
       "K_left has its principal point outside the image (cx = 700, expected 0..639 px)"},
      {"cy outside", "K_left", with(ok, "K_left", K_with(1, 2, -1.0)),
       "K_left has its principal point outside the image (cy = -1, expected 0..479 px)"},
      {"skew", "K_left", with(ok, "K_left", K_with(0, 1, 0.5)), "K_left is not a camera matrix without skew"},
      {"K last row", "K_left", with(ok, "K_left", K_with(2, 2, 2.0)), "K_left is not a camera matrix without skew"},
      {"D wrong size", "D_left", with(ok, "D_left", testing::yaml_matrix(Eigen::MatrixXd::Zero(1, 4))),
       "D_left has the wrong size (1x4, expected 1x5)"},
      {"D column", "D_right", with(ok, "D_right", testing::yaml_matrix(Eigen::MatrixXd::Zero(5, 1))),
       "D_right has the wrong size (5x1, expected 1x5)"},
      {"D nan", "D_right", with(ok, "D_right", testing::yaml_matrix(Eigen::RowVectorXd::Constant(5, std::nan("")))),
       "D_right is not finite"},
      {"D folds", "D_right", with(ok, "D_right", testing::yaml_matrix(folding)), "D_right folds over inside the image"},
      {"T wrong size", "left_T_right", with(ok, "left_T_right", testing::yaml_matrix(Eigen::MatrixXd::Identity(3, 4))),
       "left_T_right has the wrong size (3x4, expected 4x4)"},
      {"T not homogeneous", "hub_T_left", with(ok, "hub_T_left", T_with(m.hub_T_left, 3, 2, 1.0)),
       "hub_T_left is not homogeneous (last row deviates by 1, expected 0 0 0 1)"},
      {"T sheared", "hub_T_left", with(ok, "hub_T_left", testing::yaml_matrix(sheared)),
       "hub_T_left is not a rotation (max |R^T R - I| = 0.01"},
      {"T nan", "left_T_right", with(ok, "left_T_right", T_with(m.left_T_right, 0, 3, std::nan(""))),
       "left_T_right is not finite"},
      {"T far", "hub_T_left", with(ok, "hub_T_left", T_with(m.hub_T_left, 0, 3, 20000.0)),
       "hub_T_left has its translation out of range"},
      {"no baseline", "left_T_right", with(ok, "left_T_right", testing::yaml_matrix(no_baseline)),
       "left_T_right has its translation out of range (|t| = 0 mm, expected 1..10000 mm)"},
      {"misspelt key", "K_Left", with(ok, "K_Left", testing::yaml_matrix(m.left.K)), "K_Left is not a known key"},
  };
  testing::TempDir dir;
  const std::string path = dir.file("calib.yaml");
  for (const BadCase& c : cases) {
    testing::write_yaml(path, c.entries);
    try {
      load_calibration(path);
      ADD_FAILURE() << c.name << ": loaded";
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.key(), c.key) << c.name;
      EXPECT_EQ(e.file(), path) << c.name;
      EXPECT_NE(std::string(e.what()).find(path + ": " + c.message), std::string::npos) << c.name << ": " << e.what();
    }
  }
}

TEST(CalibrationFile, UnreadableFilesAreConfigErrors) {
  RSMS_VERIFIES("LLR-EST-003", "HLR-CFG-001");
  testing::TempDir dir;
  EXPECT_THROW(load_calibration(dir.file("absent.yaml")), ConfigError);
  { std::ofstream(dir.file("garbage.yaml")) << "%YAML:1.0\n---\nK_left: [ 1, 2\n  : :: }\n"; }
  try {
    load_calibration(dir.file("garbage.yaml"));
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), dir.file("garbage.yaml"));
  }
}

TEST(CalibrationFile, SaveRefusesAnInvalidModel) {
  RSMS_VERIFIES("LLR-EST-003");
  testing::TempDir dir;
  StereoModel m = testing::make_test_rig();
  m.left.K(0, 0) = -1.0;
  EXPECT_THROW(save_calibration(dir.file("c.yaml"), m), ConfigError);
  EXPECT_FALSE(std::filesystem::exists(dir.file("c.yaml")));
  m = testing::make_test_rig();
  EXPECT_NO_THROW(validate_stereo_model(m, "memory"));
  m.hub_T_left.matrix()(0, 0) = 0.5;
  try {
    validate_stereo_model(m, "memory");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "hub_T_left");
    EXPECT_EQ(e.file(), "memory");
  }
}

}  // namespace
}  // namespace rsms::estimation
