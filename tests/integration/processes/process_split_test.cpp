// Every component in its own process: `rsms acquisition --simulate --publish`, `rsms estimation --role primary`,
// `rsms health` and `rsms pai` as four real processes on one host, one unique DDS domain and partition. BladeState
// flows (the PAI sees revolutions), health publishes HealthStatus for acquisition and estimation, every process
// ends with exit 0 on SIGTERM, and no Fast DDS file is left in /dev/shm.
#include <dirent.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <thread>

#include "tests/support/json_files.hpp"
#include "tests/support/requirement_tag.hpp"
#include "tests/support/subprocess.hpp"
#include "tests/support/text_files.hpp"

using namespace std::chrono_literals;

namespace {

using rsms::test::read_text_file;

std::set<std::string> list_dir(const std::string& path) {
  std::set<std::string> names;
  if (DIR* d = opendir(path.c_str())) {
    while (const dirent* e = readdir(d)) {
      const std::string n = e->d_name;
      if (n != "." && n != "..") names.insert(n);
    }
    closedir(d);
  }
  return names;
}

// /dev/shm files some live process still maps or holds open: other tests on this machine may be running their
// own participants, and their files are not ours to count.
std::set<std::string> shm_files_in_use() {
  std::set<std::string> used;
  for (const auto& pid : list_dir("/proc")) {
    if (pid.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream maps("/proc/" + pid + "/maps");
    std::string line;
    while (std::getline(maps, line)) {
      const auto at = line.find("/dev/shm/");
      if (at != std::string::npos) used.insert(line.substr(at + 9));
    }
    for (const auto& fd : list_dir("/proc/" + pid + "/fd")) {
      char target[512];
      const auto n = readlink(("/proc/" + pid + "/fd/" + fd).c_str(), target, sizeof target - 1);
      if (n <= 0) continue;
      const std::string t(target, static_cast<std::size_t>(n));
      if (t.rfind("/dev/shm/", 0) == 0) used.insert(t.substr(9));
    }
  }
  return used;
}

}  // namespace

TEST(ProcessSplit, AcquisitionEstimationHealthAndPaiRunAsFourProcessesAndStopCleanly) {
  RSMS_VERIFIES("LLR-PRC-001", "LLR-PRC-002", "LLR-PRC-003", "HLR-PUB-001", "HLR-ACT-001");
  const std::string id = std::to_string(getpid());
  const std::string domain = std::to_string(60 + (getpid() + 71) % 150);
  const std::string partition = "rsms-process-split-" + id;
  const std::string acq_json = "/tmp/rsms-split-acq-" + id + ".json";
  const std::string health_json = "/tmp/rsms-split-health-" + id + ".json";
  const std::string est_json = "/tmp/rsms-split-est-" + id + ".json";
  const std::string pai_json = "/tmp/rsms-split-pai-" + id + ".json";
  const std::set<std::string> shm_before = list_dir("/dev/shm");
  const std::vector<std::string> bus{"--domain", domain, "--partition", partition};
  auto with_bus = [&](std::vector<std::string> a) {
    a.insert(a.end(), bus.begin(), bus.end());
    return a;
  };

  // The subscribers first; acquisition lets discovery settle for 1.5 s before its first trigger. Safety
  // durations bound every process should a signal go astray; the test ends them with SIGTERM well before.
  rsms::test::ChildProcess estimation(
      RSMS_CLI_PATH, with_bus({"estimation", "--role", "primary", "--duration", "40", "--json", est_json}));
  rsms::test::ChildProcess health(RSMS_CLI_PATH, with_bus({"health", "--duration", "40", "--json", health_json}));
  rsms::test::ChildProcess pai(RSMS_CLI_PATH, with_bus({"pai", "--duration", "40", "--json", pai_json}));
  ASSERT_TRUE(estimation.wait_for_output("rsms estimation: primary on DDS domain", 10)) << estimation.output_so_far();
  ASSERT_TRUE(health.wait_for_output("rsms health: on DDS domain", 10)) << health.output_so_far();
  ASSERT_TRUE(pai.wait_for_output("rsms pai: listening", 10)) << pai.output_so_far();
  rsms::test::ChildProcess acquisition(
      RSMS_CLI_PATH, with_bus({"acquisition", "--simulate", "--publish", "--duration", "40", "--json", acq_json}));

  // 1.5 s of discovery, then about 6 s of triggers (about 205 at 293 rpm and 7 per revolution).
  ASSERT_TRUE(acquisition.wait_for_output("rsms acquisition: simulated cameras on", 10)) << acquisition.output_so_far();
  std::this_thread::sleep_for(6s);
  acquisition.signal(SIGTERM);
  const auto acq = acquisition.wait(15);
  // One more health window after the last record, so the last records are judged and published.
  std::this_thread::sleep_for(1500ms);
  estimation.signal(SIGTERM);
  health.signal(SIGTERM);
  pai.signal(SIGTERM);
  const auto est = estimation.wait(15);
  const auto hlt = health.wait(15);
  const auto pai_result = pai.wait(15);

  EXPECT_EQ(acq.exit_code, 0) << acq.output;
  EXPECT_EQ(est.exit_code, 0) << est.output;
  EXPECT_EQ(hlt.exit_code, 0) << hlt.output;
  EXPECT_EQ(pai_result.exit_code, 0) << pai_result.output;

  // Acquisition: every record (MISSING ones too) went on the bus.
  const std::string acq_summary = read_text_file(acq_json);
  const nlohmann::json acq_j = rsms::test::parse_json(acq_summary, acq_json);
  const long long triggers = acq_j.at("triggers").get<long long>();
  EXPECT_GT(triggers, 150) << acq_summary;
  EXPECT_EQ(acq_j.at("published").get<long long>(), acq_j.at("samples").get<long long>()) << acq_summary;
  EXPECT_EQ(acq_j.at("publish_failures").get<long long>(), 0) << acq_summary;
  EXPECT_NE(acq.output.find("every record published: yes"), std::string::npos) << acq.output;

  // Estimation took them from the bus (reliable, matched before the first trigger: all of them).
  const std::string est_summary = read_text_file(est_json);
  const nlohmann::json est_j = rsms::test::parse_json(est_summary, est_json);
  EXPECT_EQ(est_j.at("samples").get<long long>(), triggers) << est_summary;
  EXPECT_GE(est_j.at("valid").get<long long>(), triggers * 9 / 10) << est_summary;

  // BladeState flowed to the PAI: revolutions and samples.
  const std::string pai_summary = read_text_file(pai_json);
  const nlohmann::json pai_j = rsms::test::parse_json(pai_summary, pai_json);
  EXPECT_GE(pai_j.at("samples_seen").get<long long>(), triggers * 9 / 10) << pai_summary;
  EXPECT_GE(pai_j.at("revolutions_seen").get<long long>(), triggers / 7 - 3) << pai_summary;
  EXPECT_NE(pai_result.output.find("flap mean"), std::string::npos) << pai_result.output;

  // Health saw both streams, judged them OK while they flowed, and published HealthStatus for both components
  // (the PAI heard them on the bus).
  const std::string health_summary = read_text_file(health_json);
  const nlohmann::json health_j = rsms::test::parse_json(health_summary, health_json);
  const nlohmann::json& acq_health = health_j.at("acquisition");
  const nlohmann::json& est_health = health_j.at("estimation");
  EXPECT_EQ(acq_health.at("records").get<long long>(), triggers) << health_summary;
  EXPECT_EQ(est_health.at("records").get<long long>(), triggers) << health_summary;
  EXPECT_GE(acq_health.at("states").at("ok").get<long long>(), 4) << health_summary;
  EXPECT_GE(est_health.at("states").at("ok").get<long long>(), 4) << health_summary;
  EXPECT_GT(health_j.at("health_published").get<long long>(), 8) << health_summary;
  EXPECT_NE(hlt.output.find("acquisition OK"), std::string::npos) << hlt.output;
  EXPECT_NE(pai_result.output.find("health acquisition: OK"), std::string::npos) << pai_result.output;
  EXPECT_NE(pai_result.output.find("health estimation: OK"), std::string::npos) << pai_result.output;

  // Clean shutdown: nothing of ours left in /dev/shm (files another test's live process maps are not ours).
  const auto in_use = shm_files_in_use();
  std::string left;
  for (const auto& name : list_dir("/dev/shm")) {
    if (shm_before.count(name) == 0 && in_use.count(name) == 0) left += name + " ";
  }
  EXPECT_EQ(left, "") << "left in /dev/shm by the four processes";
  std::printf(
      "process split: %lld triggers; estimation %lld samples; pai %lld samples, %lld revolutions; health %lld "
      "HealthStatus\n",
      triggers, est_j.at("samples").get<long long>(), pai_j.at("samples_seen").get<long long>(),
      pai_j.at("revolutions_seen").get<long long>(), health_j.at("health_published").get<long long>());
  for (const auto& path : {acq_json, health_json, est_json, pai_json}) std::remove(path.c_str());
}
