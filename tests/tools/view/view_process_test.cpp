// `rsms view` as a real process: its page and dygraphs over HTTP, and live updates over a WebSocket to Beast
// clients while `rsms run` (the virtual rig) publishes on the same DDS domain (loopback, own domain and partition).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <chrono>
#include <csignal>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "tests/support/json_files.hpp"
#include "tests/support/requirement_tag.hpp"
#include "tests/support/subprocess.hpp"
#include "tests/tools/view/beast_client.hpp"
#include "tests/tools/view/view_launch.hpp"

namespace {

using namespace std::chrono_literals;
using rsms::test::WebSocketClient;

std::string file_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

nlohmann::json next_message(WebSocketClient& client) {
  const auto text = client.read(5000ms);
  if (!text) return nullptr;
  return rsms::test::parse_json(*text, "a pushed message");
}

}  // namespace

TEST(ViewProcess, ServesItsPageAndDebiansDygraphsAndNothingElse) {
  RSMS_VERIFIES("LLR-VIEW-007");
  auto view = rsms::test::start_view({"--duration", "20"});
  ASSERT_NE(view.port, 0);
  const auto page = rsms::test::http_get(view.port, "/");
  EXPECT_EQ(page.status, 200);
  EXPECT_EQ(page.content_type, "text/html; charset=utf-8");
  EXPECT_EQ(page.body, file_text(std::string(RSMS_VIEW_WEB_DIR) + "/index.html"));  // the copy built in
  for (const std::string name : {"view.js", "view.css"}) {
    const auto r = rsms::test::http_get(view.port, "/" + name);
    EXPECT_EQ(r.status, 200) << name;
    EXPECT_EQ(r.body, file_text(std::string(RSMS_VIEW_WEB_DIR) + "/" + name)) << name;
  }
  const auto dygraphs = rsms::test::http_get(view.port, "/dygraphs/dygraph.min.js");
  EXPECT_EQ(dygraphs.status, 200);
  EXPECT_EQ(dygraphs.content_type, "application/javascript; charset=utf-8");
  EXPECT_EQ(dygraphs.body, file_text("/usr/share/javascript/dygraphs/dygraph.min.js"));
  EXPECT_GT(dygraphs.body.size(), 50000u);
  EXPECT_EQ(rsms::test::http_get(view.port, "/dygraphs/dygraph.min.css").status, 200);
  // Nothing outside the page's files and the dygraphs folder, however the path is written.
  for (const std::string bad : {"/etc/passwd", "/dygraphs/../../../../etc/passwd", "/dygraphs/..%2f..%2fetc%2fpasswd",
                                "/dygraphs/", "/dygraphs/.hidden", "/index.htm", "/ws"}) {
    EXPECT_EQ(rsms::test::http_get(view.port, bad).status, 404) << bad;
  }
  // The page loads nothing from the internet: every script and style it names is one of its own.
  for (const std::string& text : {page.body, file_text(std::string(RSMS_VIEW_WEB_DIR) + "/view.js")}) {
    EXPECT_EQ(text.find("http://"), std::string::npos);
    EXPECT_EQ(text.find("https://"), std::string::npos);
  }
  EXPECT_NE(page.body.find("src=\"/dygraphs/dygraph.min.js\""), std::string::npos);
}

TEST(ViewProcess, WithoutAPublisherThePushedDataSayNoPublisher) {
  RSMS_VERIFIES("LLR-VIEW-010");
  auto view = rsms::test::start_view({"--duration", "20"});
  ASSERT_NE(view.port, 0);
  WebSocketClient client(view.port, "/ws");
  nlohmann::json last;
  const auto end = std::chrono::steady_clock::now() + 8s;
  while (std::chrono::steady_clock::now() < end) {
    last = next_message(client);
    ASSERT_FALSE(last.is_null());
    if (last.at("bus").at("state") == "no_publisher") break;
  }
  EXPECT_EQ(last.at("bus").at("state"), "no_publisher") << last.dump();
  EXPECT_EQ(last.at("bus").at("banner"),
            "NO PUBLISHER: no BladeState writer on this domain yet (is `rsms run` running?)");
  EXPECT_TRUE(last.at("points").empty());
}

