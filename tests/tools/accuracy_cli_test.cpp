// rsms accuracy and rsms estimate as a user runs them: the real executable, real files, exit codes, JSON.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "components/estimation/calibration_file.hpp"
#include "components/estimation/target_file.hpp"
#include "simulation/centroid_projector.hpp"
#include "simulation/table3_poses.hpp"
#include "simulation/virtual_installation.hpp"
#include "tests/support/json_files.hpp"
#include "tests/support/requirement_tag.hpp"
#include "tests/support/subprocess.hpp"

using rsms::test::run_process;

namespace {

// Per process: CTest runs the tests of this binary in parallel processes, which must not share files.
std::string temp(const std::string& name) { return ::testing::TempDir() + std::to_string(getpid()) + "_" + name; }

// A calibration, a target and a centroid CSV of Table 3 frames (frame = case number), pattern C.
struct EstimateFiles {
  std::string calib = temp("accuracy_cli_calib.yaml");
  std::string target = temp("accuracy_cli_target.yaml");
  std::string csv = temp("accuracy_cli_centroids.csv");
  EstimateFiles(int bad_row_after_frame = -1) {
    const auto rig = rsms::simulation::default_virtual_installation();
    const auto t = rsms::simulation::target_for(rig, rsms::estimation::Pattern::C);
    rsms::estimation::save_calibration(calib, rig.stereo);
    rsms::estimation::save_target(target, t);
    const rsms::simulation::CentroidProjector proj(rig.stereo, t);
    std::ofstream out(csv);
    out << "frame,camera,x,y,area\n";
    for (const auto& p : rsms::simulation::table3_poses()) {
      const auto R = rsms::simulation::blade_rotation(p.lag_deg, p.flap_deg, p.pitch_deg);
      const auto uv = proj.project_centres(R, Eigen::Vector3d::Zero());
      const auto area = proj.project_areas(R, Eigen::Vector3d::Zero());
      for (int c = 0; c < 2; ++c) {
        for (std::size_t i = 0; i < 8; ++i) {
          char row[128];
          std::snprintf(row, sizeof row, "%d,%c,%.6f,%.6f,%.1f\n", p.case_number, c == 0 ? 'L' : 'R',
                        uv[static_cast<std::size_t>(c)][i].x(), uv[static_cast<std::size_t>(c)][i].y(),
                        area[static_cast<std::size_t>(c)][i]);
          out << row;
        }
      }
      if (p.case_number == bad_row_after_frame) out << p.case_number << ",X,1.0,2.0,100\n";
    }
  }
};

std::vector<std::string> lines_of(const std::string& text, const std::string& starting_with) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string line;
  while (std::getline(ss, line)) {
    if (line.rfind(starting_with, 0) == 0) out.push_back(line);
  }
  return out;
}

}  // namespace

TEST(RsmsAccuracy, CentroidsPatternCWritesTheSummaryJson) {
  RSMS_VERIFIES("LLR-CLI-010", "LLR-CLI-030");
  const std::string json = temp("accuracy_cli_summary.json");
  std::remove(json.c_str());
  const auto r = run_process(RSMS_CLI_PATH, {"accuracy", "--mode", "centroids", "--pattern", "C", "--json", json});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("summary"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("0.5 deg mandatory met, 0.1 deg desired met\n"), std::string::npos) << r.output;
  const nlohmann::json j = rsms::test::read_json_file(json);
  const nlohmann::json& s = j.at("summary");
  EXPECT_EQ(s.at("cases").get<int>(), 40) << s;
  EXPECT_EQ(s.at("valid").get<int>(), 40) << s;
  EXPECT_EQ(s.at("recovered").get<int>(), 0) << s;
  EXPECT_EQ(s.at("invalid").get<int>(), 0) << s;
  EXPECT_EQ(s.at("wrong").get<int>(), 0) << s;
  for (const char* angle : {"lag", "flap", "pitch"}) {
    const double m = s.at("max_abs_error_deg").at(angle).get<double>();
    const double ideal = s.at("ideal_max_abs_error_deg").at(angle).get<double>();
    EXPECT_GT(m, 0.0) << angle;  // 0.05 px noise by default: not zero
    EXPECT_LE(m, 0.1) << angle;
    EXPECT_LE(m, ideal + 0.005) << angle;
    EXPECT_TRUE(s.at("mean_error_deg").at(angle).is_number()) << angle;
  }
  // 40 per-case records, each with its case number and status.
  const nlohmann::json& cases = j.at("cases");
  ASSERT_EQ(cases.size(), 40u);
  for (std::size_t i = 0; i < cases.size(); ++i) {
    EXPECT_EQ(cases[i].at("case").get<int>(), static_cast<int>(i + 1));
    EXPECT_TRUE(cases[i].at("status").is_string()) << cases[i];
  }
}

