// The YAML every configuration, calibration and target file is read in (platform/config/yaml_file.hpp): what it
// reads and how it types it (every file the project ships or writes, and what OpenCV writes), what it refuses and
// where, and the inputs on which OpenCV 4.6's parser hangs or crashes, refused by yaml-cpp or the checks in front of
// it with their line and column instead.
#include "platform/config/yaml_file.hpp"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "components/estimation/calibration_file.hpp"
#include "components/estimation/target_file.hpp"
#include "platform/config/config_error.hpp"
#include "tests/components/estimation/config_file_fixture.hpp"
#include "tests/components/estimation/stereo_test_rig.hpp"
#include "tests/support/requirement_tag.hpp"

namespace rsms::config {
namespace {

using namespace std::string_literals;
using estimation::testing::TempDir;

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The message of parsing `text`, or "" when it parses.
std::string refusal(const std::string& text) {
  try {
    const YamlFile file("f.yaml", text);
    return "";
  } catch (const ConfigError& e) {
    return e.what();
  }
}

TEST(YamlFile, ReadsEveryConstructOfTheProjectsFilesTypedAsOpenCvTypesThem) {
  RSMS_VERIFIES("LLR-EST-090", "HLR-CFG-001");
  const std::string text =
      "%YAML:1.0\n"
      "---\n"
      "# a comment, with UTF-8: 25 \xc2\xb0, \xe2\x88\x9a\n"
      "image_width: 640\n"
      "noise_px: 0.05   # trailing comment\n"
      "ratio: -1.5e-06\n"
      "whole_real: 1.\n"
      "limit: .Inf\n"
      "low: -.Inf\n"
      "not_a_number: .nan\n"
      "pattern: A\n"
      "digits_quoted: \"3\"\n"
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
  const YamlFile f("f.yaml", text);
  EXPECT_EQ(f.keys().size(), 16U);
  EXPECT_EQ(f.read_int("image_width"), 640);
  EXPECT_EQ(f["image_width"].kind(), YamlNode::Kind::integer);
  EXPECT_EQ(f["noise_px"].kind(), YamlNode::Kind::real);
  EXPECT_EQ(f.read_finite_double("noise_px"), 0.05);
  EXPECT_EQ(f.read_finite_double("ratio"), -1.5e-06);
  EXPECT_EQ(f["whole_real"].kind(), YamlNode::Kind::real);
  EXPECT_EQ(f["limit"].number(), HUGE_VAL);
  EXPECT_EQ(f["low"].number(), -HUGE_VAL);
  EXPECT_TRUE(std::isnan(f["not_a_number"].number()));
  EXPECT_EQ(f.read_string("pattern"), "A");
  EXPECT_EQ(f.read_string("digits_quoted"), "3") << "quotes make text";
  EXPECT_EQ(f.read_string("quoted"), "rpm step to 150 %, then back \"quoted\" \\ \xc2\xb0");
  EXPECT_EQ(f.read_string("name"), "left camera stalled (test)");
  EXPECT_EQ(f["hub_T_left"].tag(), "opencv-matrix");
  const Matrix m = f.read_matrix("hub_T_left", 2, 2);
  EXPECT_EQ(m.data, (std::vector<double>{1, 0, 0, 1}));
  EXPECT_EQ(f["list"].size(), 3U);
  EXPECT_EQ(f["list"][1]["b"].text(), "x");
  EXPECT_EQ(f["faults"].size(), 4U);
  EXPECT_EQ(f["faults"][0]["start_s"].number(), 3.0);
  EXPECT_EQ(f["faults"][1]["kind"].text(), "sun");
  EXPECT_EQ(f["faults"][2]["to"].name(), "faults[2].to");
  EXPECT_EQ(f["faults"][3].text(), "nested");
  EXPECT_TRUE(f["empty"].is_null());
  EXPECT_THROW(f.node("empty"), ConfigError) << "`key:` with nothing is missing";
  EXPECT_TRUE(f["absent"].absent());
  EXPECT_EQ(f["last"].line(), 31);
  EXPECT_TRUE(YamlFile("f.yaml", "%YAML 1.0\n").keys().empty()) << "the other spelling of the header, nothing else";
}

TEST(YamlFile, ReadsEveryShippedConfigurationWhatTheSaversWriteAndWhatOpenCvWrites) {
  RSMS_VERIFIES("LLR-EST-090", "HLR-CFG-001");
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(RSMS_SHIPPED_CONFIG_DIR)) {
    if (entry.path().extension() != ".yaml") continue;
    ++files;
    EXPECT_NO_THROW(YamlFile{entry.path().string()}) << entry.path();
  }
  EXPECT_GE(files, 3) << "simulation/config/ holds the virtual rig, the render and the fault campaign files";

