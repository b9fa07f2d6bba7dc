// Across hosts (issue 6 item 7): the deployment on a flight-test network is one process per computer. Here
// acquisition, estimation and the PAI each run on a "computer" of their own (a network namespace with only `lo`
// and an eth0 plugged into a bridge, tools/netlab/netns_lab.hpp), with the deployment profile: UDP only, on
// eth0 only. The data flow must be the one of the same processes on one host (tests/integration/processes):
// every trigger estimated, BladeState at the PAI. Twice: with SPDP multicast, and on a network that carries no
// multicast with a Fast DDS discovery server (platform/dds/rsms_discovery_server.xml) on the estimation computer.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>

#include "tests/support/json_files.hpp"
#include "tests/support/requirement_tag.hpp"
#include "tests/support/subprocess.hpp"
#include "tests/support/text_files.hpp"
#include "tools/netlab/netns_lab.hpp"

using namespace std::chrono_literals;
using rsms::netlab::NetnsLab;
using rsms::test::read_json_file;
using rsms::test::read_text_file;

namespace {

// The reference installation's addresses (platform/dds/rsms_dds_profiles.xml, rsms_discovery_server.xml): the
// estimation computer is 10.61.0.1 and runs the discovery server.
const std::vector<NetnsLab::Host> kHosts{
    {"estimation", "10.61.0.1"}, {"acquisition", "10.61.0.2"}, {"pai", "10.61.0.3"}};

struct Flow {
  long long triggers = -1, published = -1, estimated = -1, pai_samples = -1, pai_revolutions = -1;
  std::uint64_t acquisition_port_bytes = 0, pai_port_bytes = 0;
};

// acquisition -> estimation -> PAI across the lab, `env` added to every rsms process. The acquisition starts
// triggering once the estimation's reader has matched (--wait-for-readers 1) and stops by itself after 6 s.
Flow run_flow(const NetnsLab& lab, const std::vector<std::string>& env) {
  const std::string id = std::to_string(getpid());
  const std::string domain = std::to_string(60 + (getpid() + 113) % 150);
  const std::string acq_json = testing::TempDir() + "multihost-acq-" + id + ".json";
  const std::string est_json = testing::TempDir() + "multihost-est-" + id + ".json";
  const std::string pai_json = testing::TempDir() + "multihost-pai-" + id + ".json";
  const auto on = [&](const std::string& host, std::vector<std::string> args) {
    args.insert(args.end(), {"--domain", domain});
    return std::make_unique<rsms::test::ChildProcess>(NetnsLab::exec_program(),
                                                      lab.exec_args(host, RSMS_CLI_PATH, args, env));
  };
  Flow flow;
  const auto acq_before = lab.switch_port_bytes("acquisition");
  const auto pai_before = lab.switch_port_bytes("pai");
  auto estimation = on("estimation", {"estimation", "--role", "primary", "--duration", "60", "--json", est_json});
  auto pai = on("pai", {"pai", "--duration", "60", "--json", pai_json});
  EXPECT_TRUE(estimation->wait_for_output("rsms estimation: primary on DDS domain", 10)) << estimation->output_so_far();
  EXPECT_TRUE(pai->wait_for_output("rsms pai: listening", 10)) << pai->output_so_far();
  auto acquisition = on("acquisition", {"acquisition", "--simulate", "--publish", "--wait-for-readers", "1",
                                        "--duration", "6", "--json", acq_json});
  const auto acq = acquisition->wait(50);
  std::this_thread::sleep_for(1s);  // the last BladeState on its way to the PAI
  estimation->signal(SIGTERM);
  pai->signal(SIGTERM);
  const auto est = estimation->wait(15);
  const auto pai_result = pai->wait(15);
  EXPECT_EQ(acq.exit_code, 0) << acq.output;
  EXPECT_EQ(est.exit_code, 0) << est.output;
  EXPECT_EQ(pai_result.exit_code, 0) << pai_result.output;

  const nlohmann::json acq_summary = read_json_file(acq_json);
  const nlohmann::json est_summary = read_json_file(est_json);
  const nlohmann::json pai_summary = read_json_file(pai_json);
  flow.triggers = acq_summary.at("triggers").get<long long>();
  flow.published = acq_summary.at("published").get<long long>();
  flow.estimated = est_summary.at("samples").get<long long>();
  flow.pai_samples = pai_summary.at("samples_seen").get<long long>();
  flow.pai_revolutions = pai_summary.at("revolutions_seen").get<long long>();
  flow.acquisition_port_bytes = lab.switch_port_bytes("acquisition") - acq_before;
  flow.pai_port_bytes = lab.switch_port_bytes("pai") - pai_before;
  for (const auto& path : {acq_json, est_json, pai_json}) std::remove(path.c_str());
  return flow;
}

// The flow of the four-process test on one host: every record published and estimated, the PAI at 90 % or
// more of the samples (it may match the BladeState writer a little after the first sample), revolutions.
void expect_one_host_flow(const Flow& f, const char* variant) {
  std::printf(
      "multihost (%s): %lld triggers, %lld published, %lld estimated; pai %lld samples, %lld revolutions; "
      "switch ports: acquisition %llu B, pai %llu B\n",
      variant, f.triggers, f.published, f.estimated, f.pai_samples, f.pai_revolutions,
      static_cast<unsigned long long>(f.acquisition_port_bytes), static_cast<unsigned long long>(f.pai_port_bytes));
  EXPECT_GT(f.triggers, 150) << variant;
  EXPECT_EQ(f.published, f.triggers) << variant;
  EXPECT_EQ(f.estimated, f.triggers) << variant;
  EXPECT_GE(f.pai_samples, f.triggers * 9 / 10) << variant;
  EXPECT_GE(f.pai_revolutions, f.triggers / 7 - 3) << variant;
  // It all crossed the switch: about 200 bytes per StereoCentroids out of the acquisition computer and a
  // BladeState per sample into the PAI's.
  EXPECT_GT(f.acquisition_port_bytes, static_cast<std::uint64_t>(f.triggers) * 150) << variant;
  EXPECT_GT(f.pai_port_bytes, static_cast<std::uint64_t>(f.pai_samples) * 100) << variant;
}

}  // namespace

