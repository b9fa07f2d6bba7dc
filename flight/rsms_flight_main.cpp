// rsms-flight: the flight executable (issue 17 item 4; ARCHITECTURE §9). It links airborne code only (components/,
// platform/, health/, idl/): no simulator, renderer, calibration, recording or other ground tool, which the `rsms`
// ground tool keeps. A test fails when a ground symbol or library enters it (FlightExecutable.LinksNoGroundCode).
//
// It loads the computer's deployment file with every check (flight/docs/README.md); with --check-config it prints
// what it would run on and the verdict; otherwise it runs the role's components on the file's links, calibration,
// target, DDS settings and health keys (flight_chain.hpp) until SIGINT or SIGTERM, then stops them in order (every
// trigger still open ends as one record) and prints what they did.
//
// Exit codes: 0 the configuration is good (--check-config) or the run ended cleanly on a signal; 1 the
// configuration is refused (the message names the file, the key, the value and the bound) or a component could not
// start; 2 a usage error.
#include <atomic>
#include <iostream>
#include <string>
#include <vector>

#include "flight/deployment_config.hpp"
#include "flight/deployment_links.hpp"
#include "flight/flight_chain.hpp"
#include "platform/config/config_error.hpp"
#include "platform/dds/participant.hpp"
#include "platform/runtime/runtime.hpp"

namespace {

constexpr const char* kUsage =
    "usage: rsms-flight --config FILE [--role all|acquisition|estimation|health] [--check-config]\n"
    "  --config FILE    the deployment file of this computer (flight/docs/README.md)\n"
    "  --role ROLE      run this role instead of the file's (estimation: the file's estimation role, else primary)\n"
    "  --check-config   load and check it (keys, bounds, link budget, files, devices), print the verdict, exit\n"
    "Without --check-config it runs until SIGINT or SIGTERM.\n";

using rsms::deployment::Role;

// The role of --role: the file's own when it is of that kind (an estimation_backup file stays the backup).
bool role_of(const std::string& word, Role file_role, Role& out) {
  if (word == "all")
    out = Role::all;
  else if (word == "acquisition")
    out = Role::acquisition;
  else if (word == "health")
    out = Role::health;
  else if (word == "estimation")
    out = file_role == Role::estimation_backup ? Role::estimation_backup : Role::estimation_primary;
  else
    return false;
  return true;
}

void print_summary(const rsms::deployment::FlightCounters& c) {
  std::uint64_t triggers = 0, records = 0, paired = 0, missing = 0, unmatched = 0;
  for (const auto& a : c.acquisition) {
    triggers += a.triggers;
    records += a.samples;
    paired += a.paired;
    missing += a.missing;
    for (const auto& cam : a.camera) unmatched += cam.assembler.unexpected + cam.assembler.late;
  }
  if (!c.acquisition.empty()) {  // estimation or health alone opens no link
    std::cout << "rsms-flight: trigger link: " << c.trigger_link.decoder.reports_accepted << " reports, "
              << c.trigger_link.decoder.frames_rejected() << " rejected; " << c.reported.triggers << " triggers ("
              << c.reported.filled << " filled for lost reports, " << c.reported.refused_stale + c.reported.refused_n
              << " refused)\n";
    std::cout << "rsms-flight: acquisition: " << triggers << " triggers, " << records << " records (paired " << paired
              << ", missing " << missing << "), frames of no trigger " << unmatched << ", centroids published "
              << c.centroids_published << "\n";
  }
  for (std::size_t i = 0; i < c.estimation.size(); ++i) {
    const auto& e = c.estimation[i];
    std::cout << "rsms-flight: estimation " << i << ": " << e.triggers << " samples (valid " << e.valid
              << ", recovered " << e.recovered << ", degraded " << e.degraded << ", invalid " << e.invalid
              << ", missing " << e.missing << ")\n";
  }
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  std::string path;
  std::string role_word;
  bool check_only = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--help" || args[i] == "-h") {
      std::cout << kUsage;
      return 0;
    }
    if (args[i] == "--check-config") {
      check_only = true;
    } else if (args[i] == "--config" && i + 1 < args.size()) {
      path = args[++i];
    } else if (args[i] == "--role" && i + 1 < args.size()) {
      role_word = args[++i];
    } else {
      std::cerr << "rsms-flight: unknown or incomplete argument '" << args[i] << "'\n" << kUsage;
      return 2;
    }
  }
  if (path.empty()) {
    std::cerr << "rsms-flight: --config FILE is required\n" << kUsage;
    return 2;
  }
  try {
    const rsms::deployment::DeploymentConfig config = rsms::deployment::load_deployment(path);
    Role role = config.role;
    if (!role_word.empty() && !role_of(role_word, config.role, role)) {
      std::cerr << "rsms-flight: --role must be all, acquisition, estimation or health (got '" << role_word << "')\n"
                << kUsage;
      return 2;
    }
    if (check_only) {
      std::cout << rsms::deployment::describe(config) << "rsms-flight: " << path << ": configuration OK\n";
      return 0;
    }
    rsms::platform::Runtime runtime(2);
    rsms::dds::DdsParticipant participant(
        rsms::deployment::participant_options(config, "rsms-flight-" + std::string(rsms::deployment::to_string(role))));
    rsms::deployment::FlightChain chain(runtime, participant, config, role);
    std::cout << chain.describe() << std::flush;
    std::atomic<bool> stopping{false};
    runtime.on_termination_signal([&](int signal) {
      if (stopping.exchange(true)) return;
      std::cout << "rsms-flight: signal " << signal << ": stopping\n" << std::flush;
      chain.stop([&] { runtime.stop(); });
    });
    chain.start();
    std::cout << "rsms-flight: running\n" << std::flush;
    runtime.run();
    print_summary(chain.counters());
    return 0;
  } catch (const rsms::config::ConfigError& e) {
    std::cerr << "rsms-flight: configuration refused: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "rsms-flight: cannot start: " << e.what() << "\n";
    return 1;
  }
}
