// rsms replay FILE --reprocess [--json FILE]: the recorded centroids through estimation again
// (tools/recording/reprocess.hpp). The JSON holds no timing, so two runs on one file give identical files.
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>

#include "tools/recording/reprocess.hpp"
#include "tools/recording/text_format.hpp"
#include "tools/rsms/command_line.hpp"

namespace po = boost::program_options;
namespace rec = rsms::recording;

namespace rsms::cli {

namespace {

std::string hex(std::uint64_t value) {
  char buffer[20];
  std::snprintf(buffer, sizeof buffer, "%016llx", static_cast<unsigned long long>(value));
  return buffer;
}

constexpr estimation::SampleStatus kStatuses[] = {
    estimation::SampleStatus::kValid, estimation::SampleStatus::kRecovered, estimation::SampleStatus::kDegraded,
    estimation::SampleStatus::kInvalid, estimation::SampleStatus::kMissing};

void write_json(std::ostream& out, const std::string& file, const rec::ReprocessResult& r) {
  out << "{\"file\": " << rec::json_string(file) << ", \"samples\": " << r.samples << ", \"estimated\": " << r.estimated
      << ", \"incomplete\": " << r.incomplete << ", \"status\": {";
  for (std::size_t i = 0; i < 5; ++i) {
    out << (i == 0 ? "" : ", ") << rec::json_string(estimation::to_string(kStatuses[i])) << ": " << r.by_status[i];
  }
  out << "}, \"compared\": " << r.compared << ", \"identical\": " << r.identical << ", \"differing\": " << r.differing
      << ", \"digest\": \"" << hex(r.digest) << "\",\n\"results\": [";
  for (std::size_t i = 0; i < r.results.size(); ++i) {
    const auto& s = r.results[i];
    const auto& e = s.estimate;
    out << (i == 0 ? "\n" : ",\n") << "{\"blade_id\": " << s.blade_id << ", \"seq_no\": " << s.seq_no;
    if (!s.estimated) {
      out << ", \"status\": \"NOT_ESTIMATED\"}";
      continue;
    }
    out << ", \"status\": " << rec::json_string(estimation::to_string(e.status))
        << ", \"lag_deg\": " << rec::json_number(e.angles.lag_deg)
        << ", \"flap_deg\": " << rec::json_number(e.angles.flap_deg)
        << ", \"pitch_deg\": " << rec::json_number(e.angles.pitch_deg) << ", \"t_mm\": ["
        << rec::json_number(e.t_mm.x()) << ", " << rec::json_number(e.t_mm.y()) << ", " << rec::json_number(e.t_mm.z())
        << "], \"disks_used\": " << e.disks_used
        << ", \"dropped\": " << rec::json_string(e.dropped == '\0' ? std::string() : std::string(1, e.dropped))
        << ", \"residual_mm\": " << rec::json_number(e.residual_mm) << "}";
  }
  out << "\n]}\n";
}

}  // namespace

int run_replay_reprocess(const std::string& file, const po::variables_map& vm) {
  rec::RecordingReader reader(file);
  const auto start = std::chrono::steady_clock::now();
  const auto result = rec::reprocess_recording(reader, vm.count("json") != 0);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  char rate[64];
  std::snprintf(rate, sizeof rate, "%.3f s, %.0f samples/s", seconds,
                seconds > 0.0 ? static_cast<double>(result.samples) / seconds : 0.0);
  std::cout << "rsms replay --reprocess: " << file << ": " << result.samples << " samples (" << result.estimated
            << " estimated, " << result.incomplete << " incomplete) in " << rate << "; ";
  for (std::size_t i = 0; i < 5; ++i) {
    std::cout << (i == 0 ? "" : ", ") << estimation::to_string(kStatuses[i]) << " " << result.by_status[i];
  }
  std::cout << "; against the recorded BladeState: " << result.compared << " compared, " << result.identical
            << " bit-identical, " << result.differing << " differing; digest " << hex(result.digest) << std::endl;
  for (const auto& d : result.first_differences) std::cout << "  differs: " << d << "\n";
  if (vm.count("json") != 0) {
    const std::string path = vm["json"].as<std::string>();
    std::ofstream out(path);
    write_json(out, file, result);
    if (!out) throw rec::RecordingError(path + ": cannot write the JSON");
  }
  return result.differing == 0 ? kExitOk : kExitFailure;
}

}  // namespace rsms::cli