  TempDir dir;
  estimation::save_calibration(dir.file("calib.yaml"), estimation::testing::make_test_rig());
  EXPECT_NO_THROW(YamlFile{dir.file("calib.yaml")});
  estimation::save_target(dir.file("target.yaml"), estimation::testing::make_test_target(estimation::Pattern::C));
  EXPECT_NO_THROW(YamlFile{dir.file("target.yaml")});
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
    fs << "count" << 7;
    fs << "m" << cv::Mat(cv::Matx23f(1.5F, 2.F, 0.1F, 4.F, 5.F, 6.F));
  }
  const YamlFile f(dir.file("opencv.yaml"));
  EXPECT_EQ(f.read_string("name"), "left camera: stalled, 150 %") << read_text(dir.file("opencv.yaml"));
  EXPECT_EQ(f["views"][0]["left"].text(), "images/l 1.png");
  EXPECT_EQ(f["views"][0]["right"].text(), "r.png");
  EXPECT_EQ(f["values"][1].number(), -2.5e-7);
  EXPECT_EQ(f.read_int("count"), 7);
  const Matrix m = f.read_matrix("m", 2, 3);
  EXPECT_EQ(m.at(1, 0), 4.0);
  EXPECT_EQ(m.at(0, 2), static_cast<double>(0.1F)) << "dt f: the data is rounded to float, as OpenCV reads it";
}

struct Refused {
  std::string text;
  std::string where;    // "line L, column C"
  std::string problem;  // a part of the problem's text
};

TEST(YamlFile, RefusesWhatLiesOutsideAtItsLineAndColumn) {
  RSMS_VERIFIES("LLR-EST-090", "HLR-CFG-001");
  const std::vector<Refused> cases = {
      {"", "line 1, column 1", "an empty file"},
      {"a: 1\n", "line 1, column 1", "a first line \"a: 1\""},
      {"%YAML:1.\n", "line 1, column 1", "a first line"},
      {"\xef\xbb\xbf%YAML:1.0\n", "line 1, column 1", "a first line"},
      {"<?xml version=\"1.0\"?>\n<opencv_storage/>\n", "line 1, column 1", "a first line"},
      {"{\n \"rpm\": 150\n}\n", "line 1, column 1", "a first line"},
      {"%YAML:1.0\n---\na: 1\n---\nb: 2\n", "line 4, column 1", "a second YAML document"},
      {"%YAML:1.0\na: &x 1\n", "line 2, column 4", "an anchor"},
      {"%YAML:1.0\na: [1]\nb: *x\n", "line 3, column 4", ""},  // an unknown alias: yaml-cpp's own error
      {"%YAML:1.0\na: 1\nb: 2\na: 3\n", "line 4, column 1", "the key a a second time"},
      {"%YAML:1.0\na: !!binary x\n", "line 2, column 4", "a tag"},
      {"%YAML:1.0\na: !!opencv-matrix 5\n", "line 2, column 4", "a tag"},
      {"%YAML:1.0\n? [1]\n: 2\n", "line 2, column 3", "a key that is a collection"},
      {"%YAML:1.0\na: " + std::string(40, '[') + "1" + std::string(40, ']') + "\n", "line 2, column 35",
       "nested 33 deep"},
      {"%YAML:1.0\na: [1, 2\nb: 3\n", "line ", ""},
      {"%YAML:1.0\na: \"open\n", "line 2, column 4", "a quoted string not closed on its line"},
      {"%YAML:1.0\n\ta: 1\n", "line 2, column 3", "illegal map value"},
      {"%YAML:1.0\na: 1\n  b: 2\n", "line 3, column 4", ""},
      {"%YAML:1.0\na: " + std::string(5000, '1') + "\n", "line 2, column 4097", "a line of 5003 bytes"},
      {"%YAML:1.0\na: 1\n" + std::string(kMaxYamlFileBytes, '#'), "line 1, column 1", "a file of"},
  };
  for (const Refused& c : cases) {
    const std::string message = refusal(c.text);
    ASSERT_FALSE(message.empty()) << "accepted: " << c.text.substr(0, 80);
    EXPECT_EQ(message.find("f.yaml: is not in the YAML that RSMS reads (" + c.where), 0U)
        << c.text.substr(0, 80) << " -> " << message;
    EXPECT_NE(message.find(c.problem), std::string::npos) << c.text.substr(0, 80) << " -> " << message;
  }
}

