#pragma once
// What the links share: the consumer callbacks, their state and counters.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <string>

namespace rsms::platform {

enum class LinkState {
  kClosed,  // not started, or stopped
  kOpen,    // device or socket open, reading
  kDown,    // lost or not openable; retrying on a timer
};
const char* to_string(LinkState state);

// Called on the link's strand with the bytes of one read; the span is valid only during the call.
using DataHandler = std::function<void(std::span<const std::byte>)>;
// Called on the link's strand when the state changes; `detail` says why (device path and system error).
using StateHandler = std::function<void(LinkState, const std::string& detail)>;

struct LinkCounters {
  std::uint64_t bytes = 0;
  std::uint64_t reads = 0;          // completed reads (serial) or datagrams (UDP) delivered
  std::uint64_t opens = 0;          // successful opens (the first one and every reconnect)
  std::uint64_t open_failures = 0;  // failed open attempts
  std::uint64_t losses = 0;         // read errors / end of file that closed an open link
  std::uint64_t oversize = 0;       // UDP: datagrams larger than the buffer, dropped
};

}  // namespace rsms::platform
