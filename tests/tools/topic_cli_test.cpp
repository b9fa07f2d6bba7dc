// rsms topic list | echo | hz as real processes against real Fast DDS publishers in this test process: a domain
// and a partition of this test process's own, the loopback profile. Waits are bounded.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <future>
#include <regex>
#include <sstream>
#include <string>
#include <thread>

#include "platform/dds/participant.hpp"
#include "platform/dds/typed_writer.hpp"
#include "tests/support/json_files.hpp"
#include "tests/support/requirement_tag.hpp"
#include "tests/support/subprocess.hpp"
#include "tests/support/text_files.hpp"
#include "tests/tools/recording/test_samples.hpp"

using namespace std::chrono_literals;
using rsms::test::run_process;

namespace {

// Another offset than the other DDS tests' (60 + (pid + k) % 150 with k = 0, 7, 29, 71, 97, 113).
int test_domain() { return 60 + static_cast<int>((getpid() + 53) % 150); }
std::string test_partition() {
  return "rsms-topic-test-" + std::to_string(getpid()) + "-" +
         ::testing::UnitTest::GetInstance()->current_test_info()->name();
}

rsms::dds::ParticipantOptions publisher_options() {
  rsms::dds::ParticipantOptions options;
  options.domain_id = test_domain();
  options.partition = test_partition();
  options.name = "test-topic-publisher";
  return options;
}

std::vector<std::string> topic_args(std::vector<std::string> args) {
  for (auto a :
       {std::string("--domain"), std::to_string(test_domain()), std::string("--partition"), test_partition()}) {
    args.push_back(a);
  }
  return args;
}

// Runs `rsms topic ...` while `publish` is called again and again (it paces itself) until the process ends.
template <typename Publish>
rsms::test::ProcessResult run_while_publishing(const std::vector<std::string>& args, Publish publish) {
  auto child = std::async(std::launch::async, [&] { return run_process(RSMS_CLI_PATH, topic_args(args)); });
  const auto bound = std::chrono::steady_clock::now() + 60s;
  while (child.wait_for(0ms) != std::future_status::ready && std::chrono::steady_clock::now() < bound) publish();
  return child.get();
}

std::vector<std::string> lines_starting_with(const std::string& text, char c) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line.front() == c) out.push_back(line);
  }
  return out;
}

}  // namespace

TEST(TopicCli, ListShowsThePublishersTopicsWithTypeAndWriters) {
  RSMS_VERIFIES("LLR-CLI-054");
  rsms::dds::DdsParticipant participant(publisher_options());
  rsms::dds::TypedWriter<rsms::BladeStatePubSubType> states(participant, rsms::dds::kBladeStateTopic, 10);
  rsms::dds::TypedWriter<rsms::HealthStatusPubSubType> health(participant, rsms::dds::kHealthStatusTopic);
  const auto r = run_process(RSMS_CLI_PATH, topic_args({"topic", "list", "--wait", "3"}));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(std::regex_search(r.output, std::regex(R"(\nrsms/BladeState +rsms::BladeState +1\n)"))) << r.output;
  EXPECT_TRUE(std::regex_search(r.output, std::regex(R"(\nrsms/HealthStatus +rsms::HealthStatus +1\n)"))) << r.output;
  EXPECT_EQ(r.output.find("rsms/StereoCentroids"), std::string::npos) << r.output;  // no writer: not listed

  // Nothing on another partition: exit 1, saying so.
  const auto none = run_process(RSMS_CLI_PATH, {"topic", "list", "--wait", "1", "--domain",
                                                std::to_string(test_domain()), "--partition", test_partition() + "-x"});
  EXPECT_EQ(none.exit_code, 1) << none.output;
  EXPECT_NE(none.output.find("no RSMS topic has a writer"), std::string::npos) << none.output;
}

