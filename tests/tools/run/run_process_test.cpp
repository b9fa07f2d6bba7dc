// `rsms run`, the main job, as a real process with `rsms pai` attached on the same DDS domain: the whole
// chain runs, every trigger is accounted for, and the PAI sees the revolutions it publishes.
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <sstream>

#include "tests/support/json_files.hpp"
#include "tests/support/requirement_tag.hpp"
#include "tests/support/subprocess.hpp"
#include "tests/support/text_files.hpp"

namespace {

using rsms::test::read_text_file;

}  // namespace

TEST(RunProcess, TheWholeChainRunsAndThePaiSeesItsRevolutions) {
  RSMS_VERIFIES("LLR-RUN-001", "LLR-RUN-003", "LLR-CMP-009", "HLR-ACT-001", "HLR-PUB-001");
  const std::string id = std::to_string(getpid());
  const std::string domain = std::to_string(60 + getpid() % 150);
  const std::string partition = "rsms-run-test-" + id;
  const std::string run_json = "/tmp/rsms-run-" + id + ".json";
  const std::string pai_json = "/tmp/rsms-run-pai-" + id + ".json";
  rsms::test::ChildProcess pai(RSMS_CLI_PATH, {"pai", "--domain", domain, "--partition", partition, "--duration", "9",
                                               "--json", pai_json});
  const auto run = rsms::test::run_process(RSMS_CLI_PATH, {"run", "--duration", "6", "--domain", domain, "--partition",
                                                           partition, "--json", run_json});
  const auto pai_result = pai.wait(20);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("rev "), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("counters add up: yes"), std::string::npos) << run.output;

  const std::string summary = read_text_file(run_json);
  const nlohmann::json j = rsms::test::parse_json(summary, run_json);
  const nlohmann::json& samples = j.at("samples");
  const nlohmann::json& memory = j.at("memory_kb");
  const long long triggers = j.at("triggers").get<long long>();
  EXPECT_GT(triggers, 150) << summary;  // 6 s at 293 rpm and 7 per revolution: about 205
  const long long counted = samples.at("valid").get<long long>() + samples.at("recovered").get<long long>() +
                            samples.at("degraded").get<long long>() + samples.at("invalid").get<long long>() +
                            samples.at("missing").get<long long>();
  EXPECT_EQ(counted, triggers) << summary;
  EXPECT_EQ(j.at("samples_published").get<long long>(), triggers) << summary;
  EXPECT_EQ(j.at("corrupted_frames_accepted").get<long long>(), 0) << summary;
  // Every accepted frame was checked against what its camera sent: none was too old to verify (the exit
  // status depends on it too).
  EXPECT_EQ(j.at("unverifiable_frames").get<long long>(), 0) << summary;
  EXPECT_NE(run.output.find(", unverifiable frames 0, counters add up: yes"), std::string::npos) << run.output;
  EXPECT_TRUE(j.at("counters_add_up").get<bool>()) << summary;
  EXPECT_GE(samples.at("valid").get<long long>(), triggers * 9 / 10) << summary;
  // Memory: a 6 s run has no 10 s point (no growth measured), but its end and peak RSS.
  EXPECT_EQ(memory.at("rss_after_10s").get<long long>(), -1) << summary;
  EXPECT_GT(memory.at("rss_end").get<long long>(), 1000) << summary;
  EXPECT_GE(memory.at("peak").get<long long>(), memory.at("rss_end").get<long long>()) << summary;
  EXPECT_NE(run.output.find("rsms run: memory: RSS"), std::string::npos) << run.output;

  ASSERT_EQ(pai_result.exit_code, 0) << pai_result.output;
  const std::string pai_summary = read_text_file(pai_json);
  const nlohmann::json pai_j = rsms::test::parse_json(pai_summary, pai_json);
  // The PAI joined before the run started: it sees (nearly) every sample and every revolution.
  EXPECT_GE(pai_j.at("samples_seen").get<long long>(), triggers * 9 / 10) << pai_summary;
  EXPECT_GE(pai_j.at("revolutions_seen").get<long long>(), j.at("revolutions").get<long long>() - 2) << pai_summary;
  EXPECT_NE(pai_result.output.find("flap mean"), std::string::npos) << pai_result.output;
  std::remove(run_json.c_str());
  std::remove(pai_json.c_str());
}

TEST(RunProcess, ABadConfigurationIsRefusedNamingFileKeyValueAndBound) {
  RSMS_VERIFIES("LLR-RUN-002", "HLR-CFG-001");
  const std::string path = "/tmp/rsms-run-bad-" + std::to_string(getpid()) + ".yaml";
  std::ofstream(path) << "%YAML:1.0\n---\nrpm: 900\n";
  const auto r = rsms::test::run_process(RSMS_CLI_PATH, {"run", "--duration", "1", "--config", path});
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find(path + ": rpm is out of range (900, expected [100, 500])"), std::string::npos) << r.output;
  std::ofstream(path) << "%YAML:1.0\n---\nrmp: 300\n";
  const auto typo = rsms::test::run_process(RSMS_CLI_PATH, {"run", "--duration", "1", "--config", path});
  EXPECT_EQ(typo.exit_code, 1) << typo.output;
  EXPECT_NE(typo.output.find("rmp is not a key of the run configuration"), std::string::npos) << typo.output;
  std::ofstream(path) << "%YAML:1.0\n---\n- 1\n";  // a list at the top (found by fuzz/run_config_loader)
  const auto list = rsms::test::run_process(RSMS_CLI_PATH, {"run", "--duration", "1", "--config", path});
  EXPECT_EQ(list.exit_code, 1) << list.output;
  EXPECT_NE(list.output.find(path + ": is not a map of keys"), std::string::npos) << list.output;
  std::remove(path.c_str());
  const auto missing = rsms::test::run_process(RSMS_CLI_PATH, {"run", "--config", "/nonexistent/run.yaml"});
  EXPECT_EQ(missing.exit_code, 2) << missing.output;
  EXPECT_NE(missing.output.find("/nonexistent/run.yaml"), std::string::npos) << missing.output;
}