TEST(MultiHost, OneProcessPerComputerOverUdpWithMulticastDiscovery) {
  RSMS_VERIFIES("LLR-PRC-004", "HLR-PUB-001");
  if (const auto why = NetnsLab::unavailable_reason(); !why.empty()) GTEST_SKIP() << why;
  const NetnsLab lab("mh" + std::to_string(getpid()), kHosts);
  expect_one_host_flow(run_flow(lab, {}), "multicast");
}

TEST(MultiHost, OneProcessPerComputerWithoutMulticastThroughADiscoveryServer) {
  RSMS_VERIFIES("LLR-PRC-004", "LLR-DDS-007", "HLR-PUB-001");
  if (const auto why = NetnsLab::unavailable_reason(); !why.empty()) GTEST_SKIP() << why;
  NetnsLab lab("ds" + std::to_string(getpid()), kHosts);
  lab.block_multicast();
  // The server of the shipped profile, on the estimation computer (fast-discovery-server is what
  // `fastdds discovery` runs; started directly so that a signal reaches it).
  rsms::test::ChildProcess server(
      NetnsLab::exec_program(),
      lab.exec_args("estimation", "/usr/bin/fast-discovery-server", {"-x", RSMS_DISCOVERY_SERVER_XML}));
  ASSERT_TRUE(server.wait_for_output("Server is running", 10)) << server.output_so_far();
  const Flow flow = run_flow(lab, {"RSMS_DDS_DISCOVERY_SERVER=10.61.0.1:11811"});
  server.signal(SIGTERM);
  server.wait(10);
  expect_one_host_flow(flow, "discovery server");
  // The network really carried no multicast: what the participants tried to send was dropped.
  std::uint64_t dropped = 0;
  for (const auto& host : kHosts) dropped += lab.multicast_dropped(host.name);
  std::printf("multihost (discovery server): %llu multicast packets dropped\n",
              static_cast<unsigned long long>(dropped));
  EXPECT_GT(dropped, 0u);
}
