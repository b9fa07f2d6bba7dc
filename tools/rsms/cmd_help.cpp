// rsms help [CMD]: the list of commands, or the help of one command.
#include <iostream>
#include <string>

#include "tools/rsms/command_line.hpp"

namespace rsms::cli {

void print_top_level_help(std::ostream& out) {
  out << "Usage: rsms [--help] [--version] CMD [options]\n\n"
         "RSMS measures a helicopter main-rotor blade's lag, flap and pitch from a hub-mounted stereo camera\n"
         "pair and publishes typed blade states over DDS.\n\n"
         "Commands:\n";
  for (const auto& sub : subcommands()) {
    const std::size_t pad = sub.name.size() < 12 ? 12 - sub.name.size() : 1;
    out << "  " << sub.name << std::string(pad, ' ') << sub.summary << "\n";
  }
  out << "\nRun 'rsms CMD --help' for the options of one command.\n"
         "Exit codes: 0 ok, 1 failure, 2 usage error.\n";
}

const Subcommand* find_subcommand(std::string_view name) {
  for (const auto& sub : subcommands()) {
    if (sub.name == name) return &sub;
  }
  return nullptr;
}

int run_help(const std::vector<std::string>& args) {
  if (args.empty() || args.front() == "--help" || args.front() == "-h") {
    print_top_level_help(std::cout);
    return kExitOk;
  }
  const Subcommand* sub = find_subcommand(args.front());
  if (sub == nullptr) return report_usage_error("help", "unknown command '" + args.front() + "'");
  return sub->run({"--help"});
}

}  // namespace rsms::cli
