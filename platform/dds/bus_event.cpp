#include "platform/dds/bus_event.hpp"

namespace rsms::dds {

const char* to_string(BusEvent::Kind kind) {
  switch (kind) {
    case BusEvent::Kind::kWriterMatched:
      return "writer matched";
    case BusEvent::Kind::kWriterUnmatched:
      return "writer unmatched";
    case BusEvent::Kind::kDeadlineMissed:
      return "deadline missed";
    case BusEvent::Kind::kLivelinessLost:
      return "liveliness lost";
    case BusEvent::Kind::kLivelinessRecovered:
      return "liveliness recovered";
    case BusEvent::Kind::kSampleLost:
      return "sample lost";
  }
  return "unknown";
}

}  // namespace rsms::dds
