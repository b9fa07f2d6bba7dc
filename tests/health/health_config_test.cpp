// The health configuration: one table of keys (unit, default, bounds, meaning), the same in the docs, and a
// loader that refuses every mistake with the file, key, value and bound.
#include "health/health_config.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <utility>

#include "platform/config/config_error.hpp"
#include "tests/support/config_files.hpp"
#include "tests/support/requirement_tag.hpp"
#include "tests/support/subprocess.hpp"
#include "tests/support/text_files.hpp"

namespace {

std::string write_yaml(const std::string& name, const std::string& body) {
  return rsms::test::write_config_yaml("health-config", name, body);
}

// The ConfigError message of loading `body`, or "" when it loads.
std::string load_error(const std::string& name, const std::string& body) {
  return rsms::test::config_load_error("health-config", name, body,
                                       [](const std::string& path) { rsms::health::load_health_config(path); });
}

}  // namespace

TEST(HealthConfig, DefaultsAndAFileOnTopOfThemSelectTheComponentOptions) {
  RSMS_VERIFIES("LLR-HLT-005");
  const rsms::health::HealthConfig defaults;
  for (const auto& p : rsms::health::health_parameters()) {
    EXPECT_EQ(defaults.get(p.key), p.default_value) << p.key;
    EXPECT_LE(p.min, p.default_value) << p.key;
    EXPECT_LE(p.default_value, p.max) << p.key;
    EXPECT_FALSE(p.unit.empty()) << p.key;
    EXPECT_FALSE(p.description.empty()) << p.key;
  }
  const std::string path = write_yaml("ok", "window_s: 0.5\nloss_degraded_fraction: 0.02\nmin_records: 3\n");
  const auto config = rsms::health::load_health_config(path);
  std::filesystem::remove(path);
  const auto options = config.component_options();
  EXPECT_EQ(options.window.count(), 500);
  EXPECT_EQ(options.thresholds.degraded_loss_fraction, 0.02);
  EXPECT_EQ(options.thresholds.failed_loss_fraction, 0.5);  // not in the file: the default
  EXPECT_EQ(options.thresholds.hysteresis_fraction, 0.5);
  EXPECT_EQ(options.thresholds.min_triggers, 3u);
}

// The structs' initialisers are the table's defaults (health_parameters.hpp): a default-constructed options value
// and the one the table selects agree field by field (the struct once held hysteresis_fraction 0.0, the table 0.5).
TEST(HealthConfig, ADefaultConstructedOptionsValueHoldsTheTablesDefaults) {
  RSMS_VERIFIES("LLR-CFG-002", "LLR-CFG-001");
  const rsms::health::HealthComponentOptions initialised;
  const rsms::health::HealthComponentOptions table = rsms::health::HealthConfig().component_options();
  EXPECT_EQ(initialised.window, table.window);
  EXPECT_EQ(initialised.thresholds.degraded_loss_fraction, table.thresholds.degraded_loss_fraction);
  EXPECT_EQ(initialised.thresholds.failed_loss_fraction, table.thresholds.failed_loss_fraction);
  EXPECT_EQ(initialised.thresholds.hysteresis_fraction, table.thresholds.hysteresis_fraction);
  EXPECT_EQ(initialised.thresholds.hysteresis_fraction, 0.5);
  EXPECT_EQ(initialised.thresholds.min_triggers, table.thresholds.min_triggers);
  const auto& w = initialised.watchdogs;
  const auto& tw = table.watchdogs;
  EXPECT_EQ(w.tick, tw.tick);
  EXPECT_EQ(w.ping_period, tw.ping_period);
  for (const auto& [a, b] :
       {std::pair{w.acquisition_ping, tw.acquisition_ping}, std::pair{w.estimation_ping, tw.estimation_ping},
        std::pair{w.health_ping, tw.health_ping}}) {
    EXPECT_EQ(a.warn, b.warn);
    EXPECT_EQ(a.fatal, b.fatal);
  }
  EXPECT_EQ(w.frame_timeout, tw.frame_timeout);
  EXPECT_EQ(w.frame_timeout.count(), 43'000'000);
  EXPECT_EQ(w.trigger_timeout, tw.trigger_timeout);
  EXPECT_EQ(w.stroke_period, tw.stroke_period);
  const auto& c = initialised.cameras;
  const auto& tc = table.cameras;
  EXPECT_EQ(c.frame_rate_min_hz, tc.frame_rate_min_hz);
  EXPECT_EQ(c.frame_rate_max_hz, tc.frame_rate_max_hz);
  EXPECT_EQ(c.frame_rate_tolerance, tc.frame_rate_tolerance);
  EXPECT_EQ(c.missing_degraded, tc.missing_degraded);
  EXPECT_EQ(c.missing_failed, tc.missing_failed);
  EXPECT_EQ(c.crc_degraded, tc.crc_degraded);
  EXPECT_EQ(c.crc_failed, tc.crc_failed);
  const auto& e = initialised.estimation;
  const auto& te = table.estimation;
  EXPECT_EQ(e.recovered_degraded, te.recovered_degraded);
  EXPECT_EQ(e.recovered_failed, te.recovered_failed);
  EXPECT_EQ(e.latency_degraded_ms, te.latency_degraded_ms);
  EXPECT_EQ(e.latency_failed_ms, te.latency_failed_ms);
}