TEST(RsmsAccuracy, BadModePatternOrMixedOptionsAreUsageErrors) {
  RSMS_VERIFIES("LLR-CLI-011");
  const auto mode = run_process(RSMS_CLI_PATH, {"accuracy", "--mode", "pictures"});
  EXPECT_EQ(mode.exit_code, 2) << mode.output;
  EXPECT_NE(mode.output.find("--mode must be 'centroids' or 'images', not 'pictures'"), std::string::npos)
      << mode.output;
  const auto mixed = run_process(RSMS_CLI_PATH, {"accuracy", "--mode", "images", "--noise-px", "0.1"});
  EXPECT_EQ(mixed.exit_code, 2) << mixed.output;
  EXPECT_NE(mixed.output.find("--noise-px and --fault belong to --mode centroids"), std::string::npos) << mixed.output;
  const auto sun = run_process(RSMS_CLI_PATH, {"accuracy", "--mode", "centroids", "--sun", "upper"});
  EXPECT_EQ(sun.exit_code, 2) << sun.output;
  const auto noon = run_process(RSMS_CLI_PATH, {"accuracy", "--mode", "images", "--sun", "noon"});
  EXPECT_EQ(noon.exit_code, 2) << noon.output;
  EXPECT_NE(noon.output.find("noon"), std::string::npos) << noon.output;
  const auto pattern = run_process(RSMS_CLI_PATH, {"accuracy", "--mode", "centroids", "--pattern", "D"});
  EXPECT_EQ(pattern.exit_code, 2) << pattern.output;
  EXPECT_NE(pattern.output.find("--pattern"), std::string::npos) << pattern.output;
  EXPECT_NE(pattern.output.find("'D'"), std::string::npos) << pattern.output;
  const auto fault = run_process(RSMS_CLI_PATH, {"accuracy", "--mode", "centroids", "--fault", "gremlin"});
  EXPECT_EQ(fault.exit_code, 2) << fault.output;
}

