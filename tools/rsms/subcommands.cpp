// The subcommand table: one line per subcommand, each implemented in its own cmd_<name>.cpp.
#include "tools/rsms/command_line.hpp"

namespace rsms::cli {

int run_accuracy(const std::vector<std::string>& args);     // cmd_accuracy.cpp
int run_estimate(const std::vector<std::string>& args);     // cmd_estimate.cpp
int run_record(const std::vector<std::string>& args);       // cmd_record.cpp
int run_replay(const std::vector<std::string>& args);       // cmd_replay.cpp
int run_export(const std::vector<std::string>& args);       // cmd_export.cpp
int run_pai(const std::vector<std::string>& args);          // cmd_pai.cpp
int run_acquisition(const std::vector<std::string>& args);  // cmd_acquisition.cpp
int run_estimation(const std::vector<std::string>& args);   // cmd_estimation.cpp
int run_run(const std::vector<std::string>& args);          // cmd_run.cpp
int run_calibrate(const std::vector<std::string>& args);    // cmd_calibrate.cpp
int run_render(const std::vector<std::string>& args);       // cmd_render.cpp
int run_health(const std::vector<std::string>& args);       // cmd_health.cpp
int run_campaign(const std::vector<std::string>& args);     // cmd_campaign.cpp
int run_info(const std::vector<std::string>& args);         // cmd_info.cpp
int run_topic(const std::vector<std::string>& args);        // cmd_topic.cpp
int run_view(const std::vector<std::string>& args);         // cmd_view.cpp

std::span<const Subcommand> subcommands() {
  static const Subcommand table[] = {
      {"help", "show the list of commands, or the help of one: rsms help CMD", run_help},
      {"run", "the main job: the whole chain on the virtual rig, publishing on DDS", run_run},
      {"accuracy", "Table 3 through the virtual rig: per-case errors, summary, JSON", run_accuracy},
      {"estimation", "the estimation component alone: StereoCentroids in, BladeState out (primary/backup)",
       run_estimation},
      {"pai", "the Pilot Acoustic Indicator stand-in: flap harmonics per revolution, live from DDS", run_pai},
      {"acquisition", "simulated cameras on ptys plus the acquisition alone: accounting checks", run_acquisition},
      {"health", "the health component alone: StereoCentroids and BladeState in, HealthStatus out", run_health},
      {"campaign", "the fault campaign on the virtual rig: inject faults from a file, judge detection, JSON report",
       run_campaign},
      {"estimate", "estimate lag, flap and pitch of frames given as centroid lists (CSV)", run_estimate},
      {"calibrate", "Zhang stereo calibration from chessboard images, then hub registration from fixture views",
       run_calibrate},
      {"render", "a rendered stereo pair of the target at a blade pose (PNG), with light, noise and sun", run_render},
      {"record", "record every RSMS topic from DDS into a SQLite file (WAL, batched commits)", run_record},
      {"replay", "republish a recording on DDS with its timing, or --reprocess it through estimation", run_replay},
      {"export", "export a recording as one CSV file per topic: rsms export FILE --csv DIR", run_export},
      {"info", "what a recording holds: duration, rows per topic, schema version, session identity", run_info},
      {"topic", "the RSMS topics live on DDS: rsms topic list | echo TOPIC | hz TOPIC", run_topic},
      {"view", "the live view: a page of strip charts, revolutions, harmonics and health over HTTP", run_view},
  };
  return table;
}

}  // namespace rsms::cli