TEST(HealthConfig, EveryMistakeIsRefusedNamingTheFileKeyValueAndBound) {
  RSMS_VERIFIES("LLR-HLT-005", "HLR-CFG-001");
  const std::string unknown = load_error("unknown", "windw_s: 2\n");
  EXPECT_NE(unknown.find("windw_s"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("health-config-"), std::string::npos) << unknown;  // the file
  EXPECT_NE(unknown.find("window_s"), std::string::npos) << unknown;        // what it could have been
  const std::string bounds = load_error("bounds", "window_s: 120\n");
  EXPECT_NE(bounds.find("window_s"), std::string::npos) << bounds;
  EXPECT_NE(bounds.find("120"), std::string::npos) << bounds;
  EXPECT_NE(bounds.find("[0.1, 60] s"), std::string::npos) << bounds;
  const std::string whole = load_error("whole", "min_records: 2.5\n");
  EXPECT_NE(whole.find("whole number"), std::string::npos) << whole;
  const std::string crossed = load_error("crossed", "loss_degraded_fraction: 0.6\nloss_failed_fraction: 0.4\n");
  EXPECT_NE(crossed.find("loss_degraded_fraction"), std::string::npos) << crossed;
  EXPECT_NE(crossed.find("<= 0.4"), std::string::npos) << crossed;
  const std::string text = load_error("text", "hysteresis_fraction: lots\n");
  EXPECT_NE(text.find("hysteresis_fraction"), std::string::npos) << text;
  EXPECT_EQ(load_error("fine", "hysteresis_fraction: 0.25\n"), "");
}

TEST(HealthConfig, TheDocsTableIsTheCodesTable) {
  RSMS_VERIFIES("LLR-HLT-005");
  const std::string docs = rsms::test::read_text_file(RSMS_HEALTH_DOCS);
  ASSERT_FALSE(docs.empty()) << RSMS_HEALTH_DOCS;
  for (const auto& p : rsms::health::health_parameters()) {
    const std::string row = rsms::config::parameter_docs_row(p);
    EXPECT_NE(docs.find(row), std::string::npos) << "health/docs/README.md lacks the row\n" << row;
  }
  // And no row for a key the code does not have.
  const std::regex key_row(R"(\n\| ([a-z_]+) \| (s|ms|Hz|fraction|records) \|)");
  for (auto it = std::sregex_iterator(docs.begin(), docs.end(), key_row); it != std::sregex_iterator(); ++it) {
    const std::string key = (*it)[1];
    bool known = false;
    for (const auto& p : rsms::health::health_parameters()) known = known || p.key == key;
    EXPECT_TRUE(known) << "the docs name a key the code does not have: " << key;
  }
}

TEST(HealthConfig, TheCommandPrintsTheTableAndRefusesABadFile) {
  RSMS_VERIFIES("LLR-HLT-005");
  const auto printed = rsms::test::run_process(RSMS_CLI_PATH, {"health", "--print-config"});
  EXPECT_EQ(printed.exit_code, 0) << printed.output;
  for (const auto& p : rsms::health::health_parameters()) {
    EXPECT_NE(printed.output.find(std::string(p.key)), std::string::npos) << printed.output;
  }
  const std::string path = write_yaml("cli", "loss_failed_fraction: 7\n");
  const auto refused = rsms::test::run_process(RSMS_CLI_PATH, {"health", "--config", path, "--duration", "1"});
  std::filesystem::remove(path);
  EXPECT_EQ(refused.exit_code, 1) << refused.output;
  EXPECT_NE(refused.output.find("loss_failed_fraction"), std::string::npos) << refused.output;
  EXPECT_NE(refused.output.find("[0, 1] fraction"), std::string::npos) << refused.output;
  const auto missing = rsms::test::run_process(RSMS_CLI_PATH, {"health", "--config", "/nonexistent/health.yaml"});
  EXPECT_EQ(missing.exit_code, 2) << missing.output;
  EXPECT_NE(missing.output.find("/nonexistent/health.yaml"), std::string::npos) << missing.output;
}

TEST(HealthConfig, TheCommandStrokesAnExternalWatchdogAndRefusesAPathItCannotOpen) {
  RSMS_VERIFIES("LLR-HLT-009");
  const std::string path = testing::TempDir() + "rsms-health-strokes-" + std::to_string(getpid());
  std::filesystem::remove(path);
  const std::string domain = std::to_string(60 + (getpid() + 131) % 150);
  const std::string partition = "rsms-health-cli-" + std::to_string(getpid());
  const auto ran = rsms::test::run_process(RSMS_CLI_PATH, {"health", "--duration", "1", "--quiet", "--domain", domain,
                                                           "--partition", partition, "--external-watchdog", path});
  EXPECT_EQ(ran.exit_code, 0) << ran.output;
  ASSERT_TRUE(std::filesystem::exists(path)) << ran.output;
  // Every external_watchdog_period_s (0.1 s) for a second: about 10 strokes.
  EXPECT_GE(std::filesystem::file_size(path), 5u);
  EXPECT_LE(std::filesystem::file_size(path), 12u);
  std::filesystem::remove(path);
  const auto refused =
      rsms::test::run_process(RSMS_CLI_PATH, {"health", "--duration", "1", "--domain", domain, "--partition", partition,
                                              "--external-watchdog", "/nonexistent/dir/watchdog"});
  EXPECT_NE(refused.exit_code, 0) << refused.output;
  EXPECT_NE(refused.output.find("/nonexistent/dir/watchdog"), std::string::npos) << refused.output;
}