// yaml-cpp 0.7 wanting: it reads a quoted string never closed up to the end of the file, so that the keys after it
// vanish into its text (here b, whose default a loader would then use without a word). The one check kept in front
// of it: a quoted string closes on the line it opens on (every file the project writes has it so).
TEST(YamlFile, AQuotedStringNotClosedOnItsLineIsRefusedNotReadToTheEndOfTheFile) {
  RSMS_VERIFIES("LLR-EST-090", "HLR-CFG-001");
  for (const std::string& text :
       {"%YAML:1.0\na: \"open\nb: 2\n"s, "%YAML:1.0\na: 'open\nb: 2\n"s, "%YAML:1.0\nc: [ \"x\", \"open ]\nb: 2\n"s}) {
    const std::string message = refusal(text);
    EXPECT_NE(message.find("a quoted string not closed on its line, expected its closing quote on the same line"),
              std::string::npos)
        << text << " -> " << message;
  }
  const YamlFile closed("f.yaml", "%YAML:1.0\na: \"x \\\" y\"\nb: 'it''s'\n");
  EXPECT_EQ(closed.read_string("a"), "x \" y");
  EXPECT_EQ(closed.read_string("b"), "it's");
}

// yaml-cpp on what its parser recurses on: collections nested without end, in flow and block style, are refused
// at the 33rd level by the tree builder (yaml-cpp's own guard would stop at 2000, after a deep recursion), in well
// under a second each.
TEST(YamlFile, DeepNestingIsRefusedAtItsDepthQuickly) {
  RSMS_VERIFIES("LLR-EST-090", "LLR-BLD-007", "HLR-CFG-001");
  std::string block;
  for (int i = 0; i < 3000; ++i) block += std::string(static_cast<std::size_t>(i), ' ') + "a:\n";
  std::string entries;
  for (int i = 0; i < 3000; ++i) entries += std::string(static_cast<std::size_t>(i), ' ') + "- \n";
  for (const std::string& text :
       {"%YAML:1.0\na: " + std::string(100000, '['), "%YAML:1.0\na: " + std::string(100000, '{'), "%YAML:1.0\n" + block,
        "%YAML:1.0\n" + entries, "%YAML:1.0\n" + std::string(200000, '-')}) {
    const auto start = std::chrono::steady_clock::now();
    const std::string message = refusal(text);
    EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(1));
    EXPECT_NE(message.find("is not in the YAML that RSMS reads (line "), std::string::npos)
        << text.substr(0, 40) << " -> " << message;
  }
}

