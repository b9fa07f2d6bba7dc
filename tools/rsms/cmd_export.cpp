// rsms export: one CSV file per topic of a recording, for analysts (issue 6 item 5).
#include <filesystem>
#include <iostream>
#include <string>

#include "tools/recording/csv_export.hpp"
#include "tools/rsms/command_line.hpp"

namespace po = boost::program_options;
namespace rec = rsms::recording;

namespace rsms::cli {

int run_export(const std::vector<std::string>& args) {
  po::options_description options("Options");
  options.add_options()("file", po::value<std::string>()->required()->value_name("FILE.sqlite"),
                        "the recording (SQLite)")("csv", po::value<std::string>()->required()->value_name("DIR"),
                                                  "directory for the CSV files (created if needed)");
  add_force_option(options, "overwrite the CSV files in DIR if they exist");
  add_quiet_option(options, "no line per file written");
  po::positional_options_description positional;
  positional.add("file", 1);
  const auto parsed = parse_options(
      "export",
      "Writes DIR/StereoCentroids.csv, BladeState.csv, RotorHarmonics.csv, HealthStatus.csv and\n"
      "SessionConfiguration.csv: a header line with the column names of tools/docs/recording.md, then one row\n"
      "per sample in order of arrival (RFC 4180; reals with 17 significant digits; empty where NaN). A file\n"
      "that exists already is refused, naming it, unless --force.",
      options, args, positional);
  if (parsed.exit_now) return *parsed.exit_now;
  const auto& vm = parsed.values;
  const std::string file = vm["file"].as<std::string>();
  const std::string dir = vm["csv"].as<std::string>();
  require_readable_file("FILE", file);
  for (const rec::Topic topic : rec::kAllTopics) {
    refuse_to_overwrite("--csv", (std::filesystem::path(dir) / (std::string(rec::topic_name(topic)) + ".csv")).string(),
                        given(vm, "force"));
  }
  const auto result = rec::export_csv(file, dir);
  if (given(vm, "quiet")) return kExitOk;
  for (const rec::Topic topic : rec::kAllTopics) {
    const auto t = static_cast<std::size_t>(topic);
    std::cout << result.files[t] << ": " << result.rows[t] << " rows\n";
  }
  return kExitOk;
}

}  // namespace rsms::cli
