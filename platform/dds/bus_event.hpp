#pragma once
// What the bus itself reports to a reader: the raw material of bus-level health monitoring.
#include <cstdint>
#include <string>

namespace rsms::dds {

struct BusEvent {
  enum class Kind {
    kWriterMatched,        // a writer appeared (count = writers now matched)
    kWriterUnmatched,      // a writer went away
    kDeadlineMissed,       // an instance received nothing for a deadline period
    kLivelinessLost,       // a writer stopped asserting liveliness within its lease
    kLivelinessRecovered,  // it came back
    kSampleLost,           // samples were lost on the way (count = total lost so far)
  };
  Kind kind;
  std::string topic;
  // The writer's GUID. Deadline missed: the writer that last wrote the instance (the instance handle when none
  // did yet); sample lost: the writer that last delivered a sample (empty when none did yet).
  std::string writer;
  std::int32_t count = 0;  // the status's total or current count, as stated per kind
  std::string instance{};  // deadline missed: the instance handle
};

const char* to_string(BusEvent::Kind kind);

}  // namespace rsms::dds