// Every input on which OpenCV 4.6's parser hangs (fuzz/known-hangs/) or crashes (fuzz/known-crashes/) is refused,
// naming the file and the line: by the first-line check, by yaml-cpp's parser, or (a well-formed YAML document that
// is no map of keys) by every loader's first question; and by the calibration and target loaders, naming the file.
// Were one to reach a parser that hangs, this test would hang (CTest's time-out) instead of failing politely.
TEST(YamlFile, OpenCvsHangsAndCrashesAreRefusedNamingFileAndLine) {
  RSMS_VERIFIES("LLR-EST-090", "LLR-BLD-007", "HLR-CFG-001");
  int inputs = 0;
  for (const char* folder : {RSMS_KNOWN_HANGS_DIR, RSMS_KNOWN_CRASHES_DIR}) {
    for (const auto& entry : std::filesystem::directory_iterator(folder)) {
      ++inputs;
      const std::string path = entry.path().string();
      try {
        const YamlFile file(path);
        file.keys();
        ADD_FAILURE() << path << " was read as a map of keys";
      } catch (const ConfigError& e) {
        EXPECT_EQ(e.file(), path);
        EXPECT_NE(std::string(e.what()).find(": is not in the YAML that RSMS reads (line "), std::string::npos)
            << e.what();
      }
      EXPECT_THROW(estimation::load_calibration(path), ConfigError) << path;
      EXPECT_THROW(estimation::load_target(path), ConfigError) << path;
    }
  }
  EXPECT_GE(inputs, 6);
}

TEST(YamlFile, AFileTooLargeOrMissingIsRefusedByName) {
  RSMS_VERIFIES("LLR-EST-090", "HLR-CFG-001");
  TempDir dir;
  {
    std::ofstream out(dir.file("big.yaml"));
    out << "%YAML:1.0\n";
    for (int i = 0; i < 100000; ++i) out << "# padding padding padding\n";
  }
  try {
    read_map_file(dir.file("big.yaml"), "anything");
    ADD_FAILURE() << "a 2.6 MB file was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("a file of 1048577 bytes, expected at most 1048576 bytes"), std::string::npos)
        << e.what();
  }
  try {
    const YamlFile file(dir.file("missing.yaml"));
    ADD_FAILURE() << "a missing file was accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), dir.file("missing.yaml") + ": cannot be opened (expected a readable YAML file)");
  }
}

TEST(YamlFile, MatricesAreCheckedSizeFirstThenDataAndNamedByKey) {
  RSMS_VERIFIES("LLR-EST-090", "HLR-CFG-001");
  const auto message = [](const std::string& body) {
    try {
      YamlFile("f.yaml", "%YAML:1.0\nm: !!opencv-matrix\n" + body).read_matrix("m", 2, 1);
      return std::string();
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
  };
  EXPECT_EQ(message("   rows: 2\n   cols: 1\n   dt: d\n   data: [ 1., 2. ]\n"), "");
  EXPECT_EQ(message("   rows: 499999999\n   cols: 1\n   dt: d\n   data: [ 1. ]\n"),
            "f.yaml: m has the wrong size (499999999x1, expected 2x1)");
  EXPECT_EQ(message("   rows: 2\n   cols: 1\n   dt: d\n   data: [ 1. ]\n"),
            "f.yaml: m is not a matrix (expected 2x1 opencv-matrix)");
  EXPECT_EQ(message("   rows: 2\n   cols: 1\n   dt: 3d\n   data: [ 1., 2. ]\n"),
            "f.yaml: m is not a matrix (expected 2x1 opencv-matrix)");
  EXPECT_EQ(message("   rows: 2\n   cols: 1\n   dt: d\n   data: [ 1., .Inf ]\n"),
            "f.yaml: m is not finite (element (1,0) = inf, expected finite numbers)");
}

}  // namespace
}  // namespace rsms::config
