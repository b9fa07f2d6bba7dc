#pragma once
// The rsms command-line framework: exit codes, the subcommand table and option parsing that turns every
// command-line mistake into one clear message and exit code 2. The usage line of `rsms CMD --help` is made from
// the command's option declarations (name, value name, help), so that it cannot drift from what the parser takes.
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

// An option renamed to the convention of every command (tools/docs/README.md, "Options every command shares"):
// the old spelling still works, with one line on stderr naming the new one, so that scripts keep running.
struct RenamedOption {
  std::string_view old_name;  // without the dashes: "summary-json"
  std::string_view new_name;  // "json"
};

// Parses `args` against `options` (and positional arguments, if any). Adds --help itself; --help prints the usage
// line made from the declarations (usage_line), the description and the option table. Old spellings in
// `renamed` are rewritten to their new names first, each with a deprecation line on stderr.
// Returns the variables, or an exit code when the caller must stop now: kExitOk after printing help,
// kExitUsage after printing what was wrong.
struct ParseResult {
  boost::program_options::variables_map values;
  std::optional<int> exit_now;
};
ParseResult parse_options(std::string_view command, std::string_view description,
                          boost::program_options::options_description options, const std::vector<std::string>& args,
                          const boost::program_options::positional_options_description& positional = {},
                          std::span<const RenamedOption> renamed = {});

// "rsms CMD FILE --out FILE [--duration S] [--quiet]": the positional arguments by their value names, then every
// declared option in declaration order, bracketed unless required, with its value name; wrapped at 110 columns.
std::string usage_line(std::string_view command, const boost::program_options::options_description& options,
                       const boost::program_options::positional_options_description& positional = {});

// The options every command shares, one declaration each so that name and value name are the same everywhere;
// `help` says what they mean for this command.
// --json FILE: the command's machine-readable output (overwritten: a report, not a product).
void add_json_option(boost::program_options::options_description& options, const std::string& help);
// --force: overwrite the command's products (recording, calibration, CSV files, images) when they exist.
void add_force_option(boost::program_options::options_description& options, const std::string& help);
// --quiet: no progress or per-item lines on standard output; the summary, the events and errors remain.
void add_quiet_option(boost::program_options::options_description& options, const std::string& help);
// Whether a switch declared without a value (--force, --quiet) was given.
bool given(const boost::program_options::variables_map& values, const std::string& name);

// Throws UsageError unless `path` names a readable regular file. `what` names the option ("--calib").
void require_readable_file(std::string_view what, const std::string& path);
// Throws UsageError "OPTION: 'PATH' exists (use --force to overwrite)" when `path` exists and `force` is false.
void refuse_to_overwrite(std::string_view what, const std::string& path, bool force);

// The command table's own helpers (cmd_help.cpp).
void print_top_level_help(std::ostream& out);
const Subcommand* find_subcommand(std::string_view name);
int run_help(const std::vector<std::string>& args);

// Prints a usage error for `command` the same way parse_options does; returns kExitUsage.
int report_usage_error(std::string_view command, const std::string& message);

}  // namespace rsms::cli
