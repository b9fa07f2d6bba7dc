// render.yaml on the parameter table (simulation/image_renderer.cpp): the table's defaults are the shipped file's
// values, every key is required, and the docs table is the code's.
#include <gtest/gtest.h>

#include <string>

#include "platform/config/parameter_table.hpp"
#include "platform/config/yaml_file.hpp"
#include "simulation/image_renderer.hpp"
#include "tests/support/config_files.hpp"
#include "tests/support/parameter_docs.hpp"
#include "tests/support/requirement_tag.hpp"
#include "tests/support/text_files.hpp"

TEST(RenderConfig, TheTablesDefaultsAreTheShippedFilesValuesAndEveryKeyIsRequired) {
  RSMS_VERIFIES("LLR-CFG-005", "LLR-CFG-001");
  const rsms::config::YamlFile shipped(RSMS_RENDER_FILE);
  std::size_t keys = 0;
  for (const auto& p : rsms::simulation::render_parameters()) {
    const rsms::config::YamlNode node = shipped[p.key];
    ASSERT_FALSE(node.absent()) << p.key;
    if (p.length > 0) {
      ASSERT_EQ(node.size(), p.default_list.size()) << p.key;
      for (std::size_t i = 0; i < node.size(); ++i) EXPECT_EQ(node[i].number(), p.default_list[i]) << p.key;
    } else {
      EXPECT_EQ(node.number(), p.default_value) << p.key;
    }
    ++keys;
  }
  EXPECT_EQ(keys, shipped.keys().size());  // the file has no key the table does not declare
  const std::string missing =
      rsms::test::config_load_error("render", "one-key", "white_peak_dn: 220.0\n",
                                    [](const std::string& path) { rsms::simulation::load_render_config(path); });
  EXPECT_NE(missing.find(": led_positions_hub_mm is missing"), std::string::npos) << missing;
}

TEST(RenderConfig, TheDocsTableIsTheCodesTable) {
  RSMS_VERIFIES("LLR-CFG-005");
  rsms::test::expect_docs_table_is_the_codes(RSMS_RENDERING_DOCS, "## render.yaml keys",
                                             rsms::simulation::render_parameters());
}
