// rsms record: subscribes to every RSMS topic and writes a SQLite recording (issue 6 item 5; schema in
// tools/docs/recording.md). Stops on --duration or SIGINT/SIGTERM: the DDS entities are deleted first, then
// the queue is written out and the file marked closed. A SIGKILL loses at most the last second (the open batch).
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <thread>

#include "tools/recording/recorder.hpp"
#include "tools/recording/recording_subscriber.hpp"
#include "tools/recording/text_format.hpp"
#include "tools/rsms/command_line.hpp"
#include "tools/rsms/dds_options.hpp"

namespace po = boost::program_options;
namespace rec = rsms::recording;

namespace rsms::cli {
namespace {

volatile std::sig_atomic_t g_stop_signal = 0;
extern "C" void on_stop_signal(int signal) { g_stop_signal = signal; }

std::string rows_line(const rec::RecorderStats& s) {
  std::string out;
  for (const rec::Topic topic : rec::kAllTopics) {
    const auto t = static_cast<std::size_t>(topic);
    out += (out.empty() ? "" : ", ") + std::string(rec::topic_name(topic)) + " " + std::to_string(s.rows[t]);
  }
  return out;
}

std::uint64_t total(const std::array<std::uint64_t, rec::kTopicCount>& counts) {
  std::uint64_t sum = 0;
  for (const auto c : counts) sum += c;
  return sum;
}

}  // namespace

int run_record(const std::vector<std::string>& args) {
  po::options_description options("Options");
  options.add_options()("out", po::value<std::string>()->required()->value_name("FILE.sqlite"),
                        "the recording to create (SQLite)")("duration", po::value<double>()->value_name("S"),
                                                            "stop after S seconds (default: until SIGINT or SIGTERM)")(
      "progress-interval", po::value<double>()->default_value(5.0)->value_name("S"),
      "seconds between progress lines (0: none)");
  add_json_option(options, "also write the summary as JSON to FILE");
  add_force_option(options, "overwrite --out if it exists");
  add_quiet_option(options, "no progress lines (as --progress-interval 0; the summary only)");
  add_dds_options(options, "recorder");
  static constexpr RenamedOption kRenamed[] = {{"summary-json", "json"}};
  const auto parsed = parse_options(
      "record",
      "Records every RSMS topic (StereoCentroids, BladeState, RotorHarmonics, HealthStatus and the\n"
      "SessionConfiguration with the calibration, target and configuration texts) into a SQLite file in WAL\n"
      "mode, committed at least every 0.25 s: killed with SIGKILL it loses at most the last second. Prints a\n"
      "progress line every few seconds and, at the end, the rows written per topic.",
      options, args, {}, kRenamed);
  if (parsed.exit_now) return *parsed.exit_now;
  const auto& vm = parsed.values;
  const std::string out = vm["out"].as<std::string>();
  const bool force = given(vm, "force");
  refuse_to_overwrite("--out", out, force);
  if (vm.count("duration") != 0 && !(vm["duration"].as<double>() > 0.0)) {
    throw UsageError{"--duration must be positive"};
  }
  const double progress_s = given(vm, "quiet") ? 0.0 : vm["progress-interval"].as<double>();

  const dds::ParticipantOptions dds_options = dds_participant_options(vm, "rsms-record");

  rec::WriterOptions writer_options;
  writer_options.overwrite = force;
  const auto wall_ns =
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
  writer_options.meta = {{"created_by", std::string("rsms ") + RSMS_VERSION},
                         {"created_wall_time_ns", std::to_string(wall_ns)},
                         {"dds_domain", std::to_string(dds_options.domain_id)},
                         {"dds_partition", dds_options.partition}};

  g_stop_signal = 0;
  struct sigaction action {};
  action.sa_handler = on_stop_signal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);

  using Clock = std::chrono::steady_clock;
  rec::Recorder recorder(std::make_unique<rec::RecordingWriter>(out, writer_options));
  const auto start = Clock::now();
  std::string stopped_by = "duration";
  {
    rec::RecordingSubscriber subscriber(dds_options, recorder);
    std::cout << "rsms record: recording domain " << dds_options.domain_id << security_note(dds_options)
              << (dds_options.partition.empty() ? "" : ", partition '" + dds_options.partition + "'") << " into " << out
              << std::endl;
    const auto end = vm.count("duration") != 0 ? start + std::chrono::duration_cast<Clock::duration>(
                                                             std::chrono::duration<double>(vm["duration"].as<double>()))
                                               : Clock::time_point::max();
    auto next_progress = start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(progress_s));
    int topics_with_writers = 0;
    while (g_stop_signal == 0 && Clock::now() < end) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      int now_with_writers = 0;
      for (const int n : subscriber.matched_writers()) now_with_writers += n > 0 ? 1 : 0;
      if (now_with_writers != topics_with_writers) {  // says clearly when publishers come and go
        topics_with_writers = now_with_writers;
        std::cout << "rsms record: publishers on " << topics_with_writers << " of " << rec::kTopicCount << " topics"
                  << std::endl;
      }
      const auto stats = recorder.stats();
      if (!stats.error.empty()) throw rec::RecordingError(stats.error);
      if (progress_s > 0.0 && Clock::now() >= next_progress) {
        next_progress += std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(progress_s));
        char elapsed[32];
        std::snprintf(elapsed, sizeof elapsed, "%.1f s", std::chrono::duration<double>(Clock::now() - start).count());
        std::cout << "rsms record: " << elapsed << ", rows " << rows_line(stats) << "; queued " << stats.queued
                  << ", dropped " << total(stats.dropped) << std::endl;
      }
    }
    if (g_stop_signal != 0) stopped_by = g_stop_signal == SIGINT ? "SIGINT" : "SIGTERM";
  }  // the DDS readers and the participant are deleted here, before the file is finished
  recorder.stop();
  const auto stats = recorder.stats();
  const double duration_s = std::chrono::duration<double>(Clock::now() - start).count();
  if (!stats.error.empty()) throw rec::RecordingError(stats.error);

  char elapsed[32];
  std::snprintf(elapsed, sizeof elapsed, "%.1f s", duration_s);
  std::cout << "rsms record: stopped by " << stopped_by << " after " << elapsed << "; " << out << ": rows written "
            << rows_line(stats) << " (total " << total(stats.rows) << ", dropped " << total(stats.dropped) << ", "
            << stats.commits << " commits)" << std::endl;
  if (vm.count("json") != 0) {
    const std::string path = vm["json"].as<std::string>();
    std::ofstream json(path);
    json << "{\"file\": " << rec::json_string(out) << ", \"stopped_by\": " << rec::json_string(stopped_by)
         << ", \"duration_s\": " << rec::json_number(duration_s) << ", \"rows\": " << rec::counts_json(stats.rows)
         << ", \"rows_total\": " << total(stats.rows) << ", \"received\": " << rec::counts_json(stats.received)
         << ", \"dropped\": " << rec::counts_json(stats.dropped) << ", \"commits\": " << stats.commits << "}\n";
    if (!json) throw rec::RecordingError(path + ": cannot write the summary");
  }
  return total(stats.dropped) == 0 ? kExitOk : kExitFailure;
}

}  // namespace rsms::cli
