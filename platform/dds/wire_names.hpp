#pragma once
// The names of the wire enumerations, as every tool prints and stores them ("VALID", "DEGRADED", ...).
#include "rsms_idl/BladeState.h"
#include "rsms_idl/HealthStatus.h"

namespace rsms::dds {

const char* to_string(rsms::sample_status::SampleStatus status);
const char* to_string(rsms::health_state::HealthState state);

}  // namespace rsms::dds
