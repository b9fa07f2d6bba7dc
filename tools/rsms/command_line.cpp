#include "tools/rsms/command_line.hpp"

#include <filesystem>
#include <fstream>
#include <iostream>

namespace po = boost::program_options;

namespace rsms::cli {

int report_usage_error(std::string_view command, const std::string& message) {
  std::cerr << "rsms " << command << ": " << message << "\n"
            << "Try 'rsms " << command << " --help' for the options.\n";
  return kExitUsage;
}

ParseResult parse_options(std::string_view command, std::string_view usage_line, std::string_view description,
                          po::options_description options, const std::vector<std::string>& args,
                          const po::positional_options_description& positional) {
  options.add_options()("help,h", "print this help and exit");
  ParseResult result;
  try {
    po::store(po::command_line_parser(args).options(options).positional(positional).run(), result.values);
    if (result.values.count("help") != 0) {
      std::cout << "Usage: rsms " << command << " " << usage_line << "\n\n" << description << "\n\n" << options;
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

void require_readable_file(std::string_view what, const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw UsageError{std::string(what) + ": no such file '" + path + "'"};
  }
  if (!std::ifstream(path).good()) {
    throw UsageError{std::string(what) + ": cannot read '" + path + "'"};
  }
}

}  // namespace rsms::cli
