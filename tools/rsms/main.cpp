// rsms: the one executable of the Rotor State Measurement System's ground tools and processes.
// `rsms CMD [options]` runs a subcommand; `rsms --help` lists them; `rsms CMD --help` explains one.
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "tools/rsms/command_line.hpp"

namespace cli = rsms::cli;

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty()) {
    cli::print_top_level_help(std::cerr);
    return cli::kExitUsage;
  }
  const std::string& first = args.front();
  if (first == "--help" || first == "-h") {
    cli::print_top_level_help(std::cout);
    return cli::kExitOk;
  }
  if (first == "--version") {
    std::cout << "rsms " << RSMS_VERSION << "\n";
    return cli::kExitOk;
  }
  const cli::Subcommand* sub = cli::find_subcommand(first);
  if (sub == nullptr) {
    std::cerr << "rsms: unknown " << (first.starts_with("-") ? "option '" : "command '") << first << "'\n"
              << "Try 'rsms --help' for the commands.\n";
    return cli::kExitUsage;
  }
  try {
    return sub->run(std::vector<std::string>(args.begin() + 1, args.end()));
  } catch (const cli::UsageError& e) {
    return cli::report_usage_error(first, e.message);
  } catch (const std::exception& e) {
    std::cerr << "rsms " << first << ": " << e.what() << "\n";
    return cli::kExitFailure;
  }
}