TEST(ViewProcess, BrowsersReceiveSamplesWithStatusesAndAStalledOneCostsOnlyItsQueue) {
  RSMS_VERIFIES("LLR-VIEW-008", "LLR-VIEW-009", "LLR-VIEW-010");
  auto view = rsms::test::start_view({"--duration", "40", "--client-queue", "4"});
  ASSERT_NE(view.port, 0);
  WebSocketClient a(view.port, "/ws");
  WebSocketClient b(view.port, "/ws");
  // A browser that never reads: its kernel receive buffer is kept small and it is never read from.
  WebSocketClient stalled(view.port, "/ws", 4096);
  const std::string run_json = "/tmp/rsms-view-run-" + rsms::test::view_test_partition() + ".json";
  auto run = rsms::test::start_run({"--duration", "10", "--json", run_json});

  std::map<std::string, long> points_by_status;
  long represented = 0, bad_values = 0, b_messages = 0;
  std::int64_t last_seq = -1, seq_gaps = 0;
  bool run_finished = false;
  nlohmann::json last;
  const auto end = std::chrono::steady_clock::now() + 35s;
  while (std::chrono::steady_clock::now() < end) {
    last = next_message(a);
    ASSERT_FALSE(last.is_null()) << "client A stopped receiving";
    if (b.read(5000ms)) ++b_messages;  // B keeps up as well: one message for each of A's
    const std::int64_t seq = last.at("seq").get<std::int64_t>();
    if (last.at("type") == "update" && last_seq >= 0 && seq != last_seq + 1) ++seq_gaps;
    last_seq = seq;
    for (const auto& p : last.at("points")) {
      const std::string status = p.at("status");
      ++points_by_status[status];
      represented += p.at("n").get<long>();
      const bool usable = status == "VALID" || status == "RECOVERED" || status == "DEGRADED";
      // Usable samples carry their angles; INVALID and MISSING are gaps, never values.
      if (usable != p.at("flap").is_number() || usable != p.at("lag").is_number()) ++bad_values;
    }
    if (!run_finished && run->output_so_far().find("counters add up") != std::string::npos) run_finished = true;
    const auto state = last.at("bus").at("state");
    if (run_finished && state != "live" && state != "waiting") break;
  }
  const auto run_result = run->wait(20);
  ASSERT_EQ(run_result.exit_code, 0) << run_result.output;
  const nlohmann::json summary = rsms::test::read_json_file(run_json);
  std::remove(run_json.c_str());
  const long triggers = summary.at("triggers").get<long>();

  // Samples arrived, each with its status; the view counted (nearly) every sample the run published, and the
  // points A received stand for exactly the samples the view counted (decimation loses none from the count).
  EXPECT_GT(points_by_status["VALID"], 150);
  EXPECT_EQ(bad_values, 0);
  const long counted = last.at("counts").at("total").get<long>();
  EXPECT_GE(counted, triggers * 9 / 10) << last.dump();
  EXPECT_EQ(represented, counted);
  for (const auto& [status, n] : points_by_status) {
    EXPECT_TRUE(std::set<std::string>({"VALID", "RECOVERED", "DEGRADED", "INVALID", "MISSING"}).count(status))
        << status;
  }
  // The stalled browser did not stop the others: A saw every update in order, B as many, and the server counted
  // the stalled one's drops (in the data every browser receives), and only its drops.
  EXPECT_EQ(seq_gaps, 0);
  EXPECT_GT(b_messages, 100);
  const auto& clients = last.at("server").at("clients");
  ASSERT_EQ(clients.size(), 3u) << last.dump();
  int with_drops = 0;
  for (const auto& c : clients) {
    if (c.at("dropped").get<long>() > 0) ++with_drops;
    EXPECT_LE(c.at("queued").get<long>(), 4);
  }
  EXPECT_EQ(with_drops, 1) << clients.dump();
  EXPECT_GT(last.at("server").at("messages_dropped").get<long>(), 0);
  // The publisher stopped: the pushed data say so, as the banner shows it.
  EXPECT_EQ(last.at("bus").at("state"), "publisher_gone") << last.at("bus").dump();
  EXPECT_EQ(last.at("bus").at("banner").get<std::string>().rfind("PUBLISHER GONE", 0), 0u);
  // The session and health of the run reached the panels.
  EXPECT_EQ(last.at("session").at("name"), "rsms-run");
  EXPECT_EQ(last.at("session").at("triggers_per_rev"), 7);
  EXPECT_FALSE(last.at("health").empty());
  EXPECT_NEAR(last.at("blades")[0].at("rpm").get<double>(), 293.0, 3.0);
  EXPECT_NEAR(last.at("blades")[0].at("trigger_rate_hz").get<double>(), 293.0 / 60 * 7, 1.5);

  const auto ended = view.stop();
  EXPECT_EQ(ended.exit_code, 0) << ended.output;
  EXPECT_NE(ended.output.find("messages dropped for slow browsers"), std::string::npos) << ended.output;
}

