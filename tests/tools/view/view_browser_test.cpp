// The live view's page in a real browser: Debian's chromium, headless, driven over the DevTools protocol (a Beast
// WebSocket on loopback) against `rsms view` while `rsms run` publishes, then after it stopped. The page's own
// state (window.rsmsView) is read back, console errors and exceptions are collected, and a screenshot of each
// view is written to the build tree (RSMS_VIEW_SCREENSHOT_DIR).
#include <gtest/gtest.h>

#include <boost/beast/core/detail/base64.hpp>
#include <nlohmann/json.hpp>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <regex>
#include <thread>

#include "tests/support/json_files.hpp"
#include "tests/support/requirement_tag.hpp"
#include "tests/support/subprocess.hpp"
#include "tests/tools/view/beast_client.hpp"
#include "tests/tools/view/view_launch.hpp"

namespace {

using namespace std::chrono_literals;
using nlohmann::json;

// One page of a headless chromium, over the DevTools protocol: calls by id, events collected as they pass.
class DevTools {
 public:
  DevTools(std::uint16_t port, const std::string& path) : ws_(port, path) {}

  // Calls `method` (on the attached page when there is one) and returns its result; events seen meanwhile are kept.
  json call(const std::string& method, json params = json::object()) {
    const int id = next_id_++;
    json request{{"id", id}, {"method", method}, {"params", std::move(params)}};
    if (!session_.empty()) request["sessionId"] = session_;
    ws_.write(request.dump());
    while (true) {
      const auto text = ws_.read(15000ms);
      if (!text) {
        ADD_FAILURE() << "no DevTools reply to " << method;
        return nullptr;
      }
      json m = json::parse(*text);
      if (m.contains("id") && m.at("id") == id) {
        if (m.contains("error")) ADD_FAILURE() << method << ": " << m.at("error").dump();
        return m.value("result", json::object());
      }
      if (m.contains("method")) note(m);
    }
  }
  void attach(const std::string& session) { session_ = session; }
  // The page's expression, evaluated, as JSON (the expression returns JSON.stringify(...)).
  json evaluate(const std::string& expression) {
    const json r = call("Runtime.evaluate", {{"expression", expression}, {"returnByValue", true}});
    if (r.is_null() || !r.contains("result") || !r.at("result").contains("value")) return nullptr;
    return json::parse(r.at("result").at("value").get<std::string>());
  }
  const std::vector<std::string>& errors() const { return errors_; }

 private:
  void note(const json& m) {
    const std::string method = m.at("method");
    const json& p = m.at("params");
    if (method == "Runtime.consoleAPICalled" && (p.at("type") == "error" || p.at("type") == "assert")) {
      errors_.push_back("console." + p.at("type").get<std::string>() + ": " + p.at("args").dump());
    } else if (method == "Runtime.exceptionThrown") {
      errors_.push_back("exception: " + p.at("exceptionDetails").dump());
    } else if (method == "Log.entryAdded" && p.at("entry").at("level") == "error") {
      errors_.push_back("log: " + p.at("entry").dump());
    }
  }

  rsms::test::WebSocketClient ws_;
  int next_id_ = 1;
  std::string session_;
  std::vector<std::string> errors_;
};

void screenshot(DevTools& devtools, const std::string& name) {
  const json shot = devtools.call("Page.captureScreenshot", {{"format", "png"}});
  ASSERT_TRUE(shot.contains("data"));
  const std::string data = shot.at("data");
  std::string png(boost::beast::detail::base64::decoded_size(data.size()), '\0');
  png.resize(boost::beast::detail::base64::decode(png.data(), data.data(), data.size()).first);
  std::filesystem::create_directories(RSMS_VIEW_SCREENSHOT_DIR);
  const std::string path = std::string(RSMS_VIEW_SCREENSHOT_DIR) + "/" + name;
  std::ofstream(path, std::ios::binary) << png;
  EXPECT_EQ(png.substr(1, 3), "PNG") << path;
  EXPECT_GT(png.size(), 20000u) << path;  // a drawn page, not an empty one
  std::cout << "screenshot: " << path << " (" << png.size() << " bytes)" << std::endl;
}

constexpr const char* kState =
    "JSON.stringify({connected: rsmsView.connected, updates: rsmsView.updates, points: rsmsView.pointsReceived,"
    " byStatus: rsmsView.pointsByStatus, harmonics: rsmsView.harmonicsReceived, redraws: rsmsView.redraws,"
    " banner: rsmsView.banner, bus: rsmsView.bus ? rsmsView.bus.state : null, errors: rsmsView.errors,"
    " session: rsmsView.session ? rsmsView.session.name : null, health: rsmsView.health.length,"
    " strip: document.querySelectorAll('.blade .strip canvas').length,"
    " azimuth: document.querySelectorAll('.blade .azimuth canvas').length,"
    " trend: document.querySelectorAll('.blade .harmonics canvas').length,"
    " bannerShown: !document.getElementById('banner').hidden,"
    " healthRows: document.querySelectorAll('#health tbody tr').length})";

}  // namespace

