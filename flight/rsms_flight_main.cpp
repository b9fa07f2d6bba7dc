// rsms-flight: the flight executable (issue 17 item 4; ARCHITECTURE §9). It links airborne code only (components/,
// platform/, health/, idl/): no simulator, renderer, calibration, recording or other ground tool, which the `rsms`
// ground tool keeps. A test fails when a ground symbol or library enters it (FlightExecutable.LinksNoGroundCode).
//
// This slice: it loads the computer's deployment file with every check (flight/docs/README.md) and,
// with --check-config, prints what it would run on and the verdict. Running the components from the file is the
// next slice; until then it refuses to run rather than pretend.
//
// Exit codes: 0 the configuration is good (--check-config); 1 the configuration is refused (the message names the
// file, the key, the value and the bound); 2 a usage error; 3 running is not in this build yet.
#include <iostream>
#include <string>
#include <vector>

#include "platform/config/config_error.hpp"
#include "flight/deployment_config.hpp"

namespace {

constexpr const char* kUsage =
    "usage: rsms-flight --config FILE [--check-config]\n"
    "  --config FILE    the deployment file of this computer (flight/docs/README.md)\n"
    "  --check-config   load and check it (keys, bounds, link budget, files, devices), print the verdict, exit\n";

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  std::string path;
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
    if (check_only) {
      std::cout << rsms::deployment::describe(config) << "rsms-flight: " << path << ": configuration OK\n";
      return 0;
    }
  } catch (const rsms::config::ConfigError& e) {
    std::cerr << "rsms-flight: configuration refused: " << e.what() << "\n";
    return 1;
  }
  std::cerr << "rsms-flight: the configuration is good, but running the components from a deployment file is not "
               "in this build yet (issue 17 item 4); use --check-config\n";
  return 3;
}
