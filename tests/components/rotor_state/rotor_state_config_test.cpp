// The rotor-state filter's configuration: one table of keys (unit, default, bounds, meaning), the same in the docs,
// selecting the filter's parameters, and a loader that refuses every mistake with the file, key, value and bound.
#include "components/rotor_state/rotor_state_config.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <regex>
#include <string>

#include "tests/support/config_files.hpp"
#include "tests/support/requirement_tag.hpp"
#include "tests/support/text_files.hpp"

namespace {

std::string write_yaml(const std::string& name, const std::string& body) {
  return rsms::test::write_config_yaml("rotor-state-config", name, body);
}

std::string load_error(const std::string& name, const std::string& body) {
  return rsms::test::config_load_error("rotor-state-config", name, body, rsms::rotor_state::load_rotor_state_config);
}

}  // namespace

TEST(RotorStateConfig, DefaultsAndAFileOnTopOfThemSelectTheFilterParameters) {
  RSMS_VERIFIES("LLR-ROT-030");
  const rsms::rotor_state::RotorStateConfig defaults;
  for (const auto& p : rsms::rotor_state::rotor_state_parameters()) {
    EXPECT_EQ(defaults.get(p.key), p.default_value) << p.key;
    EXPECT_LE(p.min, p.default_value) << p.key;
    EXPECT_LE(p.default_value, p.max) << p.key;
    EXPECT_FALSE(p.unit.empty()) << p.key;
    EXPECT_FALSE(p.description.empty()) << p.key;
  }
  const auto d = defaults.filter_parameters();
  EXPECT_EQ(d.harmonics, 2);
  EXPECT_EQ(d.process_noise_deg2_s3[rsms::rotor_state::kPitch], 0.01);
  EXPECT_EQ(d.gate_chi2, 25.0);
  const std::string path =
      write_yaml("ok", "harmonics: 3\npitch_process_noise: 0.5\nflap_model_sigma: 0.02\nreacquire_samples: 4\n");
  const auto config = rsms::rotor_state::load_rotor_state_config(path);
  std::filesystem::remove(path);
  const auto p = config.filter_parameters();
  EXPECT_EQ(p.harmonics, 3);
  EXPECT_EQ(p.process_noise_deg2_s3[rsms::rotor_state::kPitch], 0.5);
  EXPECT_EQ(p.process_noise_deg2_s3[rsms::rotor_state::kFlap], 0.01);  // not in the file: the default
  EXPECT_EQ(p.model_sigma_deg[rsms::rotor_state::kFlap], 0.02);
  EXPECT_EQ(p.reacquire_samples, 4);
  const auto stage = config.stage_options(4, 3);
  EXPECT_EQ(stage.blade_count, 4);
  EXPECT_EQ(stage.blade_id, 3);
  EXPECT_EQ(stage.max_usable_sigma_deg, 0.125);
  EXPECT_EQ(stage.max_coast_s, 1.0);
  // What the table allows the filter takes (the table's bounds are inside the filter's own checks).
  for (const auto& q : rsms::rotor_state::rotor_state_parameters()) {
    for (const double v : {q.min, q.max}) {
      rsms::rotor_state::RotorStateConfig c;
      c.set(q.key, v, "test");
      EXPECT_NO_THROW(rsms::rotor_state::RotorStateStage(c.filter_parameters(), c.stage_options(5, 0)))
          << q.key << " = " << v;
    }
  }
}

TEST(RotorStateConfig, EveryMistakeIsRefusedNamingTheFileKeyValueAndBound) {
  RSMS_VERIFIES("LLR-ROT-030", "HLR-CFG-001");
  const std::string unknown = load_error("unknown", "gate_chi: 30\n");
  EXPECT_NE(unknown.find("gate_chi"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("rotor-state-config-"), std::string::npos) << unknown;  // the file
  EXPECT_NE(unknown.find("gate_chi2"), std::string::npos) << unknown;            // what it could have been
  const std::string bounds = load_error("bounds", "harmonics: 6\n");
  EXPECT_NE(bounds.find("harmonics"), std::string::npos) << bounds;
  EXPECT_NE(bounds.find("6"), std::string::npos) << bounds;
  EXPECT_NE(bounds.find("[1, 4]"), std::string::npos) << bounds;
  const std::string whole = load_error("whole", "reacquire_samples: 2.5\n");
  EXPECT_NE(whole.find("whole number"), std::string::npos) << whole;
  const std::string negative = load_error("negative", "lag_process_noise: -1\n");
  EXPECT_NE(negative.find("lag_process_noise"), std::string::npos) << negative;
  EXPECT_NE(negative.find("-1"), std::string::npos) << negative;
  EXPECT_EQ(load_error("fine", "gate_chi2: 16.3\n"), "");
}

TEST(RotorStateConfig, TheDocsTableIsTheCodesTable) {
  RSMS_VERIFIES("LLR-ROT-030");
  const std::string docs = rsms::test::read_text_file(RSMS_ROTOR_STATE_DOCS);
  ASSERT_FALSE(docs.empty()) << RSMS_ROTOR_STATE_DOCS;
  for (const auto& p : rsms::rotor_state::rotor_state_parameters()) {
    const std::string row = rsms::config::parameter_docs_row(p);
    EXPECT_NE(docs.find(row), std::string::npos) << "components/rotor_state/docs/README.md lacks the row\n" << row;
  }
  // And no row for a key the code does not have (the parameter table's rows: "| key | unit | default |").
  const std::regex key_row(R"(\n\| ([a-z_0-9]+) \| ([^|]+) \| [-0-9.e]+ \| [-0-9.e]+ \| [-0-9.e]+ \|)");
  int rows = 0;
  for (auto it = std::sregex_iterator(docs.begin(), docs.end(), key_row); it != std::sregex_iterator(); ++it) {
    const std::string key = (*it)[1];
    bool known = false;
    for (const auto& p : rsms::rotor_state::rotor_state_parameters()) known = known || p.key == key;
    EXPECT_TRUE(known) << "the docs name a key the code does not have: " << key;
    ++rows;
  }
  EXPECT_EQ(rows, static_cast<int>(rsms::rotor_state::rotor_state_parameters().size()));
}
