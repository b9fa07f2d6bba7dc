#pragma once
// Repeated identical events are counted, not re-logged: the health log's memory of what it said last per
// source. An event is identical to the previous one of its source when its level and its reason codes are
// (reason_code.hpp: "no frame for 43 ms" and "no frame for 86 ms" are both kFrameTimeout, the same event; so is
// "...; held DEGRADED until 0.50 % or less"). An event without codes (a report heard from another process: the
// codes do not cross the wire) is identified by its reason without the numbers. Pure: events in, lines out.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "health/window_health.hpp"

namespace rsms::health {

// The reason with every run of digits (and a decimal point inside one) replaced by '#': what stays the same
// while a condition lasts.
std::string reason_signature(const std::string& reason);

// What identifies an event: its level and reason codes, or (without codes) its reason without the numbers.
struct EventKey {
  HealthLevel level = HealthLevel::kOk;
  ReasonCodes codes;
  std::string signature;  // only when there are no codes
  friend bool operator==(const EventKey&, const EventKey&) = default;
};
EventKey event_key(const Assessment& a);

class EventLog {
 public:
  // An event of `source` (e.g. "acquisition/camera-L"). Returns the lines to log: the new event ("camera-L
  // FAILED: no frame for 43 ms"), preceded by the count of the one it ends when that one repeated ("... (x12)");
  // nothing for a repeat. An OK after a problem is logged ("camera-L OK"); an OK after OK is not. The count
  // is of every occurrence of the event so far.
  std::vector<std::string> record(const std::string& source, const Assessment& event);
  // An event without codes (identified by its reason without the numbers).
  std::vector<std::string> record(const std::string& source, HealthLevel level, const std::string& reason) {
    return record(source, Assessment{level, reason, {}});
  }
  // Lines for every non-OK event that repeated since it was last logged or flushed ("... (x12)").
  std::vector<std::string> flush();
  // How many times the current event of `source` occurred (0 when none recorded).
  std::uint64_t count(const std::string& source) const;

 private:
  struct Current {
    EventKey key;
    std::string text;            // the last occurrence as a line, for the count line
    std::uint64_t count = 0;     // occurrences in all
    std::uint64_t unlogged = 0;  // occurrences since the last line about it
  };
  static std::string line(const std::string& source, HealthLevel level, const std::string& reason);
  std::map<std::string, Current> current_;
};

}  // namespace rsms::health
