// The configuration of `rsms run` on the parameter table (tools/run/run_config.hpp): the defaults are the table's,
// the docs table (tools/docs/run.md) is the code's row for row, and the YAML text of the defaults is what it was.
#include "tools/run/run_config.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "tests/support/requirement_tag.hpp"

namespace {

std::string read_docs() {
  std::ifstream in(RSMS_RUN_DOCS);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(RunConfig, TheDocsTableIsTheCodesTable) {
  RSMS_VERIFIES("LLR-RUN-002", "LLR-CFG-001");
  const std::string docs = read_docs();
  ASSERT_FALSE(docs.empty()) << RSMS_RUN_DOCS;
  for (const auto& p : rsms::tools::run_parameters()) {
    const std::string row = rsms::config::parameter_docs_row(p);
    EXPECT_NE(docs.find("\n" + row + "\n"), std::string::npos) << "tools/docs/run.md lacks the row\n" << row;
  }
  // And no row for a key the code does not have: every row of the configuration table names a key of the code.
  const std::string section = docs.substr(docs.find("| key | unit | default | min | max | description |"));
  std::istringstream lines(section.substr(0, section.find("\n\n")));
  int rows = 0;
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("| key |", 0) == 0 || line.rfind("| --- |", 0) == 0) continue;
    const std::string key = line.substr(2, line.find(" |", 2) - 2);
    bool known = false;
    for (const auto& p : rsms::tools::run_parameters()) known = known || p.key == key;
    EXPECT_TRUE(known) << "the docs name a key the code does not have: " << key;
    ++rows;
  }
  EXPECT_EQ(rows, static_cast<int>(rsms::tools::run_parameters().size()));
}

TEST(RunConfig, TheDefaultsAreTheTablesAndTheirTextIsUnchanged) {
  RSMS_VERIFIES("LLR-RUN-002", "LLR-CFG-001");
  const rsms::tools::RunConfig c = rsms::tools::default_run_config();
  EXPECT_EQ(c.rig.rpm, 293.0);
  EXPECT_EQ(c.rig.seed, 1U);
  EXPECT_EQ(c.rig.pattern, rsms::estimation::Pattern::C);
  EXPECT_EQ(rsms::tools::to_yaml(c),
            "%YAML:1.0\n---\nrpm: 293\nnoise_px: 0.05\nbyte_error_rate: 0\ndrop_rate: 0\nprocessing_delay_ms: 20\n"
            "seed: 1\nblade_id: 0\npattern: \"C\"\n");
}

}  // namespace
