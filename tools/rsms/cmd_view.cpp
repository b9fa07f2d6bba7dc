// rsms view: the live view. A ground process that subscribes BladeState, RotorHarmonics, HealthStatus and
// SessionConfiguration like any other reader and serves a page (strip charts, revolutions overlaid against
// azimuth, harmonics and tip-path-plane trends, health, session) over HTTP with live updates over a WebSocket,
// to several browsers at once (tools/view/docs/README.md). Loopback by default; --bind serves a network.
#include <chrono>
#include <fstream>
#include <iostream>
#include <optional>

#include "platform/dds/participant.hpp"
#include "platform/runtime/runtime.hpp"
#include "tools/json/json.hpp"
#include "tools/rsms/command_line.hpp"
#include "tools/rsms/dds_options.hpp"
#include "tools/view/view_service.hpp"
#include "tools/view/web_server.hpp"

namespace po = boost::program_options;

namespace rsms::cli {

int run_view(const std::vector<std::string>& args) {
  po::options_description options("Options");
  options.add_options()("port", po::value<int>()->default_value(8080)->value_name("N"),
                        "the HTTP port (0: any free port, printed)")(
      "bind", po::value<std::string>()->default_value("127.0.0.1")->value_name("ADDR"),
      "the address to serve on: loopback by default; the telemetry network's address (or 0.0.0.0) to serve it")(
      "duration", po::value<double>()->default_value(0.0)->value_name("S"), "stop after S seconds (0: until Ctrl-C)")(
      "client-queue", po::value<std::size_t>()->default_value(64)->value_name("N"),
      "updates that may wait per browser; a slower browser loses the oldest (counted)")(
      "web-dir", po::value<std::string>()->value_name("DIR"),
      "serve index.html, view.js and view.css from DIR instead of the copy built in (page development)");
  add_json_option(options, "write the summary (samples seen, updates pushed, messages dropped, bus state) to FILE");
  add_dds_options(options, "pai");  // the PAI's grants: subscribe the four topics the view shows, publish nothing
  const auto parsed = parse_options(
      "view",
      "The live view for flight-test engineers: a page with each blade's lag, flap and pitch against time (the\n"
      "last N s, RECOVERED/DEGRADED marked, INVALID/MISSING as gaps), the last revolutions against azimuth, the\n"
      "harmonics and tip-path-plane tilt per revolution, health (level, reason, time of change), the session and\n"
      "a banner when no publisher is there or the data stop. Open the URL it prints; several browsers at once.\n"
      "Subscribes BladeState, RotorHarmonics, HealthStatus, SessionConfiguration on the DDS domain (`rsms run`,\n"
      "`rsms replay FILE` or the flight executable publish them). Updates are pushed every 100 ms, decimated per\n"
      "20 ms bucket and blade (min/max, gaps kept); the charting library is Debian's libjs-dygraphs, served by\n"
      "this process: nothing is fetched from the internet. Exit 0 when samples were received, 1 when none arrived.",
      options, args);
  if (parsed.exit_now) return *parsed.exit_now;
  const auto& vm = parsed.values;
  const int port = vm["port"].as<int>();
  if (port < 0 || port > 65535) throw UsageError{"--port must be 0..65535 (got " + std::to_string(port) + ")"};
  const double duration_s = vm["duration"].as<double>();
  if (!(duration_s >= 0)) throw UsageError{"--duration must be >= 0 (got " + std::to_string(duration_s) + ")"};
  view::WebServerOptions web;
  web.bind_address = vm["bind"].as<std::string>();
  web.port = static_cast<std::uint16_t>(port);
  web.client_queue = vm["client-queue"].as<std::size_t>();
  if (web.client_queue < 1) throw UsageError{"--client-queue must be at least 1 (got 0)"};
  if (vm.count("web-dir") != 0) {
    web.web_dir = vm["web-dir"].as<std::string>();
    require_readable_file("--web-dir", web.web_dir + "/index.html");
  }

  platform::Runtime runtime(2);  // the view's strand and the browsers' strands share two threads
  const dds::ParticipantOptions dds_options = dds_participant_options(vm, "rsms-view");
  dds::DdsParticipant participant(dds_options);
  view::WebServer server(runtime.context(), web);  // WebServerError names the address and port
  view::ViewService service(runtime, participant, server);
  service.start();

  const bool v6 = web.bind_address.find(':') != std::string::npos;
  std::cout << "rsms view: serving http://" << (v6 ? "[" + web.bind_address + "]" : web.bind_address) << ":"
            << server.port() << "/ (DDS domain " << dds_options.domain_id << security_note(dds_options)
            << (dds_options.partition.empty() ? std::string() : ", partition '" + dds_options.partition + "'") << ")";
  if (duration_s > 0) {
    std::cout << " for " << duration_s << " s" << std::endl;
  } else {
    std::cout << " (Ctrl-C to stop)" << std::endl;
  }
  runtime.on_termination_signal([&](int) { runtime.stop(); });
  using Duration = std::chrono::steady_clock::duration;
  runtime.run(duration_s > 0 ? std::optional<Duration>(
                                   std::chrono::duration_cast<Duration>(std::chrono::duration<double>(duration_s)))
                             : std::nullopt);
  server.stop();
  const view::ViewSummary s = service.summary();
  std::cout << "rsms view: " << s.samples_seen << " samples, " << s.updates_pushed << " updates pushed, "
            << s.messages_dropped << " messages dropped for slow browsers, bus " << view::to_string(s.bus_state)
            << std::endl;
  if (vm.count("json") != 0) {
    const std::string path = vm["json"].as<std::string>();
    std::ofstream out(path);
    out << json::to_text(json::Json{{"samples_seen", s.samples_seen},
                                    {"updates_pushed", s.updates_pushed},
                                    {"messages_dropped", s.messages_dropped},
                                    {"bus_state", view::to_string(s.bus_state)}},
                         2)
        << "\n";
    if (!out) {
      std::cerr << "rsms view: cannot write " << path << "\n";
      return kExitFailure;
    }
  }
  return s.samples_seen > 0 ? kExitOk : kExitFailure;
}

}  // namespace rsms::cli
