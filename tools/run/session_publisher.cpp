#include "tools/run/session_publisher.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "components/estimation/calibration_file.hpp"
#include "components/estimation/target_file.hpp"

namespace rsms::tools {

namespace {

// Writes a file with `save` into a temporary path and returns its text (the files' own format, exactly).
template <typename Save>
std::string file_text_of(Save save) {
  char path[] = "/tmp/rsms-run-session-XXXXXX.yaml";
  const int fd = mkstemps(path, 5);
  if (fd < 0) throw std::runtime_error("cannot create a temporary file in /tmp");
  close(fd);
  save(path);
  std::string text = read_text_file(path);
  std::remove(path);
  return text;
}

template <typename Clock>
std::int64_t ns_since_epoch() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch()).count();
}

}  // namespace

std::string read_text_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

SessionPublisher::SessionPublisher(dds::DdsParticipant& participant, const std::string& session_name,
                                   const RunConfig& config, const std::string& config_text,
                                   const simulation::VirtualInstallation& installation,
                                   const estimation::TargetModel& target)
    : writer_(participant, dds::kSessionConfigurationTopic) {
  SessionConfiguration session;
  session.session_name(session_name);
  session.start_time_ns(ns_since_epoch<std::chrono::steady_clock>());
  session.start_wall_time_ns(ns_since_epoch<std::chrono::system_clock>());
  session.software_version(RSMS_VERSION);
  session.source_revision(RSMS_SOURCE_REVISION);
  session.triggers_per_rev(7);
  session.nominal_rpm(config.rig.rpm);
  session.calibration_yaml(
      file_text_of([&](const std::string& p) { estimation::save_calibration(p, installation.stereo); }));
  session.target_yaml(file_text_of([&](const std::string& p) { estimation::save_target(p, target); }));
  session.config_yaml(config_text);
  writer_.write(session);
}

}  // namespace rsms::tools
