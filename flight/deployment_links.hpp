#pragma once
// What a deployment file gives each airborne component's own configuration: a blade's camera links as the
// acquisition component takes them, the trigger-unit link as LinkTriggerInput takes it, and the DDS participant
// options. Pure functions on a loaded, checked DeploymentConfig; everything the file does not name keeps the
// component's own default. Why here and not in each component: the components know nothing of the deployment file;
// the file's checks at load (deployment_config.hpp) include what these configurations can carry, so that a file that
// loads always maps.
#include <cstddef>
#include <string>

#include "components/acquisition/acquisition_component.hpp"
#include "components/acquisition/link_trigger_input.hpp"
#include "flight/deployment_config.hpp"
#include "platform/dds/participant.hpp"

namespace rsms::deployment {

// Blade `blade` (an index into config.blades): its two camera links, its blade id and N. The triggers come from the
// trigger unit (TriggerSource::kExternal): the TG fires them and reports each one on the trigger link.
acquisition::AcquisitionConfig acquisition_config(const DeploymentConfig& config, std::size_t blade);

// The trigger-unit link.
acquisition::TriggerLinkConfig trigger_link_config(const DeploymentConfig& config);

// The DDS participant of a process of this computer: profile, interfaces, domain, partition; `name` as discovery
// tools show it.
dds::ParticipantOptions participant_options(const DeploymentConfig& config, const std::string& name);

}  // namespace rsms::deployment
