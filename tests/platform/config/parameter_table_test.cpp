// The parameter table every configuration file declares its keys in (platform/config/parameter_table.hpp): the
// defaults come from the table, a file changes only the keys it names, and every mistake names file, key, value
// and bound.
#include "platform/config/parameter_table.hpp"

#include <gtest/gtest.h>

#include <array>
#include <string>

#include "platform/config/config_error.hpp"
#include "tests/support/requirement_tag.hpp"

namespace rsms::config {
namespace {

constexpr std::array kTable{
    Parameter{"rate_hz", "Hz", 35.0, 1.0, 100.0, "how often"},
    Parameter{"count", "records", 3.0, 1.0, 10.0, "how many; a whole number", true},
};

std::string error_of(const std::string& body) {
  ParameterValues values(kTable, ParameterWording{"is not a test parameter"});
  try {
    values.load(YamlFile("t.yaml", "%YAML:1.0\n" + body));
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

}  // namespace
}  // namespace rsms::config