TEST(RsmsEstimate, OneJsonLinePerFrameWithThePoseOfEachFrame) {
  RSMS_VERIFIES("LLR-CLI-012");
  const EstimateFiles f;
  const std::string json = temp("estimate_lines.jsonl");
  const auto r = run_process(
      RSMS_CLI_PATH, {"estimate", "--calib", f.calib, "--target", f.target, "--centroids", f.csv, "--json", json});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto lines = lines_of(r.output, "{\"frame\":");
  ASSERT_EQ(lines.size(), 40u) << r.output;
  std::ifstream file(json);
  const std::string written((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  EXPECT_EQ(lines_of(written, "{\"frame\":"), lines);  // --json FILE: the same lines
  std::remove(json.c_str());
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const nlohmann::json l = rsms::test::parse_json(lines[i], "line " + std::to_string(i + 1));
    const auto& pose = rsms::simulation::table3_poses()[i];
    EXPECT_EQ(l.at("frame").get<int>(), pose.case_number);
    EXPECT_EQ(l.at("status").get<std::string>(), "VALID") << l;
    EXPECT_NEAR(l.at("lag_deg").get<double>(), pose.lag_deg, 1e-6) << l;
    EXPECT_NEAR(l.at("flap_deg").get<double>(), pose.flap_deg, 1e-6) << l;
    EXPECT_NEAR(l.at("pitch_deg").get<double>(), pose.pitch_deg, 1e-6) << l;
    EXPECT_EQ(l.at("disks_used").get<int>(), 8);
    EXPECT_LT(l.at("residual_mm").get<double>(), 1e-6);
    EXPECT_EQ(l.at("t_mm").size(), 3u) << l;
    EXPECT_TRUE(l.at("t_mm").at(0).is_number()) << l;
    EXPECT_EQ(l.at("dropped").get<std::string>(), "") << l;
    EXPECT_TRUE(l.at("reason").is_string()) << l;
    EXPECT_TRUE(l.at("sigma_deg").at("lag").is_number()) << l;
    EXPECT_GT(l.at("sigma_deg").at("pitch").get<double>(), 0.0);
  }
}

// `--json` used to be a switch that did nothing; scripts that still pass it get the same lines and a
// deprecation line, and --quiet with --json FILE leaves standard output empty.
TEST(RsmsEstimate, TheOldJsonSwitchStillWorksAndQuietLeavesTheFileAlone) {
  RSMS_VERIFIES("LLR-CLI-062", "LLR-CLI-064");
  const EstimateFiles f;
  const auto old = run_process(RSMS_CLI_PATH,
                               {"estimate", "--calib", f.calib, "--target", f.target, "--json", "--centroids", f.csv});
  ASSERT_EQ(old.exit_code, 0) << old.output;
  EXPECT_EQ(lines_of(old.output, "{\"frame\":").size(), 40u) << old.output;
  EXPECT_NE(old.output.find("rsms estimate: --json without FILE is deprecated"), std::string::npos) << old.output;
  const std::string json = temp("estimate_quiet.jsonl");
  const auto quiet = run_process(RSMS_CLI_PATH, {"estimate", "--calib", f.calib, "--target", f.target, "--centroids",
                                                 f.csv, "--json", json, "--quiet"});
  ASSERT_EQ(quiet.exit_code, 0) << quiet.output;
  EXPECT_EQ(quiet.output, "");
  std::ifstream file(json);
  const std::string written((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  EXPECT_EQ(lines_of(written, "{\"frame\":"), lines_of(old.output, "{\"frame\":"));
  std::remove(json.c_str());
}

TEST(RsmsEstimate, MalformedRowIsReportedWithItsLineAndTheOtherFramesAreEstimated) {
  RSMS_VERIFIES("LLR-CLI-013");
  const EstimateFiles f(/*bad_row_after_frame=*/3);
  const auto r =
      run_process(RSMS_CLI_PATH, {"estimate", "--calib", f.calib, "--target", f.target, "--centroids", f.csv});
  EXPECT_EQ(r.exit_code, 0) << r.output;
  // Header on line 1, 16 rows per frame: the bad row after frame 3 is line 1 + 3 * 16 + 1 = 50.
  EXPECT_NE(r.output.find(f.csv + ":50: camera 'X' is not L or R"), std::string::npos) << r.output;
  const auto lines = lines_of(r.output, "{\"frame\":");
  ASSERT_EQ(lines.size(), 40u);
  EXPECT_EQ(rsms::test::parse_json(lines[3]).at("status").get<std::string>(), "VALID") << lines[3];
  EXPECT_NEAR(rsms::test::parse_json(lines[2]).at("pitch_deg").get<double>(),
              rsms::simulation::table3_pose(3).pitch_deg, 1e-6);
}

TEST(RsmsEstimate, MissingFileExitsTwoAndNamesIt) {
  RSMS_VERIFIES("LLR-CLI-014");
  const EstimateFiles f;
  const std::string missing = temp("no_such_centroids.csv");
  const auto r =
      run_process(RSMS_CLI_PATH, {"estimate", "--calib", f.calib, "--target", f.target, "--centroids", missing});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--centroids: no such file '" + missing + "'"), std::string::npos) << r.output;
  const auto c = run_process(RSMS_CLI_PATH,
                             {"estimate", "--calib", temp("nope.yaml"), "--target", f.target, "--centroids", f.csv});
  EXPECT_EQ(c.exit_code, 2);
  EXPECT_NE(c.output.find("nope.yaml"), std::string::npos) << c.output;
}
