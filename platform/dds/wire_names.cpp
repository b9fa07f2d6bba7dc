#include "platform/dds/wire_names.hpp"

namespace rsms::dds {

const char* to_string(rsms::sample_status::SampleStatus status) {
  switch (status) {
    case rsms::sample_status::VALID:
      return "VALID";
    case rsms::sample_status::RECOVERED:
      return "RECOVERED";
    case rsms::sample_status::DEGRADED:
      return "DEGRADED";
    case rsms::sample_status::INVALID:
      return "INVALID";
    case rsms::sample_status::MISSING:
      return "MISSING";
  }
  return "UNKNOWN";
}

const char* to_string(rsms::health_state::HealthState state) {
  switch (state) {
    case rsms::health_state::OK:
      return "OK";
    case rsms::health_state::DEGRADED:
      return "DEGRADED";
    case rsms::health_state::FAILED:
      return "FAILED";
    case rsms::health_state::STALE:
      return "STALE";
  }
  return "UNKNOWN";
}

}  // namespace rsms::dds
