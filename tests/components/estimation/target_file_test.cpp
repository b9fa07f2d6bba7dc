// The target file: exact keys, lossless round trip, and a ConfigError for every kind of bad value.
#include "components/estimation/target_file.hpp"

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

Eigen::MatrixXd p_f0_matrix(const TargetModel& t) {
  Eigen::MatrixXd p(8, 3);
  for (int i = 0; i < 8; ++i) p.row(i) = t.p_f0_hub[static_cast<std::size_t>(i)].transpose();
  return p;
}

Entries entries(const std::string& pattern, double L1, double L2, const Eigen::MatrixXd& p) {
  return {{"pattern", pattern},
          {"L1_mm", testing::yaml_number(L1)},
          {"L2_mm", testing::yaml_number(L2)},
          {"p_f0", testing::yaml_matrix(p)}};
}

TEST(TargetFile, RoundTripIsLosslessAndWritesExactlyTheKeys) {
  RSMS_VERIFIES("LLR-EST-004", "HLR-CFG-001");
  testing::TempDir dir;
  for (const Pattern pattern : {Pattern::A, Pattern::B, Pattern::C}) {
    const std::string path = dir.file("target.yaml");
    const TargetModel t = testing::make_test_target(pattern);
    save_target(path, t);
    const TargetModel back = load_target(path);
    EXPECT_EQ(back.pattern, t.pattern);
    EXPECT_EQ(back.L1_mm, t.L1_mm);
    EXPECT_EQ(back.L2_mm, t.L2_mm);
    for (int i = 0; i < kDiskCount; ++i) EXPECT_EQ(back.p_f0_hub[i], t.p_f0_hub[i]) << i;
    cv::FileStorage fs(path, cv::FileStorage::READ);
    std::set<std::string> keys;
    for (const cv::FileNode& n : fs.root()) keys.insert(n.name());
    EXPECT_EQ(keys, (std::set<std::string>{"pattern", "L1_mm", "L2_mm", "p_f0"}));
    EXPECT_EQ(static_cast<std::string>(fs["pattern"]), std::string(1, pattern_letter(pattern)));
  }
}

TEST(TargetFile, EveryBadKeyIsRejectedWithItsName) {
  RSMS_VERIFIES("LLR-EST-005", "HLR-CFG-001", "HLR-FLT-001");
  const TargetModel t = testing::make_test_target(Pattern::C);
  const Eigen::MatrixXd p = p_f0_matrix(t);
  Eigen::MatrixXd swapped = p;  // rows A and D exchanged: the shape no longer matches the letters
  swapped.row(1) = p.row(2);
  swapped.row(2) = p.row(1);
  Eigen::MatrixXd inches = p / 25.4;
  Eigen::MatrixXd with_nan = p;
  with_nan(3, 1) = std::nan("");
  Eigen::MatrixXd far = p;
  far.col(0).array() += 20000.0;
  struct Case {
    const char* name;
    std::string key;
    Entries e;
    std::string message;
  };
  const std::vector<Case> cases = {
      {"bad letter", "pattern", entries("D", 15, 10, p), "pattern is not a pattern ('D', expected A, B or C)"},
      {"lower case", "pattern", entries("c", 15, 10, p), "pattern is not a pattern ('c'"},
      {"numeric pattern", "pattern", entries("3", 15, 10, p), "pattern is not a string"},
      {"missing L1",
       "L1_mm",
       {{"pattern", "C"}, {"L2_mm", "10."}, {"p_f0", testing::yaml_matrix(p)}},
       "L1_mm is missing"},
      {"zero L1", "L1_mm", entries("C", 0, 10, p), "L1_mm is out of range (0 mm, expected 0 < L1_mm <= 1000 mm)"},
      {"nan L1", "L1_mm", entries("C", std::nan(""), 10, p), "L1_mm is not finite"},
      {"negative L2", "L2_mm", entries("C", 15, -1, p), "L2_mm is out of range (-1 mm, expected 0 < L2_mm < L1_mm"},
      {"disks overlap", "L2_mm", entries("C", 15, 15, p), "L2_mm is out of range (15 mm"},
      {"string L2",
       "L2_mm",
       {{"pattern", "C"}, {"L1_mm", "15."}, {"L2_mm", "ten"}, {"p_f0", testing::yaml_matrix(p)}},
       "L2_mm is not a number"},
      {"p_f0 size", "p_f0", entries("C", 15, 10, p.topRows(7)), "p_f0 has the wrong size (7x3, expected 8x3)"},
      {"p_f0 transposed", "p_f0", entries("C", 15, 10, p.transpose()), "p_f0 has the wrong size (3x8, expected 8x3)"},
      {"p_f0 nan", "p_f0", entries("C", 15, 10, with_nan), "p_f0 is not finite (element (3,1) = nan"},
      {"p_f0 rows swapped", "p_f0", entries("C", 15, 10, swapped),
       "p_f0 does not match L1_mm (|E-A| = 30 mm, expected 15 +/- 0.2 mm)"},
      {"p_f0 in inches", "p_f0", entries("C", 15, 10, inches), "p_f0 does not match L1_mm"},
      {"pattern B pitch", "p_f0", entries("B", 20, 12, p), "p_f0 does not match L1_mm (|E-A| = 15 mm, expected 20"},
      {"p_f0 far", "p_f0", entries("C", 15, 10, far), "p_f0 is out of range (|p_E| ="},
      {"extra key", "L3_mm",
       [&] {
         auto e = entries("C", 15, 10, p);
         e.emplace_back("L3_mm", "4.");
         return e;
       }(),
       "L3_mm is not a known key (expected one of pattern, L1_mm, L2_mm, p_f0)"},
  };
  testing::TempDir dir;
  const std::string path = dir.file("target.yaml");
  for (const Case& c : cases) {
    testing::write_yaml(path, c.e);
    try {
      load_target(path);
      ADD_FAILURE() << c.name << ": loaded";
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.key(), c.key) << c.name;
      EXPECT_NE(std::string(e.what()).find(path + ": " + c.message), std::string::npos) << c.name << ": " << e.what();
    }
  }
}

TEST(TargetFile, MeasuredTargetWithinToleranceLoads) {
  RSMS_VERIFIES("LLR-EST-005");
  testing::TempDir dir;
  const TargetModel t = testing::make_test_target(Pattern::C);
  Eigen::MatrixXd p = p_f0_matrix(t);
  p(5, 2) += 0.05;  // a measured disk 0.05 mm off nominal
  testing::write_yaml(dir.file("t.yaml"), entries("C", 15, 10, p));
  EXPECT_NEAR(load_target(dir.file("t.yaml")).p_f0_hub[5].z(), p(5, 2), 1e-12);
  EXPECT_THROW(load_target(dir.file("absent.yaml")), ConfigError);
  TargetModel bad = t;
  bad.L2_mm = 20.0;
  EXPECT_THROW(save_target(dir.file("bad.yaml"), bad), ConfigError);
  EXPECT_FALSE(std::filesystem::exists(dir.file("bad.yaml")));
}

}  // namespace
}  // namespace rsms::estimation
