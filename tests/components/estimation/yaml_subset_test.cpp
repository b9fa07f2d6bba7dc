// The YAML subset every loader checks before OpenCV's parser reads a file (yaml_subset.hpp): what it accepts (every
// file the project ships or writes), what it refuses and where, and the inputs on which OpenCV 4.6 hangs or
// crashes, refused by the loaders' one entry point before OpenCV sees them.
#include "components/estimation/yaml_subset.hpp"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "components/estimation/calibration_file.hpp"
#include "components/estimation/config_error.hpp"
#include "components/estimation/file_storage_reader.hpp"
#include "components/estimation/target_file.hpp"
#include "tests/components/estimation/config_file_fixture.hpp"
#include "tests/components/estimation/stereo_test_rig.hpp"
#include "tests/support/requirement_tag.hpp"

namespace rsms::estimation {
namespace {

using namespace std::string_literals;

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string describe(const std::optional<YamlSubsetViolation>& v) {
  if (!v) return "inside the subset";
  return "line " + std::to_string(v->line) + ", column " + std::to_string(v->column) + ": " + v->problem +
         " (expected " + v->expected + ")";
}

TEST(YamlSubset, AcceptsEveryConstructOfTheProjectsFiles) {
  RSMS_VERIFIES("LLR-EST-090", "HLR-CFG-001");
  const std::string text =
      "%YAML:1.0\n"
      "---\n"
      "# a comment, with UTF-8: 25 \xc2\xb0, \xe2\x88\x9a\n"
      "image_width: 640\n"
      "noise_px: 0.05   # trailing comment\n"
      "ratio: -1.5e-06\n"
      "limit: .Inf\n"
      "low: -.Inf\n"
      "pattern: A\n"
      "quoted: \"rpm step to 150 %, then back \\\"quoted\\\" \\\\ \xc2\xb0\"\n"
      "name: left camera stalled (test)\n"
      "hub_T_left: !!opencv-matrix\n"
      "   rows: 2\n"
      "   cols: 2\n"
      "   dt: d\n"
      "   data: [ 1.0000000000000000e+00, 0.,\n"
      "       0., 1. ]\n"
      "list: [ [1, 2], {a: 1, b: \"x\"}, [] ]\n"
      "faults:\n"
      "  - name: stall\n"
      "    start_s: 3\n"
      "  -\n"
      "    kind: sun\n"
      "  - { kind: rpm_step, to: 1.5 }\n"
      "  - nested\n"
      "empty:\n"
      "\r\n"
      "last: 1";
  EXPECT_FALSE(find_yaml_subset_violation(text)) << describe(find_yaml_subset_violation(text));
  EXPECT_FALSE(find_yaml_subset_violation("%YAML 1.0\n")) << "the other spelling of the header, nothing else";
}

TEST(YamlSubset, AcceptsEveryShippedConfigurationAndWhatTheSaversWrite) {
  RSMS_VERIFIES("LLR-EST-090", "HLR-CFG-001");
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(RSMS_SHIPPED_CONFIG_DIR)) {
    if (entry.path().extension() != ".yaml") continue;
    ++files;
    const auto v = find_yaml_subset_violation(read_file(entry.path()));
    EXPECT_FALSE(v) << entry.path() << ": " << describe(v);
  }
  EXPECT_GE(files, 3) << "simulation/config/ holds the virtual rig, the render and the fault campaign files";

