#pragma once
// The rsms command-line framework: exit codes, the subcommand table and option parsing that turns every
// command-line mistake into one clear message and exit code 2.
#include <boost/program_options.hpp>

#include <optional>
#include <ostream>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace rsms::cli {

// Exit codes of every rsms command.
enum ExitCode : int {
  kExitOk = 0,       // the command did what was asked
  kExitFailure = 1,  // it ran and failed: bad file contents, a run that missed its criteria, a runtime error
  kExitUsage = 2,    // the command line is wrong: unknown option or subcommand, bad value, missing file
};

struct Subcommand {
  std::string_view name;
  std::string_view summary;  // one line for `rsms --help`
  // Runs the subcommand on the arguments after its name; returns an ExitCode.
  int (*run)(const std::vector<std::string>& args);
};

// Every subcommand, in the order `rsms --help` lists them (defined in subcommands.cpp).
std::span<const Subcommand> subcommands();

// A command-line mistake: printed as "rsms CMD: message" plus a pointer to --help, exit code 2.
struct UsageError {
  std::string message;
};

// Parses `args` against `options` (and positional arguments, if any). Adds --help itself.
// Returns the variables, or an exit code when the caller must stop now: kExitOk after printing help,
// kExitUsage after printing what was wrong.
struct ParseResult {
  boost::program_options::variables_map values;
  std::optional<int> exit_now;
};
ParseResult parse_options(std::string_view command, std::string_view usage_line, std::string_view description,
                          boost::program_options::options_description options, const std::vector<std::string>& args,
                          const boost::program_options::positional_options_description& positional = {});

// Throws UsageError unless `path` names a readable regular file. `what` names the option ("--calib").
void require_readable_file(std::string_view what, const std::string& path);

// The command table's own helpers (cmd_help.cpp).
void print_top_level_help(std::ostream& out);
const Subcommand* find_subcommand(std::string_view name);
int run_help(const std::vector<std::string>& args);

// Prints a usage error for `command` the same way parse_options does; returns kExitUsage.
int report_usage_error(std::string_view command, const std::string& message);

}  // namespace rsms::cli
