#include "tools/rsms/command_line.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>

namespace po = boost::program_options;

namespace rsms::cli {

namespace {

constexpr std::size_t kUsageWidth = 110;

// The value name of a declared option ("FILE"), without Boost's " (=default)"; empty for a switch.
std::string value_name(const po::option_description& option) {
  if (option.semantic()->max_tokens() == 0) return {};
  const std::string name = option.semantic()->name();
  return name.substr(0, name.find(" (="));
}

// The names of the positional arguments, in their order.
std::vector<std::string> positional_names(const po::positional_options_description& positional, std::size_t declared) {
  std::vector<std::string> names;
  const unsigned count = std::min<unsigned>(positional.max_total_count(), static_cast<unsigned>(declared));
  for (unsigned i = 0; i < count; ++i) {
    const std::string& name = positional.name_for_position(i);
    if (names.empty() || names.back() != name) names.push_back(name);
  }
  return names;
}

// Rewrites the old spellings in `args` to their new names, saying so once per spelling on stderr.
std::vector<std::string> renamed_args(std::string_view command, const std::vector<std::string>& args,
                                      std::span<const RenamedOption> renamed) {
  std::vector<std::string> out = args;
  for (const RenamedOption& r : renamed) {
    const std::string old_flag = "--" + std::string(r.old_name);
    bool said = false;
    for (std::string& arg : out) {
      if (arg != old_flag && !arg.starts_with(old_flag + "=")) continue;
      arg = "--" + std::string(r.new_name) + arg.substr(old_flag.size());
      if (!said) {
        std::cerr << "rsms " << command << ": " << old_flag << " is deprecated, use --" << r.new_name << "\n";
        said = true;
      }
    }
  }
  return out;
}

}  // namespace

int report_usage_error(std::string_view command, const std::string& message) {
  std::cerr << "rsms " << command << ": " << message << "\n"
            << "Try 'rsms " << command << " --help' for the options.\n";
  return kExitUsage;
}

std::string usage_line(std::string_view command, const po::options_description& options,
                       const po::positional_options_description& positional) {
  const std::vector<std::string> positionals = positional_names(positional, options.options().size());
  std::vector<std::string> words;
  for (const std::string& name : positionals) {
    const po::option_description& option = options.find(name, false);
    const std::string value = value_name(option);
    words.push_back(option.semantic()->is_required() ? value : "[" + value + "]");
  }
  for (const auto& option : options.options()) {
    const std::string& name = option->long_name();
    if (name == "help" || std::find(positionals.begin(), positionals.end(), name) != positionals.end()) continue;
    const std::string value = value_name(*option);
    const std::string word = "--" + name + (value.empty() ? "" : " " + value);
    words.push_back(option->semantic()->is_required() ? word : "[" + word + "]");
  }
  // Continuation lines start under the first word after the command, past the "Usage: " printed in front.
  const std::string head = "rsms " + std::string(command);
  const std::size_t indent = std::string_view("Usage: ").size() + head.size() + 1;
  std::string out = head;
  std::size_t column = indent - 1;
  for (const std::string& word : words) {
    if (column + 1 + word.size() > kUsageWidth && column > indent) {
      out += "\n" + std::string(indent, ' ') + word;
      column = indent + word.size();
    } else {
      out += " " + word;
      column += 1 + word.size();
    }
  }
  return out;
}

ParseResult parse_options(std::string_view command, std::string_view description, po::options_description options,
                          const std::vector<std::string>& args, const po::positional_options_description& positional,
                          std::span<const RenamedOption> renamed) {
  options.add_options()("help,h", "print this help and exit");
  ParseResult result;
  try {
    po::store(
        po::command_line_parser(renamed_args(command, args, renamed)).options(options).positional(positional).run(),
        result.values);
    if (result.values.count("help") != 0) {
      std::cout << "Usage: " << usage_line(command, options, positional) << "\n\n" << description << "\n\n" << options;
      result.exit_now = kExitOk;
      return result;
    }
    po::notify(result.values);
  } catch (const po::error& e) {
    result.exit_now = report_usage_error(command, e.what());
  } catch (const UsageError& e) {
    result.exit_now = report_usage_error(command, e.message);
  }
  return result;
}

void add_json_option(po::options_description& options, const std::string& help) {
  options.add_options()("json", po::value<std::string>()->value_name("FILE"), help.c_str());
}

void add_force_option(po::options_description& options, const std::string& help) {
  options.add_options()("force", help.c_str());
}

void add_quiet_option(po::options_description& options, const std::string& help) {
  options.add_options()("quiet", help.c_str());
}

bool given(const po::variables_map& values, const std::string& name) { return values.count(name) != 0; }

void require_readable_file(std::string_view what, const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw UsageError{std::string(what) + ": no such file '" + path + "'"};
  }
  if (!std::ifstream(path).good()) {
    throw UsageError{std::string(what) + ": cannot read '" + path + "'"};
  }
}

void refuse_to_overwrite(std::string_view what, const std::string& path, bool force) {
  std::error_code ec;
  if (!force && std::filesystem::exists(path, ec)) {
    throw UsageError{std::string(what) + ": '" + path + "' exists (use --force to overwrite)"};
  }
}

}  // namespace rsms::cli