  testing::TempDir dir;
  save_calibration(dir.file("calib.yaml"), testing::make_test_rig());
  EXPECT_FALSE(find_yaml_subset_violation(read_file(dir.file("calib.yaml"))));
  save_target(dir.file("target.yaml"), testing::make_test_target(Pattern::C));
  EXPECT_FALSE(find_yaml_subset_violation(read_file(dir.file("target.yaml"))));
  // And what OpenCV writes for the other node types the loaders read: strings that need quotes, lists of maps.
  {
    cv::FileStorage fs(dir.file("opencv.yaml"), cv::FileStorage::WRITE | cv::FileStorage::FORMAT_YAML);
    fs << "name"
       << "left camera: stalled, 150 %";
    fs << "views"
       << "["
       << "{"
       << "left"
       << "images/l 1.png"
       << "right"
       << "r.png"
       << "}"
       << "]";
    fs << "values" << std::vector<double>{1.0, -2.5e-7, 3.0};
  }
  const auto v = find_yaml_subset_violation(read_file(dir.file("opencv.yaml")));
  EXPECT_FALSE(v) << read_file(dir.file("opencv.yaml")) << describe(v);
}

struct Refused {
  std::string text;
  int line;
  int column;
  std::string problem;  // a part of the problem's text
};

TEST(YamlSubset, RefusesWhatLiesOutsideAtItsLineAndColumn) {
  RSMS_VERIFIES("LLR-EST-090", "HLR-CFG-001");
  const std::vector<Refused> cases = {
      {"", 1, 1, "an empty file"},
      {"a: 1\n", 1, 1, "a first line \"a: 1\""},
      {"%YAML:1.\n", 1, 1, "a first line"},
      {"\xef\xbb\xbf%YAML:1.0\n", 1, 1, "a first line"},
      {"<?xml version=\"1.0\"?>\n<opencv_storage/>\n", 1, 1, "a first line"},
      {"{\n \"rpm\": 150\n}\n", 1, 1, "a first line"},
      {"%YAML:1.0\n---Y:1\n", 2, 1, "not `key: value`"},
      {"%YAML:1.0\n---\n---\n", 3, 1, "not `key: value`"},
      {"%YAML:1.0\na: 1\n,---\n", 3, 1, "not `key: value`"},
      {"%YAML:1.0\n   cols: 3\0\0 1"s, 2, 11, "a control character (byte 0x00)"},
      {"%YAML:1.0\n\ta: 1\n", 2, 1, "a tab"},
      {"%YAML:1.0\na: 1\rb: 2\n", 2, 5, "a carriage return"},
      {"%YAML:1.0\na:\n   row4999999995 cols: 2\n", 3, 4, "not `key: value`"},
      {"%YAML:1.0\na: x, y\n", 2, 5, "',' in a plain value"},
      {"%YAML:1.0\na: x:y\n", 2, 5, "':' in a plain value"},
      {"%YAML:1.0\na: \xc2\xb0\n", 2, 4, "byte 0xc2"},
      {"%YAML:1.0\na: \"open\n", 2, 4, "not closed on its line"},
      {"%YAML:1.0\na: \"\\n\"\n", 2, 5, "an escape \\n"},
      {"%YAML:1.0\na: \"\xc3\x28\"\n", 2, 5, "not UTF-8"},
      {"%YAML:1.0\n# \xff\n", 2, 3, "not UTF-8"},
      {"%YAML:1.0\na: !!binary x\n", 2, 4, "a tag"},
      {"%YAML:1.0\na: ---\n", 2, 4, "a '-' that does not start a number"},
      {"%YAML:1.0\na: [1, -x]\n", 2, 8, "a '-' that does not start a number"},
      {"%YAML:1.0\na: &anchor 1\n", 2, 4, "'&'"},
      {"%YAML:1.0\na: \"x\" y\n", 2, 8, "'y' after a value"},
      {"%YAML:1.0\na: [1, 2] ]\n", 2, 11, "']' after a value"},
      {"%YAML:1.0\na: [1, 2}\n", 2, 9, "'}' closing a '['"},
      {"%YAML:1.0\na: [1,\n  2\nb: 3\n", 4, 2, "':' inside '['"},
      {"%YAML:1.0\nb: 1\na: [1,\n  2\n", 3, 4, "never closed"},
      {"%YAML:1.0\na: [[[[[[[[[1]]]]]]]]]\n", 2, 12, "a ninth nested"},
      {"%YAML:1.0\n- - 1\n", 2, 3, "a second \"- \""},
      {"%YAML:1.0\n    -     -    -     -       -0\n-\n    -       -\n", 2, 5, "a first line indented"},
      {"%YAML:1.0\na: 1\n  b: 2\n", 3, 3, "an indentation of 2 spaces"},
      {"%YAML:1.0\na:\n  b: 1\n - c\n", 4, 2, "an indentation of 1 spaces"},
      {"%YAML:1.0\na:\n  - 1\n  b: 2\n", 4, 3, "a key among list entries"},
      {"%YAML:1.0\na: 1\n- 2\n", 3, 1, "a list entry among keys"},
      {"%YAML:1.0\na:\n  - x: 1\n      y: 2\n", 4, 7, "an indentation of 6 spaces"},
      {"%YAML:1.0\n" + std::string(65, ' ') + "a: 1\n", 2, 66, "an indentation of 65"},
      {"%YAML:1.0\na: " + std::string(5000, '1') + "\n", 2, 4097, "a line of 5003 bytes"},
      {"%YAML:1.0\na: 1\n" + std::string(kMaxYamlFileBytes, '#'), 1, 1, "a file of"},
  };
  for (const Refused& c : cases) {
    const auto v = find_yaml_subset_violation(c.text);
    ASSERT_TRUE(v) << "accepted: " << c.text.substr(0, 80);
    EXPECT_EQ(v->line, c.line) << c.text.substr(0, 80) << " -> " << describe(v);
    EXPECT_EQ(v->column, c.column) << c.text.substr(0, 80) << " -> " << describe(v);
    EXPECT_NE(v->problem.find(c.problem), std::string::npos) << c.text.substr(0, 80) << " -> " << describe(v);
    EXPECT_FALSE(v->expected.empty()) << describe(v);
  }
}

// Every input on which OpenCV 4.6's parser hangs (fuzz/known-hangs/) or crashes (fuzz/known-crashes/) is refused by
// both of the loaders' entry points (FileStorageReader: calibration, target, health configuration, fixture;
// open_for_reading: run configuration, fault plan, virtual rig, render configuration), naming the file and the
// line. Were one to reach OpenCV this test would hang (CTest's time-out) or crash instead of failing politely.
TEST(YamlSubset, TheLoadersRefuseOpenCvsHangsAndCrashesBeforeItsParser) {
  RSMS_VERIFIES("LLR-EST-090", "LLR-BLD-007", "HLR-CFG-001");
  int inputs = 0;
  for (const char* folder : {RSMS_KNOWN_HANGS_DIR, RSMS_KNOWN_CRASHES_DIR}) {
    for (const auto& entry : std::filesystem::directory_iterator(folder)) {
      ++inputs;
      const std::string path = entry.path().string();
      try {
        const FileStorageReader reader(path);
        ADD_FAILURE() << path << " was accepted by FileStorageReader";
      } catch (const ConfigError& e) {
        EXPECT_EQ(e.file(), path);
        EXPECT_NE(std::string(e.what()).find("is not in the YAML that RSMS reads (line "), std::string::npos)
            << e.what();
      }
      EXPECT_THROW(open_for_reading(path, "anything"), ConfigError) << path;
    }
  }
  EXPECT_GE(inputs, 5);
}

TEST(YamlSubset, AFileTooLargeOrMissingIsRefusedByName) {
  RSMS_VERIFIES("LLR-EST-090", "HLR-CFG-001");
  testing::TempDir dir;
  {
    std::ofstream out(dir.file("big.yaml"));
    out << "%YAML:1.0\n";
    for (int i = 0; i < 100000; ++i) out << "# padding padding padding\n";
  }
  try {
    open_for_reading(dir.file("big.yaml"), "anything");
    ADD_FAILURE() << "a 2.6 MB file was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("a file of 1048577 bytes, expected at most 1048576 bytes"), std::string::npos)
        << e.what();
  }
  try {
    const FileStorageReader reader(dir.file("missing.yaml"));
    ADD_FAILURE() << "a missing file was accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), dir.file("missing.yaml") + ": cannot be opened (expected a readable YAML file)");
  }
}

}  // namespace
}  // namespace rsms::estimation
