// rsms replay: republishes a recording on DDS with its recorded timing scaled (issue 6 item 5), or, with
// --reprocess, runs its recorded StereoCentroids through estimation again (cmd_replay_reprocess.cpp).
#include <csignal>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>

#include "tools/recording/replay_publisher.hpp"
#include "tools/recording/text_format.hpp"
#include "tools/rsms/command_line.hpp"
#include "tools/rsms/dds_options.hpp"

namespace po = boost::program_options;
namespace rec = rsms::recording;

namespace rsms::cli {

// cmd_replay_reprocess.cpp: rsms replay FILE --reprocess [--json FILE].
int run_replay_reprocess(const std::string& file, const po::variables_map& vm);

namespace {

volatile std::sig_atomic_t g_stop_signal = 0;
extern "C" void on_replay_stop_signal(int signal) { g_stop_signal = signal; }

std::string counts_line(const std::array<std::uint64_t, rec::kTopicCount>& counts) {
  std::string out;
  for (const rec::Topic topic : rec::kAllTopics) {
    out += (out.empty() ? "" : ", ") + std::string(rec::topic_name(topic)) + " " +
           std::to_string(counts[static_cast<std::size_t>(topic)]);
  }
  return out;
}

}  // namespace

int run_replay(const std::vector<std::string>& args) {
  po::options_description options("Options");
  options.add_options()("file", po::value<std::string>()->required()->value_name("FILE.sqlite"),
                        "the recording (SQLite)")("rate-factor",
                                                  po::value<double>()->default_value(1.0)->value_name("F"),
                                                  "play F times as fast as recorded (0.5: half speed)")(
      "as-fast-as-possible", "ignore the recorded timing; as fast as the readers acknowledge")(
      "wait-for-readers", po::value<int>()->default_value(0)->value_name("N"),
      "before publishing, wait until each topic's writer has N matched readers")(
      "wait-timeout", po::value<double>()->default_value(10.0)->value_name("S"),
      "bound in seconds on that wait and on the final acks")(
      "reprocess", "do not publish: run the recorded StereoCentroids through estimation again");
  add_json_option(options,
                  "also write the summary as JSON to FILE (with --reprocess: the reprocessed samples and summary)");
  add_quiet_option(options, "no progress lines (the summary only)");
  po::positional_options_description positional;
  positional.add("file", 1);
  add_dds_options(options, "replay");
  static constexpr RenamedOption kRenamed[] = {
      {"summary-json", "json"}, {"json-out", "json"}, {"wait-readers", "wait-for-readers"}};
  const auto parsed = parse_options(
      "replay",
      "Republishes every recorded sample on its DDS topic in the order the recorder received it, with the\n"
      "recorded intervals divided by --rate-factor. With --reprocess, estimates every recorded StereoCentroids\n"
      "sample again from the calibration and target stored in the recording, deterministically, and compares\n"
      "the angles with the recorded BladeState bit for bit.",
      options, args, positional, kRenamed);
  if (parsed.exit_now) return *parsed.exit_now;
  const auto& vm = parsed.values;
  const std::string file = vm["file"].as<std::string>();
  require_readable_file("FILE", file);
  if (vm.count("reprocess") != 0) return run_replay_reprocess(file, vm);

  rec::ReplayOptions replay_options;
  replay_options.rate_factor = vm["rate-factor"].as<double>();
  if (!(replay_options.rate_factor > 0.0)) throw UsageError{"--rate-factor must be positive"};
  replay_options.as_fast_as_possible = vm.count("as-fast-as-possible") != 0;
  if (replay_options.as_fast_as_possible && !vm["rate-factor"].defaulted()) {
    throw UsageError{"--rate-factor and --as-fast-as-possible exclude each other"};
  }
  replay_options.wait_readers = vm["wait-for-readers"].as<int>();
  replay_options.wait_timeout =
      std::chrono::milliseconds(static_cast<std::int64_t>(vm["wait-timeout"].as<double>() * 1000.0));
  replay_options.stop_requested = [] { return g_stop_signal != 0; };
  const bool quiet = given(vm, "quiet");
  replay_options.progress = [quiet](double elapsed_s, const std::array<std::uint64_t, rec::kTopicCount>& published) {
    if (quiet) return;
    char elapsed[32];
    std::snprintf(elapsed, sizeof elapsed, "%.1f s", elapsed_s);
    std::cout << "rsms replay: " << elapsed << ", published " << counts_line(published) << std::endl;
  };

  const dds::ParticipantOptions dds_options = dds_participant_options(vm, "rsms-replay");
  if (dds_options.security_role == "replay" && !dds_options.partition.starts_with("replay")) {
    // A recording must never pass for live data on a secured bus: the replay identity may write every topic,
    // but only into replay* partitions (platform/dds/docs/security.md).
    throw UsageError{"--secure: the replay identity publishes only into partitions named replay* (got --partition '" +
                     dds_options.partition + "')"};
  }

  g_stop_signal = 0;
  struct sigaction action {};
  action.sa_handler = on_replay_stop_signal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);

  rec::RecordingReader reader(file);
  rec::ReplayResult result;
  {
    dds::DdsParticipant participant(dds_options);
    result = rec::replay_recording(reader, participant, replay_options);
  }  // writers were deleted inside replay_recording; the participant goes here
  char elapsed[32];
  std::snprintf(elapsed, sizeof elapsed, "%.2f s", result.duration_s);
  std::uint64_t refused = 0;
  for (const auto r : result.refused) refused += r;
  std::cout << "rsms replay: " << file << (result.stopped ? ": stopped" : ": done") << " after " << elapsed
            << "; published " << counts_line(result.published) << "; refused " << refused
            << (result.readers_matched ? "" : "; the readers asked for by --wait-for-readers did not all appear")
            << (result.all_acknowledged ? "" : "; not every sample was acknowledged") << std::endl;
  if (vm.count("json") != 0) {
    const std::string path = vm["json"].as<std::string>();
    std::ofstream json(path);
    json << "{\"file\": " << rec::json_string(file) << ", \"duration_s\": " << rec::json_number(result.duration_s)
         << ", \"published\": " << rec::counts_json(result.published)
         << ", \"refused\": " << rec::counts_json(result.refused)
         << ", \"readers_matched\": " << (result.readers_matched ? "true" : "false")
         << ", \"all_acknowledged\": " << (result.all_acknowledged ? "true" : "false")
         << ", \"stopped\": " << (result.stopped ? "true" : "false") << "}\n";
    if (!json) throw rec::RecordingError(path + ": cannot write the summary");
  }
  return refused == 0 && result.readers_matched && result.all_acknowledged ? kExitOk : kExitFailure;
}

}  // namespace rsms::cli