TEST(ViewProcess, CommandLineIsLoopbackByDefaultAndRefusesBadValues) {
  RSMS_VERIFIES("LLR-VIEW-011");
  const auto help = rsms::test::run_process(RSMS_CLI_PATH, {"view", "--help"});
  EXPECT_EQ(help.exit_code, 0);
  for (const std::string option : {"--port N (=8080)", "--bind ADDR (=127.0.0.1)", "--domain N", "--partition P",
                                   "--secure DIR", "--client-queue N", "--duration S"}) {
    EXPECT_NE(help.output.find(option), std::string::npos) << option << "\n" << help.output;
  }
  const auto port = rsms::test::run_process(RSMS_CLI_PATH, {"view", "--port", "70000"});
  EXPECT_EQ(port.exit_code, 2) << port.output;
  EXPECT_NE(port.output.find("--port must be 0..65535 (got 70000)"), std::string::npos) << port.output;
  const auto bind = rsms::test::run_process(RSMS_CLI_PATH, {"view", "--port", "0", "--bind", "telemetry"});
  EXPECT_EQ(bind.exit_code, 1) << bind.output;
  EXPECT_NE(bind.output.find("--bind telemetry is not an IP address"), std::string::npos) << bind.output;
  // A port that is taken is named; without a publisher the run ends with exit 1 and says why in its summary.
  const std::string summary = "/tmp/rsms-view-cli-" + rsms::test::view_test_partition() + ".json";
  auto first = rsms::test::start_view({"--duration", "5", "--json", summary});
  ASSERT_NE(first.port, 0);
  const auto taken = rsms::test::run_process(
      RSMS_CLI_PATH, {"view", "--port", std::to_string(first.port), "--domain", rsms::test::view_test_domain()});
  EXPECT_EQ(taken.exit_code, 1) << taken.output;
  EXPECT_NE(taken.output.find("cannot listen on 127.0.0.1:" + std::to_string(first.port)), std::string::npos)
      << taken.output;
  const auto ended = first.process->wait(15);
  EXPECT_EQ(ended.exit_code, 1) << ended.output;
  const auto j = rsms::test::read_json_file(summary);
  EXPECT_EQ(j.at("samples_seen"), 0);
  EXPECT_EQ(j.at("bus_state"), "no_publisher");
  std::remove(summary.c_str());
}

TEST(ViewProcess, AReplayedRecordingDrivesTheView) {
  RSMS_VERIFIES("LLR-VIEW-013");
  // A recording of a short run, made on this test's domain and partition.
  const std::string stem = "/tmp/rsms-view-replay-" + rsms::test::view_test_partition();
  const std::string recording = stem + ".sqlite", replay_json = stem + ".json";
  std::remove(recording.c_str());
  rsms::test::ChildProcess record(RSMS_CLI_PATH,
                                  {"record", "--out", recording, "--duration", "9", "--quiet", "--domain",
                                   rsms::test::view_test_domain(), "--partition", rsms::test::view_test_partition()});
  ASSERT_TRUE(record.wait_for_output("rsms record: recording domain", 10)) << record.output_so_far();
  const auto run = rsms::test::start_run({"--duration", "5"});
  ASSERT_EQ(run->wait(30).exit_code, 0);
  ASSERT_EQ(record.wait(20).exit_code, 0);

  // The recording replayed on the same domain and partition, into a running view.
  auto view = rsms::test::start_view({"--duration", "40"});
  ASSERT_NE(view.port, 0);
  WebSocketClient client(view.port, "/ws");
  // The view reads four of the five topics; a reader of the fifth lets --wait-for-readers 1 hold for every topic,
  // so that the replay starts once the view's readers are matched and none of its samples is lost before.
  rsms::test::ChildProcess centroids(
      RSMS_CLI_PATH, {"topic", "echo", "StereoCentroids", "--duration", "30", "--domain",
                      rsms::test::view_test_domain(), "--partition", rsms::test::view_test_partition()});
  rsms::test::ChildProcess replay(
      RSMS_CLI_PATH, {"replay", recording, "--wait-for-readers", "1", "--json", replay_json, "--quiet", "--domain",
                      rsms::test::view_test_domain(), "--partition", rsms::test::view_test_partition()});
  long represented = 0, harmonics = 0;
  nlohmann::json last;
  bool replay_done = false;
  const auto end = std::chrono::steady_clock::now() + 30s;
  while (std::chrono::steady_clock::now() < end) {
    last = next_message(client);
    ASSERT_FALSE(last.is_null());
    for (const auto& p : last.at("points")) represented += p.at("n").get<long>();
    harmonics += static_cast<long>(last.at("harmonics").size());
    if (!replay_done && replay.output_so_far().find("rsms replay: " + recording) != std::string::npos) {
      replay_done = true;  // its summary line: every sample published
    }
    if (replay_done && last.at("bus").at("state") == "publisher_gone") break;
  }
  const auto replayed = replay.wait(20);
  ASSERT_EQ(replayed.exit_code, 0) << replayed.output;
  const auto j = rsms::test::read_json_file(replay_json);
  const long published = j.at("published").at("BladeState").get<long>();
  EXPECT_GT(published, 100);  // 5 s at 34 Hz
  // Every replayed BladeState reached the page's points, with the session and the harmonics of the recording.
  EXPECT_EQ(represented, published) << last.dump();
  EXPECT_EQ(last.at("counts").at("total").get<long>(), published);
  EXPECT_EQ(harmonics, j.at("published").at("RotorHarmonics").get<long>());
  EXPECT_EQ(last.at("session").at("name"), "rsms-run");
  EXPECT_EQ(last.at("bus").at("state"), "publisher_gone");
  centroids.signal(SIGINT);
  centroids.wait(10);
  for (const std::string& f : {recording, recording + "-shm", recording + "-wal", replay_json}) std::remove(f.c_str());
}
