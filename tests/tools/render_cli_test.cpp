// rsms render as a process: a rendered pair on disk, and a bad --pose named in the error (LLR-CLI-101).
#include <gtest/gtest.h>
#include <unistd.h>
#include <opencv2/imgcodecs.hpp>

#include <cstdio>
#include <string>

#include "tests/support/requirement_tag.hpp"
#include "tests/support/subprocess.hpp"

using rsms::test::run_process;

namespace {
std::string temp(const std::string& name) { return ::testing::TempDir() + std::to_string(getpid()) + "_" + name; }
}  // namespace

TEST(RenderCli, WritesTwo640x480EightBitImagesOfThePose) {
  RSMS_VERIFIES("LLR-CLI-101");
  const std::string left = temp("render_left.png"), right = temp("render_right.png");
  const auto r = run_process(RSMS_CLI_PATH, {"render", "--pose", "2,5,-8", "--out-left", left, "--out-right", right,
                                             "--pattern", "B", "--sun", "lower", "--seed", "3", "--noise", "2"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const auto& path : {left, right}) {
    const cv::Mat img = cv::imread(path, cv::IMREAD_UNCHANGED);
    ASSERT_FALSE(img.empty()) << path;
    EXPECT_EQ(img.cols, 640);
    EXPECT_EQ(img.rows, 480);
    EXPECT_EQ(img.type(), CV_8UC1);
    double lo = 0.0, hi = 0.0;
    cv::minMaxLoc(img, &lo, &hi);
    EXPECT_LT(lo, 40.0);   // the disks
    EXPECT_EQ(hi, 255.0);  // the lower sun's saturated core
    std::remove(path.c_str());
  }
}

TEST(RenderCli, ABadPoseOrSunIsAUsageErrorNamingTheValue) {
  RSMS_VERIFIES_INTERFACE_ONLY("LLR-CLI-101");
  const std::string left = temp("render_bad_left.png"), right = temp("render_bad_right.png");
  const auto pose =
      run_process(RSMS_CLI_PATH, {"render", "--pose", "2,x,-8", "--out-left", left, "--out-right", right});
  EXPECT_EQ(pose.exit_code, 2) << pose.output;
  EXPECT_NE(pose.output.find("'2,x,-8'"), std::string::npos) << pose.output;
  EXPECT_NE(pose.output.find("'x'"), std::string::npos) << pose.output;
  const auto two = run_process(RSMS_CLI_PATH, {"render", "--pose", "2,5", "--out-left", left, "--out-right", right});
  EXPECT_EQ(two.exit_code, 2) << two.output;
  EXPECT_NE(two.output.find("LAG,FLAP,PITCH"), std::string::npos) << two.output;
  const auto sun = run_process(
      RSMS_CLI_PATH, {"render", "--pose", "0,0,0", "--out-left", left, "--out-right", right, "--sun", "noon"});
  EXPECT_EQ(sun.exit_code, 2) << sun.output;
  EXPECT_NE(sun.output.find("noon"), std::string::npos) << sun.output;
  const auto dir = run_process(
      RSMS_CLI_PATH, {"render", "--pose", "0,0,0", "--out-left", "/nonexistent_dir/left.png", "--out-right", right});
  EXPECT_EQ(dir.exit_code, 1) << dir.output;
  EXPECT_NE(dir.output.find("/nonexistent_dir/left.png"), std::string::npos) << dir.output;
  std::remove(right.c_str());
}

// The images are products: one that exists is kept, and the command says which, unless --force.
TEST(RenderCli, AnImageThatExistsIsNotOverwrittenWithoutForce) {
  RSMS_VERIFIES("LLR-CLI-063");
  const std::string left = temp("render_kept_left.png"), right = temp("render_kept_right.png");
  std::FILE* f = std::fopen(left.c_str(), "w");
  ASSERT_NE(f, nullptr);
  std::fputs("not an image yet", f);
  std::fclose(f);
  const auto refused =
      run_process(RSMS_CLI_PATH, {"render", "--pose", "0,0,0", "--out-left", left, "--out-right", right});
  EXPECT_EQ(refused.exit_code, 2) << refused.output;
  EXPECT_NE(refused.output.find("--out-left: '" + left + "' exists (use --force to overwrite)"), std::string::npos)
      << refused.output;
  EXPECT_TRUE(cv::imread(left, cv::IMREAD_UNCHANGED).empty());   // still the old contents
  EXPECT_TRUE(cv::imread(right, cv::IMREAD_UNCHANGED).empty());  // nothing written when refused
  const auto forced =
      run_process(RSMS_CLI_PATH, {"render", "--pose", "0,0,0", "--out-left", left, "--out-right", right, "--force"});
  ASSERT_EQ(forced.exit_code, 0) << forced.output;
  EXPECT_EQ(cv::imread(left, cv::IMREAD_UNCHANGED).cols, 640);
  EXPECT_EQ(cv::imread(right, cv::IMREAD_UNCHANGED).cols, 640);
  std::remove(left.c_str());
  std::remove(right.c_str());
}
