// Sections of a configuration file (platform/config/parameter_sections.hpp): a map of keys under a key, and a list
// of such maps, each refused with the file, its path in the file and the bound.
#include "platform/config/parameter_sections.hpp"

#include <gtest/gtest.h>

#include <string>

#include "platform/config/config_error.hpp"
#include "tests/support/requirement_tag.hpp"

namespace rsms::config {
namespace {

YamlFile file_of(const std::string& body) { return YamlFile("d.yaml", "%YAML:1.0\n" + body); }

std::string repeated_error(const std::string& body, std::size_t min = 1, std::size_t max = 2) {
  const YamlFile file = file_of(body);
  try {
    repeated_section(file, file.root(), "blades", min, max);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ParameterSections, ARepeatedSectionIsAListOfMapsNamedByTheirIndex) {
  RSMS_VERIFIES("LLR-DEP-002");
  const YamlFile file = file_of("blades:\n  - blade_id: 0\n    left:\n      baud: 9600\n  - blade_id: 1\n");
  const auto blades = repeated_section(file, file.root(), "blades", 1, 2);
  ASSERT_EQ(blades.size(), 2u);
  EXPECT_EQ(blades[1].name(), "blades[1]");
  EXPECT_EQ(blades[1]["blade_id"].integer(), 1);
  const YamlNode left = section(file, blades[0], "left", true);
  EXPECT_EQ(left["baud"].name(), "blades[0].left.baud");
  EXPECT_TRUE(section(file, blades[1], "left", false).absent());
  EXPECT_TRUE(repeated_section(file, file.root(), "cameras", 0, 2).empty());
}

TEST(ParameterSections, EveryMistakeNamesTheFileThePathAndTheBound) {
  RSMS_VERIFIES("LLR-DEP-002", "HLR-CFG-001");
  EXPECT_EQ(repeated_error("other: 1\n"), "d.yaml: blades is missing (expected 1 to 2 maps of keys, one per item)");
  EXPECT_EQ(repeated_error("blades: 3\n"),
            "d.yaml: blades is not a list (3, expected 1 to 2 maps of keys, one per item)");
  EXPECT_EQ(repeated_error("blades:\n  - a: 1\n  - a: 2\n  - a: 3\n"),
            "d.yaml: blades has the wrong number of items (3, expected 1 to 2 maps of keys, one per item)");
  EXPECT_EQ(repeated_error("blades: []\n"),
            "d.yaml: blades has the wrong number of items (0, expected 1 to 2 maps of keys, one per item)");
  EXPECT_EQ(repeated_error("blades:\n  - a: 1\n  - 7\n"),
            "d.yaml: blades[1] is not a map of keys (7, expected 1 to 2 maps of keys, one per item)");
  const YamlFile file = file_of("trigger: serial\nblades:\n  - a: 1\n");
  try {
    section(file, file.root(), "trigger", true);
    ADD_FAILURE() << "a word was taken for a section";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), "d.yaml: trigger is not a map of keys (serial, expected a map of keys)");
  }
  try {
    section(file, repeated_section(file, file.root(), "blades", 1, 1)[0], "left", true);
    ADD_FAILURE() << "a missing section was taken";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), "d.yaml: blades[0].left is missing (expected a map of keys)");
  }
}

}  // namespace
}  // namespace rsms::config