TEST(TopicCli, EchoCountJsonlPrintsThatManyParseableLines) {
  RSMS_VERIFIES("LLR-CLI-055");
  rsms::dds::DdsParticipant participant(publisher_options());
  rsms::dds::TypedWriter<rsms::BladeStatePubSubType> states(participant, rsms::dds::kBladeStateTopic, 10);
  std::uint64_t seq = 0;
  const auto r =
      run_while_publishing({"topic", "echo", "BladeState", "--count", "3", "--jsonl", "--duration", "30"}, [&] {
        if (states.matched_readers() > 0) states.write(rsms::test::blade_state_sample(seq++));
        std::this_thread::sleep_for(20ms);
      });
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto lines = lines_starting_with(r.output, '{');
  ASSERT_EQ(lines.size(), 3u) << r.output;
  // Each line is a JSON object with the columns of the blade_state table (read back as values).
  for (const std::string& line : lines) {
    const nlohmann::json o = rsms::test::parse_json(line);
    const std::string status = o.at("status").get<std::string>();
    EXPECT_TRUE(status == "RECOVERED" || status == "VALID") << line;
    EXPECT_GE(o.at("disks_used").get<int>(), 7) << line;
    EXPECT_EQ(o.at("pitch_deg").get<double>(), 7.123456789012345) << line;
    EXPECT_FALSE(o.contains("cdr")) << line;
  }
}

TEST(TopicCli, EchoCsvHasTheRecordingColumnsAndUnknownTopicsAreUsageErrors) {
  RSMS_VERIFIES("LLR-CLI-055", "LLR-CLI-002");
  rsms::dds::DdsParticipant participant(publisher_options());
  rsms::dds::TypedWriter<rsms::HealthStatusPubSubType> health(participant, rsms::dds::kHealthStatusTopic);
  std::uint64_t seq = 0;
  const auto r =
      run_while_publishing({"topic", "echo", "rsms/HealthStatus", "--count", "2", "--csv", "--duration", "30"}, [&] {
        if (health.matched_readers() > 0) health.write(rsms::test::health_sample(seq++));
        std::this_thread::sleep_for(20ms);
      });
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("\nrecv_time_ns,component_name,unit_name,seq_no,time_ns,state,reason,triggers,valid,"
                          "recovered,degraded,invalid,missing,counters\n"),
            std::string::npos)
      << r.output;
  // Data rows start with recv_time_ns, a steady-clock count: any leading digit (it was '1' only on a machine up
  // for less than ~3 h).
  std::size_t rows = 0;
  for (char digit = '0'; digit <= '9'; ++digit) rows += lines_starting_with(r.output, digit).size();
  EXPECT_EQ(rows, 2u) << r.output;

  const auto unknown = run_process(RSMS_CLI_PATH, topic_args({"topic", "echo", "BladeStates"}));
  EXPECT_EQ(unknown.exit_code, 2) << unknown.output;
  EXPECT_NE(unknown.output.find("unknown topic 'BladeStates'"), std::string::npos) << unknown.output;
  const auto other_action = run_process(RSMS_CLI_PATH, topic_args({"topic", "hz", "BladeState", "--count", "3"}));
  EXPECT_EQ(other_action.exit_code, 2) << other_action.output;
  EXPECT_NE(other_action.output.find("--count goes with echo only"), std::string::npos) << other_action.output;
}

TEST(TopicCli, HzMeasuresAKnownRateAndComparesItWithTheProfileDeadline) {
  RSMS_VERIFIES("LLR-CLI-056");
  rsms::dds::DdsParticipant participant(publisher_options());
  rsms::dds::TypedWriter<rsms::BladeStatePubSubType> states(participant, rsms::dds::kBladeStateTopic, 10);
  // 40 samples/s on absolute times (25 ms apart, within BladeState's 57 ms deadline).
  std::uint64_t seq = 0;
  auto next = std::chrono::steady_clock::now();
  const auto r = run_while_publishing({"topic", "hz", "BladeState", "--duration", "4"}, [&] {
    next += 25ms;
    std::this_thread::sleep_until(next);
    states.write(rsms::test::blade_state_sample(seq++));
  });
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(
      r.output, m,
      std::regex(R"(rsms topic hz: rsms/BladeState: rate ([0-9.]+) samples/s, period min ([0-9.]+) max ([0-9.]+) )"
                 R"(mean ([0-9.]+) ms over ([0-9]+) periods.*; deadline 57.00 ms \(rsms.BladeState.reader\): )"
                 R"(max period (within|EXCEEDS))")))
      << r.output;
  EXPECT_NEAR(std::stod(m[1]), 40.0, 4.0) << r.output;  // 10 %: a shared 2-core machine
  EXPECT_NEAR(std::stod(m[4]), 25.0, 2.5) << r.output;
  EXPECT_GE(std::stoi(m[5]), 60) << r.output;  // about 3 s of samples after discovery
  EXPECT_LE(std::stod(m[2]), std::stod(m[4]));
  EXPECT_GE(std::stod(m[3]), std::stod(m[4]));
}
