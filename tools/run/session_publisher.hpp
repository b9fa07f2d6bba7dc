#pragma once
// SessionPublisher: what a run on the virtual rig is made of, on rsms/SessionConfiguration (TRANSIENT_LOCAL):
// the software, the nominal rotor, the calibration and target files its estimation uses (as the loaders read
// them back) and its configuration text, for recorders and late joiners. `rsms run` and `rsms campaign` both
// publish one at start.
#include <string>

#include "components/estimation/target_model.hpp"
#include "platform/dds/participant.hpp"
#include "platform/dds/typed_writer.hpp"
#include "rsms_idl/SessionConfigurationPubSubTypes.h"
#include "simulation/virtual_installation.hpp"
#include "tools/run/run_config.hpp"

namespace rsms::tools {

class SessionPublisher {
 public:
  // Writes the session at once. `config_text`: the configuration file as given, or to_yaml(config).
  SessionPublisher(dds::DdsParticipant& participant, const std::string& session_name, const RunConfig& config,
                   const std::string& config_text, const simulation::VirtualInstallation& installation,
                   const estimation::TargetModel& target);

 private:
  dds::TypedWriter<SessionConfigurationPubSubType> writer_;
};

// The text of a file (empty when it cannot be read).
std::string read_text_file(const std::string& path);

}  // namespace rsms::tools
