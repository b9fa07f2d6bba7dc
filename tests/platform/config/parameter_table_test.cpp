// The parameter table every configuration file declares its keys in (platform/config/parameter_table.hpp): the
// defaults come from the table, a file changes only the keys it names, and every mistake names file, key, value
// and bound.
#include "platform/config/parameter_table.hpp"

#include <gtest/gtest.h>

#include <array>
#include <span>
#include <string>

#include "platform/config/config_error.hpp"
#include "tests/support/requirement_tag.hpp"

namespace rsms::config {
namespace {

constexpr std::array kTable{
    Parameter{"rate_hz", "Hz", 35.0, 1.0, 100.0, "how often"},
    Parameter{"count", "records", 3.0, 1.0, 10.0, "how many; a whole number", true},
};

// The refusal of `body` as file `file` against `table`, or "" when it loads.
std::string error_of(const std::string& body, std::span<const Parameter> table = kTable,
                     const std::string& file = "t.yaml") {
  ParameterValues values(table, ParameterWording{"is not a test parameter"});
  try {
    values.load(YamlFile(file, "%YAML:1.0\n" + body));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ParameterTable, DefaultsComeFromTheTableAndAFileChangesOnlyItsKeys) {
  RSMS_VERIFIES("LLR-CFG-001", "HLR-CFG-001");
  ParameterValues values(kTable, ParameterWording{"is not a test parameter"});
  EXPECT_EQ(values.get("rate_hz"), 35.0);
  EXPECT_EQ(values.get("count"), 3.0);
  values.load(YamlFile("t.yaml", "%YAML:1.0\ncount: 7\n"));
  EXPECT_EQ(values.get("rate_hz"), 35.0);
  EXPECT_EQ(values.get("count"), 7.0);
  values.set("rate_hz", -0.0 + 1.0, "cli");
  EXPECT_EQ(values.get("rate_hz"), 1.0);
  EXPECT_THROW(values.get("nothing"), std::out_of_range);
  EXPECT_EQ(parameter_docs_row(kTable[1]), "| count | records | 3 | 1 | 10 | how many; a whole number |");
  EXPECT_NE(describe_parameters(values).find("rate_hz"), std::string::npos);
}

TEST(ParameterTable, EveryMistakeNamesTheFileKeyValueAndBound) {
  RSMS_VERIFIES("LLR-CFG-001", "HLR-CFG-001");
  EXPECT_EQ(error_of("rate: 3\n"), "t.yaml: rate is not a test parameter (expected one of rate_hz, count)");
  EXPECT_EQ(error_of("rate_hz: 300\n"), "t.yaml: rate_hz is out of bounds (300, expected [1, 100] Hz)");
  EXPECT_EQ(error_of("count: 2.5\n"), "t.yaml: count is not a whole number (2.5, expected [1, 10] records)");
  EXPECT_EQ(error_of("count: many\n"), "t.yaml: count is not a number (expected a finite number)");
  EXPECT_EQ(error_of("rate_hz: .nan\n"), "t.yaml: rate_hz is not finite (nan, expected a finite number)");
  EXPECT_EQ(error_of("- 1\n"), "t.yaml: is not a map of keys");
  EXPECT_EQ(error_of(""), "");
}

constexpr std::array kAimDefault{50.0, 0.0, -30.0};
constexpr std::array kLedsDefault{1.0, 2.0, 3.0, 4.0, 5.0, 6.0};
constexpr std::array kListTable{
    list_parameter("aim_point_hub_mm", "mm", kAimDefault, -1000.0, 1000.0, "where the cameras aim"),
    list_parameter("leds_mm", "mm", kLedsDefault, 3, 9, 3, -1000.0, 1000.0, "x y z of 1 to 3 LEDs"),
    Parameter{"baseline_mm", "mm", 200.0, 10.0, 1000.0, "between the cameras"},
};

std::string list_error(const std::string& body) { return error_of(body, kListTable, "rig.yaml"); }

TEST(ParameterTable, AFixedLengthListHasItsDefaultNumbersAndEachElementIsChecked) {
  RSMS_VERIFIES("LLR-CFG-003", "HLR-CFG-001");
  ParameterValues values(kListTable, ParameterWording{"is not a rig key"});
  ASSERT_EQ(values.list("aim_point_hub_mm").size(), 3u);
  EXPECT_EQ(values.list("aim_point_hub_mm")[2], -30.0);
  EXPECT_THROW(values.list("baseline_mm"), std::out_of_range);
  EXPECT_THROW(values.get("aim_point_hub_mm"), std::out_of_range);
  values.load(YamlFile("rig.yaml", "%YAML:1.0\naim_point_hub_mm: [1.5, -2, 3]\n"));
  EXPECT_EQ(values.list("aim_point_hub_mm")[0], 1.5);
  EXPECT_EQ(values.list("aim_point_hub_mm")[1], -2.0);
  EXPECT_EQ(values.get("baseline_mm"), 200.0);
  EXPECT_EQ(parameter_docs_row(kListTable[0]),
            "| aim_point_hub_mm | mm | [50, 0, -30] | -1000 | 1000 | where the cameras aim |");
  EXPECT_NE(describe_parameters(values).find("[1.5, -2, 3]"), std::string::npos);
  EXPECT_NE(describe_parameters(values).find("[50, 0, -30]"), std::string::npos);
  EXPECT_EQ(
      list_error("aim_point_hub_mm: [1, 2]\n"),
      "rig.yaml: aim_point_hub_mm is not a list of 3 numbers (2 elements, expected 3 numbers in [-1000, 1000] mm)");
  EXPECT_EQ(list_error("aim_point_hub_mm: 4\n"),
            "rig.yaml: aim_point_hub_mm is not a list of 3 numbers (4, expected 3 numbers in [-1000, 1000] mm)");
  EXPECT_EQ(list_error("aim_point_hub_mm: [1, 2000, 3]\n"),
            "rig.yaml: aim_point_hub_mm[1] is out of bounds (2000, expected 3 numbers in [-1000, 1000] mm)");
  EXPECT_EQ(list_error("aim_point_hub_mm: [1, x, 3]\n"),
            "rig.yaml: aim_point_hub_mm[1] is not a number (x, expected 3 numbers in [-1000, 1000] mm)");
  EXPECT_EQ(list_error("aim_point_hub_mm: [1, 2, .nan]\n"),
            "rig.yaml: aim_point_hub_mm[2] is out of bounds (nan, expected 3 numbers in [-1000, 1000] mm)");
  EXPECT_THROW(values.set("aim_point_hub_mm", 1.0, "cli"), ConfigError);
}

TEST(ParameterTable, AListOfBoundedLengthTakesAnyLengthInItsStepsAndNoOther) {
  RSMS_VERIFIES("LLR-CFG-003", "HLR-CFG-001");
  ParameterValues values(kListTable, ParameterWording{"is not a rig key"});
  EXPECT_EQ(values.list("leds_mm").size(), 6u);
  values.load(YamlFile("rig.yaml", "%YAML:1.0\nleds_mm: [7, 8, 9]\n"));
  ASSERT_EQ(values.list("leds_mm").size(), 3u);
  EXPECT_EQ(values.list("leds_mm")[2], 9.0);
  values.load(YamlFile("rig.yaml", "%YAML:1.0\nleds_mm: [1, 2, 3, 4, 5, 6, 7, 8, 9]\n"));
  EXPECT_EQ(values.list("leds_mm").size(), 9u);
  const std::string bound = "expected 3 to 9 (a multiple of 3) numbers in [-1000, 1000] mm)";
  EXPECT_EQ(list_error("leds_mm: [1, 2, 3, 4]\n"),
            "rig.yaml: leds_mm is not a list of 3 to 9 (a multiple of 3) numbers (4 elements, " + bound);
  EXPECT_EQ(list_error("leds_mm: []\n"),
            "rig.yaml: leds_mm is not a list of 3 to 9 (a multiple of 3) numbers (0 elements, " + bound);
  EXPECT_EQ(list_error("leds_mm: [1, 2, 3, 4, 5, 6, 7, 8, 9, 1, 2, 3]\n"),
            "rig.yaml: leds_mm is not a list of 3 to 9 (a multiple of 3) numbers (12 elements, " + bound);
  EXPECT_EQ(list_error("leds_mm: [1, 2, 3, 4, 5, 1e6]\n"), "rig.yaml: leds_mm[5] is out of bounds (1e+06, " + bound);
  EXPECT_EQ(parameter_docs_row(kListTable[1]),
            "| leds_mm | mm | [1, 2, 3, 4, 5, 6] | -1000 | 1000 | x y z of 1 to 3 LEDs |");
}

constexpr std::array<std::string_view, 2> kLinkWords{"serial", "udp"};

constexpr std::array kSectionTable{
    Parameter{"baud", "baud", 115200.0, 1200.0, 4000000.0, "bit rate", true},
    Parameter{"link", "-", 0.0, 0.0, 1.0, "the kind of link", false, kLinkWords},
    text_parameter("device", "path", "", "the tty"),
    text_parameter("bind_address", "IPv4", "127.0.0.1", "where to listen"),
};

std::string text_error(const std::string& body, const std::string& section = "") {
  ParameterValues values(kSectionTable, ParameterWording{"is not a link key"});
  try {
    const YamlFile file("d.yaml", "%YAML:1.0\n" + body);
    values.load(file, section.empty() ? file.root() : file.root()[section]);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ParameterTable, AFreeTextKeyHoldsTheScalarAsWrittenWithItsDefaultFromTheTable) {
  RSMS_VERIFIES("LLR-DEP-001", "LLR-CFG-001");
  ParameterValues values(kSectionTable, ParameterWording{"is not a link key"});
  EXPECT_EQ(values.text("device"), "");
  EXPECT_EQ(values.text("bind_address"), "127.0.0.1");
  EXPECT_EQ(values.text("link"), "serial");
  EXPECT_THROW(values.text("baud"), std::out_of_range);
  values.load(YamlFile("d.yaml", "%YAML:1.0\ndevice: /dev/ttyUSB0\nbind_address: 10.0.0.2\nlink: udp\n"));
  EXPECT_EQ(values.text("device"), "/dev/ttyUSB0");
  EXPECT_EQ(values.text("bind_address"), "10.0.0.2");  // a dotted quad is text, not a number
  EXPECT_EQ(values.text("link"), "udp");
  values.load(YamlFile("d.yaml", "%YAML:1.0\ndevice: 42\n"));  // a scalar that reads as a number is still text
  EXPECT_EQ(values.text("device"), "42");
  values.set_text("device", "/dev/ttyS3", "cli");
  EXPECT_EQ(values.text("device"), "/dev/ttyS3");
  EXPECT_EQ(parameter_docs_row(kSectionTable[2]), "| device | path | - | - | - | the tty |");
  EXPECT_EQ(parameter_docs_row(kSectionTable[3]), "| bind_address | IPv4 | 127.0.0.1 | - | - | where to listen |");
  EXPECT_NE(describe_parameters(values).find("/dev/ttyS3"), std::string::npos);
}

TEST(ParameterTable, AFreeTextMistakeNamesTheFileKeyValueAndBound) {
  RSMS_VERIFIES("LLR-DEP-001", "HLR-CFG-001");
  EXPECT_EQ(text_error("device:\n  - a\n"), "d.yaml: device is not text (expected a scalar (path))");
  EXPECT_EQ(text_error("device:\n"), "d.yaml: device is not text (expected a scalar (path))");
  EXPECT_EQ(text_error("device: \"/dev/tty\\tS0\"\n"),
            "d.yaml: device holds a control character (code 9, expected printable text of at most 1024 bytes)");
  EXPECT_EQ(text_error("device: " + std::string(1025, 'a') + "\n"),
            "d.yaml: device is too long (1025 bytes, expected printable text of at most 1024 bytes)");
  ParameterValues values(kSectionTable, ParameterWording{"is not a link key"});
  EXPECT_THROW(values.set_text("baud", "fast", "cli"), ConfigError);
  EXPECT_THROW(values.set_text("nothing", "x", "cli"), ConfigError);
}

TEST(ParameterTable, ASectionsKeysAreNamedByTheirPathInTheFile) {
  RSMS_VERIFIES("LLR-DEP-002", "HLR-CFG-001");
  EXPECT_EQ(text_error("left:\n  baud: 9600\n", "left"), "");
  EXPECT_EQ(text_error("left:\n  baud: 100\n", "left"),
            "d.yaml: left.baud is out of bounds (100, expected [1200, 4e+06] baud)");
  EXPECT_EQ(text_error("left:\n  bod: 9600\n", "left"),
            "d.yaml: left.bod is not a link key (expected one of baud, link, device, bind_address)");
  EXPECT_EQ(text_error("left:\n  link: can\n", "left"),
            "d.yaml: left.link is not one of its words (can, expected serial or udp)");
  EXPECT_EQ(text_error("left:\n  baud:\n", "left"), "d.yaml: left.baud is missing");
  EXPECT_EQ(text_error("left: 3\n", "left"),
            "d.yaml: left is not a map of keys (expected a map of baud, link, device, bind_address)");
  // Keys the caller reads as sections are skipped, and named among the known keys when another is wrong.
  ParameterValues values(kSectionTable, ParameterWording{"is not a link key"});
  constexpr std::array<std::string_view, 1> kSections{"left"};
  const YamlFile file("d.yaml", "%YAML:1.0\nbaud: 9600\nleft:\n  baud: 19200\n");
  values.load(file, file.root(), kSections);
  EXPECT_EQ(values.get("baud"), 9600.0);
  try {
    values.load(YamlFile("d.yaml", "%YAML:1.0\nright: 1\n"), YamlFile("d.yaml", "%YAML:1.0\nright: 1\n").root(),
                kSections);
    ADD_FAILURE() << "an unknown key was taken";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()),
              "d.yaml: right is not a link key (expected one of baud, link, device, bind_address, left)");
  }
}

}  // namespace
}  // namespace rsms::config