TEST(ViewBrowser, ThePageDrawsLiveDataWithoutErrorsAndShowsTheBannerWhenThePublisherStops) {
  RSMS_VERIFIES("LLR-VIEW-012");
  ASSERT_TRUE(std::filesystem::exists(RSMS_CHROMIUM)) << RSMS_CHROMIUM << " is not installed (scripts/setup.sh)";
  auto view = rsms::test::start_view({"--duration", "90"});
  ASSERT_NE(view.port, 0);
  // Cameras that drop 5 % of their frames: DEGRADED samples (one camera) and the odd MISSING one (both), so that
  // the page has marks and gaps to draw.
  const std::string config = "/tmp/rsms-view-browser-" + rsms::test::view_test_partition() + ".yaml";
  std::ofstream(config) << "%YAML:1.0\n---\ndrop_rate: 0.05\n";
  auto run = rsms::test::start_run({"--duration", "14", "--config", config});
  const std::string profile = "/tmp/rsms-view-chromium-" + rsms::test::view_test_partition();
  // Loopback only: the DevTools endpoint is on 127.0.0.1, the page is rsms view's on 127.0.0.1.
  rsms::test::ChildProcess chromium(RSMS_CHROMIUM, {"--headless", "--no-sandbox", "--disable-gpu", "--no-first-run",
                                                    "--remote-debugging-address=127.0.0.1", "--remote-debugging-port=0",
                                                    "--user-data-dir=" + profile, "about:blank"});
  ASSERT_TRUE(chromium.wait_for_output("DevTools listening on ws://", 30)) << chromium.output_so_far();
  std::smatch m;
  const std::string out = chromium.output_so_far();
  ASSERT_TRUE(std::regex_search(out, m, std::regex("ws://127\\.0\\.0\\.1:([0-9]+)(/devtools/browser/[-0-9a-f]+)")))
      << out;
  DevTools devtools(static_cast<std::uint16_t>(std::stoi(m[1])), m[2]);
  const json target = devtools.call("Target.createTarget", {{"url", "about:blank"}});
  const json attached =
      devtools.call("Target.attachToTarget", {{"targetId", target.at("targetId")}, {"flatten", true}});
  devtools.attach(attached.at("sessionId"));
  devtools.call("Runtime.enable");
  devtools.call("Log.enable");
  devtools.call("Page.enable");
  devtools.call("Emulation.setDeviceMetricsOverride",
                {{"width", 1400}, {"height", 1250}, {"deviceScaleFactor", 1}, {"mobile", false}});
  devtools.call("Page.navigate", {{"url", "http://127.0.0.1:" + std::to_string(view.port) + "/"}});

  // Live: points, harmonics, health and the three charts of the blade, with no banner.
  json state;
  const auto live_by = std::chrono::steady_clock::now() + 30s;
  while (std::chrono::steady_clock::now() < live_by) {
    std::this_thread::sleep_for(500ms);
    state = devtools.evaluate(kState);
    if (!state.is_null() && state.at("points").get<int>() > 140 && state.at("harmonics").get<int>() >= 5 &&
        state.at("strip").get<int>() > 0 && state.at("azimuth").get<int>() > 0 && state.at("trend").get<int>() > 0) {
      break;
    }
  }
  ASSERT_FALSE(state.is_null());
  EXPECT_TRUE(state.at("connected").get<bool>()) << state.dump();
  EXPECT_GT(state.at("points").get<int>(), 140) << state.dump();
  EXPECT_GT(state.at("byStatus").at("VALID").get<int>(), 100) << state.dump();   // a few may be MISSING or DEGRADED
  EXPECT_GT(state.at("byStatus").at("DEGRADED").get<int>(), 0) << state.dump();  // marked on the strip chart
  EXPECT_GE(state.at("harmonics").get<int>(), 5) << state.dump();
  EXPECT_GT(state.at("strip").get<int>(), 0) << state.dump();
  EXPECT_GT(state.at("azimuth").get<int>(), 0) << state.dump();
  EXPECT_GT(state.at("trend").get<int>(), 0) << state.dump();
  EXPECT_EQ(state.at("session"), "rsms-run") << state.dump();
  EXPECT_GT(state.at("healthRows").get<int>(), 0) << state.dump();
  EXPECT_EQ(state.at("bus"), "live") << state.dump();
  EXPECT_FALSE(state.at("bannerShown").get<bool>()) << state.dump();
  screenshot(devtools, "view-live.png");
  // The page's own measure of the delay from the view's reception of a sample to its point on the page (printed
  // for the record: a figure of this machine, not a bound; the budget is measured, not asserted here).
  const json latency = devtools.evaluate("JSON.stringify(rsmsView.latencySummary())");
  ASSERT_FALSE(latency.is_null());
  EXPECT_GT(latency.at("drawn").at("n").get<int>(), 100) << latency.dump();
  std::cout << "delay reception -> page (ms): " << latency.dump() << std::endl;

  // The publisher stops: the banner says so.
  const auto run_result = run->wait(30);
  EXPECT_EQ(run_result.exit_code, 0) << run_result.output;
  const auto banner_by = std::chrono::steady_clock::now() + 15s;
  while (std::chrono::steady_clock::now() < banner_by) {
    std::this_thread::sleep_for(500ms);
    state = devtools.evaluate(kState);
    if (!state.is_null() && state.at("bus") == "publisher_gone" && state.at("bannerShown").get<bool>()) break;
  }
  ASSERT_FALSE(state.is_null());
  EXPECT_EQ(state.at("bus"), "publisher_gone") << state.dump();
  EXPECT_TRUE(state.at("bannerShown").get<bool>()) << state.dump();
  EXPECT_EQ(state.at("banner").get<std::string>().rfind("PUBLISHER GONE", 0), 0u) << state.dump();
  screenshot(devtools, "view-publisher-gone.png");

  // No console error, no exception, none caught by the page itself.
  EXPECT_TRUE(devtools.errors().empty()) << ::testing::PrintToString(devtools.errors());
  EXPECT_TRUE(state.at("errors").empty()) << state.dump();
  devtools.attach("");
  devtools.call("Browser.close");
  chromium.wait(20);
  std::filesystem::remove_all(profile);
  std::filesystem::remove(config);
}
