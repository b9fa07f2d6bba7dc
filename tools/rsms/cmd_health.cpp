// rsms health: the health component in its own process. It takes StereoCentroids and BladeState from the bus
// (reader callbacks post to its strand), judges acquisition and estimation once per window with the window
// assessment, runs the watchdogs (its own ping, the per-camera frame watchdogs and the trigger watchdog fed by
// the records, the bus's deadline and lost-sample reports) and publishes HealthStatus per component and unit
// (TRANSIENT_LOCAL): on change and once per window. Its camera and trigger units follow the acquisition's own
// report (acquisition-self, from `rsms acquisition --publish`) while it is heard and records come. It prints a
// line per window with every unit's state, and the health log's events (a repeated event counted, not
// re-logged). It can stroke an external watchdog.
#include <boost/asio/steady_timer.hpp>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "health/external_watchdog.hpp"
#include "health/health_component.hpp"
#include "health/health_config.hpp"
#include "platform/dds/wire_names.hpp"
#include "platform/runtime/runtime.hpp"
#include "tools/json/json.hpp"
#include "tools/rsms/command_line.hpp"
#include "tools/rsms/dds_options.hpp"
#include "tools/rsms/realtime_option.hpp"

namespace po = boost::program_options;

namespace rsms::cli {

namespace {

std::uint64_t counter(const rsms::HealthStatus& h, const std::string& name) {
  for (const auto& c : h.counters()) {
    if (c.name() == name) return c.value();
  }
  return 0;
}

// Per component: how many HealthStatus were published, and in which state.
struct StateCounts {
  std::uint64_t published = 0, ok = 0, degraded = 0, failed = 0, stale = 0;
  void add(rsms::health_state::HealthState s) {
    ++published;
    switch (s) {
      case rsms::health_state::OK:
        ++ok;
        break;
      case rsms::health_state::DEGRADED:
        ++degraded;
        break;
      case rsms::health_state::FAILED:
        ++failed;
        break;
      case rsms::health_state::STALE:
        ++stale;
        break;
    }
  }
  json::Json as_json() const {
    return json::Json{
        {"published", published}, {"ok", ok}, {"degraded", degraded}, {"failed", failed}, {"stale", stale}};
  }
};

struct HealthOptions {
  health::HealthConfig config;
  double duration_s = 0.0;        // 0: until a signal
  std::string json_path;          // empty: no JSON summary
  std::string external_watchdog;  // empty: none
  bool quiet = false;
  bool print_config = false;    // print the configuration's table and exit
  dds::ParticipantOptions dds;  // not with print_config
};

// What the run saw besides the component's own counts: HealthStatus by state, bus changes, events.
struct HealthSeen {
  StateCounts acquisition_states, estimation_states;
  std::map<std::string, StateCounts> unit_states;  // "acquisition/camera-L", "health", ...
  std::vector<std::string> bus_changes, events;
};

std::optional<HealthOptions> parse(const std::vector<std::string>& args, int& exit_now) {
  po::options_description options("Options");
  options.add_options()("window", po::value<double>()->value_name("S"),
                        "assessment window, seconds (0.1..60; default: the configuration's window_s)")(
      "config", po::value<std::string>()->value_name("FILE"),
      "health configuration (YAML; every key, unit, default and bound: --print-config); an unknown key or a\n"
      "value out of bounds refuses the start")(
      "print-config", "print every configuration key with its unit, value, default, bounds and meaning; exit")(
      "duration", po::value<double>()->default_value(0.0)->value_name("S"),
      "stop after S seconds (0: run until Ctrl-C)")(
      "external-watchdog", po::value<std::string>()->value_name("PATH"),
      "stroke the external watchdog at PATH (a watchdog device, a file or a fifo with a reader): one byte every\n"
      "external_watchdog_period_s while every ping is answered within its fatal threshold");
  add_json_option(options, "write the summary (records seen, HealthStatus by state) to FILE");
  add_quiet_option(options, "no line per window (the summary and the events only)");
  add_dds_options(options, "health");
  add_realtime_option(options);
  static constexpr RenamedOption kRenamed[] = {{"summary-json", "json"}};
  const auto parsed = parse_options(
      "health",
      "The health component in its own process: subscribes to StereoCentroids (acquisition) and BladeState\n"
      "(estimation) and, once per window, judges each with the window assessment: OK, DEGRADED when more than\n"
      "loss_degraded_fraction (1 %) of the window's records are MISSING (acquisition) or INVALID (estimation),\n"
      "FAILED above loss_failed_fraction (50 %), with hysteresis, STALE when none arrived; a BladeState writer that\n"
      "loses liveliness is reported at once. Per camera (camera-L, camera-R) and for the trigger: a frame watchdog\n"
      "(frame_timeout_s), a trigger watchdog (trigger_timeout_s) and rate monitors over a sliding window, or, while\n"
      "heard, the acquisition's own report of them (acquisition-self: the faster signal, from its counters); the\n"
      "bus's deadline-missed and lost-sample reports on both topics, the writer named; its own loop pinged.\n"
      "Publishes HealthStatus per component and unit (TRANSIENT_LOCAL) on change and once per window, and prints a\n"
      "line per window, the events and a summary. SIGINT/SIGTERM stop it cleanly (exit 0).",
      options, args, {}, kRenamed);
  if (parsed.exit_now) {
    exit_now = *parsed.exit_now;
    return std::nullopt;
  }
  const auto& vm = parsed.values;
  HealthOptions o;
  o.duration_s = vm["duration"].as<double>();
  if (o.duration_s < 0) throw UsageError{"--duration must be >= 0"};
  if (vm.count("config") != 0) {
    const std::string path = vm["config"].as<std::string>();
    require_readable_file("--config", path);
    o.config = health::load_health_config(path);
  }
  if (vm.count("window") != 0) {
    const double window = vm["window"].as<double>();
    if (!(window >= 0.1 && window <= 60.0)) throw UsageError{"--window must be in [0.1, 60] s"};
    o.config.set("window_s", window, "--window");
  }
  health::check_ordered(o.config, vm.count("config") != 0 ? vm["config"].as<std::string>() : "the defaults");
  o.print_config = vm.count("print-config") != 0;
  if (o.print_config) return o;
  o.quiet = given(vm, "quiet");
  if (vm.count("json") != 0) o.json_path = vm["json"].as<std::string>();
  if (vm.count("external-watchdog") != 0) o.external_watchdog = vm["external-watchdog"].as<std::string>();
  apply_realtime_option(vm);  // the process's scheduling, before run() makes any participant or thread
  o.dds = dds_participant_options(vm, "rsms-health");
  return o;
}

// The summary line and the JSON summary; exit 1 only when the JSON cannot be written.
int report(const HealthOptions& o, const health::HealthComponent& component, const HealthSeen& seen) {
  const auto& a = component.acquisition();
  const auto& e = component.estimation();
  std::cout << "rsms health: " << component.windows() << " windows, " << component.published()
            << " HealthStatus published; acquisition " << a.records << " records (paired " << a.paired << ", missing "
            << a.missing << "), estimation " << e.records << " samples (valid " << e.valid << ", recovered "
            << e.recovered << ", degraded " << e.degraded << ", invalid " << e.invalid << ", missing " << e.missing
            << ")\n";
  if (!o.json_path.empty()) {
    const std::string& path = o.json_path;
    json::Json units = json::Json::object();
    for (const auto& [source, states] : seen.unit_states) units[source] = states.as_json();
    const json::Json summary{
        {"windows", component.windows()},
        {"health_published", component.published()},
        {"acquisition", json::Json{{"records", a.records},
                                   {"paired", a.paired},
                                   {"missing", a.missing},
                                   {"states", seen.acquisition_states.as_json()}}},
        {"estimation", json::Json{{"records", e.records},
                                  {"valid", e.valid},
                                  {"recovered", e.recovered},
                                  {"degraded", e.degraded},
                                  {"invalid", e.invalid},
                                  {"missing", e.missing},
                                  {"states", seen.estimation_states.as_json()}}},
        {"blade_state_writers", json::Json{{"alive", component.blade_state_writers().alive_count()},
                                           {"expected", component.blade_state_writers().expected_count()},
                                           {"losses", component.blade_state_writers().losses()},
                                           {"changes", seen.bus_changes}}},
        {"units", std::move(units)},
        {"bus", json::Json{{"blade_state_deadlines_missed", component.blade_state_bus().deadlines_missed()},
                           {"blade_state_samples_lost", component.blade_state_bus().samples_lost()},
                           {"centroids_deadlines_missed", component.centroids_bus().deadlines_missed()},
                           {"centroids_samples_lost", component.centroids_bus().samples_lost()}}},
        {"external_watchdog_strokes", component.strokes()},
        {"events", seen.events}};
    std::ofstream out(path);
    out << json::to_text(summary, 1) << "\n";
    if (!out) {
      std::cerr << "rsms health: cannot write " << path << "\n";
      return kExitFailure;
    }
  }
  return kExitOk;
}

// Runs the health component on the bus until the duration or a signal, then reports.
int run(const HealthOptions& o) {
  const double window_s = o.config.get("window_s");
  const double duration_s = o.duration_s;
  platform::Runtime runtime(1);
  dds::DdsParticipant participant(o.dds);

  const health::HealthComponentOptions health_options = o.config.component_options();
  HealthSeen seen;
  std::map<std::string, rsms::HealthStatus> latest;
  const auto started = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    char head[32];
    std::snprintf(head, sizeof head, "t = %6.1f s  ",
                  std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count());
    return std::string(head);
  };
  auto with_reason = [](const rsms::HealthStatus& h) {
    const std::string reason = h.reason().to_string();
    return reason.empty() ? std::string() : " (" + reason + ")";
  };
  health::HealthComponent* running = nullptr;
  std::uint64_t printed_windows = 0;
  // One line per window, when the window's last HealthStatus (the trigger unit's) has been published: the
  // components with their counts, then every unit's state. Changes between windows come as events.
  auto on_status = [&](const rsms::HealthStatus& h) {  // on the health strand
    const std::string source =
        h.component_name().to_string() + (h.unit_name().to_string().empty() ? "" : "/" + h.unit_name().to_string());
    latest[source] = h;
    if (h.unit_name().to_string().empty() && h.component_name() == "acquisition") {
      seen.acquisition_states.add(h.state());
    }
    if (h.unit_name().to_string().empty() && h.component_name() == "estimation") {
      seen.estimation_states.add(h.state());
    }
    if (source != "acquisition" && source != "estimation") seen.unit_states[source].add(h.state());
    if (running == nullptr || running->windows() == printed_windows || source != "acquisition/trigger") return;
    printed_windows = running->windows();
    if (o.quiet) return;
    const rsms::HealthStatus& a = latest["acquisition"];
    const rsms::HealthStatus& e = latest["estimation"];
    char part[400];
    std::snprintf(part, sizeof part,
                  "acquisition %-8s %3llu records (missing %llu total)%s | estimation %-8s %3llu samples (invalid "
                  "%llu total)%s",
                  dds::to_string(a.state()), static_cast<unsigned long long>(counter(a, "window_records")),
                  static_cast<unsigned long long>(a.missing()), with_reason(a).c_str(), dds::to_string(e.state()),
                  static_cast<unsigned long long>(counter(e, "window_records")),
                  static_cast<unsigned long long>(e.invalid()), with_reason(e).c_str());
    std::string units;
    for (const char* u : {"acquisition/camera-L", "acquisition/camera-R", "acquisition/trigger", "health"}) {
      const auto found = latest.find(u);
      if (found == latest.end()) continue;
      units += std::string(units.empty() ? "" : ", ") + (std::string(u).substr(std::string(u).find('/') + 1)) + " " +
               dds::to_string(found->second.state()) +
               (counter(found->second, "from_acquisition") == 1 ? " (acquisition)" : "");
    }
    std::cout << elapsed() << part << "\n" << std::string(13, ' ') << units << "\n" << std::flush;
  };
  auto on_bus_change = [&](const std::string& change) {  // on the health strand
    seen.bus_changes.push_back(elapsed() + change);
    std::cout << elapsed() << "bus: " << change << "\n" << std::flush;  // printed even when --quiet: an event
  };
  auto on_event = [&](const std::string& line) {  // on the health strand; printed even when --quiet
    if (seen.events.size() < 1000) seen.events.push_back(elapsed() + line);
    std::cout << elapsed() << "health: " << line << "\n" << std::flush;
  };
  health::HealthComponent component(runtime.make_strand(), participant, health_options, on_status);
  running = &component;
  component.subscribe(participant, on_bus_change);
  component.set_event_log(on_event);
  if (!o.external_watchdog.empty()) {
    component.set_external_watchdog(std::make_unique<health::DeviceWatchdog>(o.external_watchdog));
  }
  std::cout << "rsms health: on DDS domain " << o.dds.domain_id << security_note(o.dds) << ", window " << window_s
            << " s" << (duration_s > 0 ? ", " + std::to_string(duration_s) + " s" : std::string(" (Ctrl-C to stop)"))
            << "\n"
            << std::flush;
  component.start();

  auto finish = [&] { component.stop([&] { runtime.stop(); }); };
  runtime.on_termination_signal([&](int) { finish(); });
  boost::asio::steady_timer end(runtime.context());
  if (duration_s > 0) {
    end.expires_after(std::chrono::milliseconds(static_cast<std::int64_t>(duration_s * 1000.0)));
    end.async_wait([&](const boost::system::error_code& ec) {
      if (!ec) finish();
    });
  }
  runtime.run();
  end.cancel();

  return report(o, component, seen);
}

}  // namespace

int run_health(const std::vector<std::string>& args) {
  int exit_now = kExitOk;
  const std::optional<HealthOptions> options = parse(args, exit_now);
  if (!options) return exit_now;
  if (options->print_config) {
    std::cout << health::describe_health_parameters(options->config);
    return kExitOk;
  }
  return run(*options);
}

}  // namespace rsms::cli
