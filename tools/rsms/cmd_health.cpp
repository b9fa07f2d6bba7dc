// rsms health: the health component in its own process. It takes StereoCentroids and BladeState from the bus
// (reader callbacks post to its strand), judges acquisition and estimation once per window with the interim
// window assessment, publishes HealthStatus per component (TRANSIENT_LOCAL) and prints a line per window.
#include <boost/asio/steady_timer.hpp>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "health/health_component.hpp"
#include "health/health_config.hpp"
#include "platform/dds/wire_names.hpp"
#include "platform/runtime/runtime.hpp"
#include "tools/rsms/command_line.hpp"
#include "tools/rsms/dds_options.hpp"
#include "tools/rsms/json_writer.hpp"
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
  std::string json() const {
    return "{\"published\": " + std::to_string(published) + ", \"ok\": " + std::to_string(ok) +
           ", \"degraded\": " + std::to_string(degraded) + ", \"failed\": " + std::to_string(failed) +
           ", \"stale\": " + std::to_string(stale) + "}";
  }
};

}  // namespace

int run_health(const std::vector<std::string>& args) {
  po::options_description options("Options");
  options.add_options()("window", po::value<double>(),
                        "assessment window, seconds (0.1..60; default: the configuration's window_s)")(
      "config", po::value<std::string>(),
      "health configuration (YAML; every key, unit, default and bound: --print-config); an unknown key or a\n"
      "value out of bounds refuses the start")(
      "print-config", "print every configuration key with its unit, value, default, bounds and meaning; exit")(
      "duration", po::value<double>()->default_value(0.0), "stop after S seconds (0: run until Ctrl-C)")(
      "summary-json", po::value<std::string>(), "write the summary (records seen, HealthStatus by state) to FILE")(
      "quiet", "no line per window (the summary only)");
  add_dds_options(options, "health");
  add_realtime_option(options);
  const auto parsed = parse_options(
      "health",
      "[--domain N] [--secure DIR] [--partition P] [--config FILE] [--window S] [--duration S] [--summary-json FILE]\n"
      "       rsms health --print-config [--config FILE]",
      "The health component in its own process: subscribes to StereoCentroids (acquisition) and BladeState\n"
      "(estimation) and, once per window, judges each with the window assessment: OK, DEGRADED when more than\n"
      "loss_degraded_fraction (1 %) of the window's records are MISSING (acquisition) or INVALID (estimation),\n"
      "FAILED above loss_failed_fraction (50 %), with hysteresis, STALE when none arrived; a BladeState writer that\n"
      "loses liveliness is reported at once. Publishes HealthStatus per component (TRANSIENT_LOCAL) and prints a\n"
      "line per window and a summary. SIGINT/SIGTERM stop it cleanly (exit 0).",
      options, args);
  if (parsed.exit_now) return *parsed.exit_now;
  const auto& vm = parsed.values;
  const double duration_s = vm["duration"].as<double>();
  if (duration_s < 0) throw UsageError{"--duration must be >= 0"};
  health::HealthConfig config;
  if (vm.count("config") != 0) {
    const std::string path = vm["config"].as<std::string>();
    require_readable_file("--config", path);
    config = health::load_health_config(path);
  }
  if (vm.count("window") != 0) {
    const double window = vm["window"].as<double>();
    if (!(window >= 0.1 && window <= 60.0)) throw UsageError{"--window must be in [0.1, 60] s"};
    config.set("window_s", window, "--window");
  }
  if (vm.count("print-config") != 0) {
    std::cout << health::describe_health_parameters(config);
    return kExitOk;
  }
  const double window_s = config.get("window_s");
  const bool quiet = vm.count("quiet") != 0;

  apply_realtime_option(vm);  // before any participant or thread exists
  platform::Runtime runtime(1);
  const dds::ParticipantOptions dds_options = dds_participant_options(vm, "rsms-health");
  dds::DdsParticipant participant(dds_options);

  const health::HealthComponentOptions health_options = config.component_options();
  StateCounts acquisition_states, estimation_states;
  const auto started = std::chrono::steady_clock::now();
  std::string line;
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
  // One line per window: the acquisition part waits for the estimation part. A HealthStatus published between
  // windows (a BladeState writer lost or back) gets a line of its own.
  auto on_status = [&](const rsms::HealthStatus& h) {  // on the health strand
    const bool is_acq = h.component_name() == "acquisition";
    (is_acq ? acquisition_states : estimation_states).add(h.state());
    char part[320];
    if (is_acq) {
      std::snprintf(part, sizeof part, "acquisition %-8s %3llu records (missing %llu total)", dds::to_string(h.state()),
                    static_cast<unsigned long long>(counter(h, "window_records")),
                    static_cast<unsigned long long>(h.missing()));
      line = elapsed() + part + with_reason(h);
      return;
    }
    std::snprintf(part, sizeof part, "estimation %-8s %3llu samples (invalid %llu total)", dds::to_string(h.state()),
                  static_cast<unsigned long long>(counter(h, "window_records")),
                  static_cast<unsigned long long>(h.invalid()));
    const std::string text = (line.empty() ? elapsed() : line + " | ") + part + with_reason(h);
    line.clear();
    if (!quiet) std::cout << text << "\n" << std::flush;
  };
  std::vector<std::string> bus_changes;
  auto on_bus_change = [&](const std::string& change) {  // on the health strand
    bus_changes.push_back(elapsed() + change);
    std::cout << elapsed() << "bus: " << change << "\n" << std::flush;  // printed even when --quiet: an event
  };
  health::HealthComponent component(runtime.make_strand(), participant, health_options, on_status);
  component.subscribe(participant, on_bus_change);
  std::cout << "rsms health: on DDS domain " << dds_options.domain_id << security_note(dds_options) << ", window "
            << window_s << " s"
            << (duration_s > 0 ? ", " + std::to_string(duration_s) + " s" : std::string(" (Ctrl-C to stop)")) << "\n"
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

  const auto& a = component.acquisition();
  const auto& e = component.estimation();
  std::cout << "rsms health: " << component.windows() << " windows, " << component.published()
            << " HealthStatus published; acquisition " << a.records << " records (paired " << a.paired << ", missing "
            << a.missing << "), estimation " << e.records << " samples (valid " << e.valid << ", recovered "
            << e.recovered << ", degraded " << e.degraded << ", invalid " << e.invalid << ", missing " << e.missing
            << ")\n";
  if (vm.count("summary-json") != 0) {
    const std::string path = vm["summary-json"].as<std::string>();
    std::ofstream out(path);
    out << "{\"windows\": " << component.windows() << ", \"health_published\": " << component.published()
        << ", \"acquisition\": {\"records\": " << a.records << ", \"paired\": " << a.paired
        << ", \"missing\": " << a.missing << ", \"states\": " << acquisition_states.json()
        << "}, \"estimation\": {\"records\": " << e.records << ", \"valid\": " << e.valid
        << ", \"recovered\": " << e.recovered << ", \"degraded\": " << e.degraded << ", \"invalid\": " << e.invalid
        << ", \"missing\": " << e.missing << ", \"states\": " << estimation_states.json()
        << "}, \"blade_state_writers\": {\"alive\": " << component.blade_state_writers().alive_count()
        << ", \"expected\": " << component.blade_state_writers().expected_count()
        << ", \"losses\": " << component.blade_state_writers().losses() << ", \"changes\": [";
    for (std::size_t i = 0; i < bus_changes.size(); ++i) {
      out << (i == 0 ? "" : ", ") << json::string(bus_changes[i]);
    }
    out << "]}}\n";
    if (!out) {
      std::cerr << "rsms health: cannot write " << path << "\n";
      return kExitFailure;
    }
  }
  return kExitOk;
}

}  // namespace rsms::cli
