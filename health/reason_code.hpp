#pragma once
// The reason codes: one per cause a monitor reports, defined once here with its type (the level it gives) and
// its cause, like the event IDs of cFS HS (hs_eventids.h). An assessment carries the codes of its reasons (a
// set: on a tie worse_of joins them); an event is identified by its level and its codes, not by its wording,
// so that the health log's throttling and the publication on change do not depend on the text
// (health/docs/README.md, "Reason codes"). The numbers are stable: a code is never renumbered or reused.
#include <cstdint>

namespace rsms::health {

enum class ReasonCode : std::uint8_t {
  kWindowStale = 1,          // STALE (acquisition, estimation): fewer than min_records records in the window
  kWindowLoss = 2,           // DEGRADED/FAILED (acquisition, estimation): MISSING or INVALID share of the window
  kPingLate = 3,             // DEGRADED/FAILED (acquisition, estimation, health): a ping answered past warn/fatal
  kPingUnanswered = 4,       // DEGRADED/FAILED (acquisition, estimation, health): a ping unanswered past warn/fatal
  kFrameTimeout = 5,         // FAILED (camera): no frame for the frame timeout after a trigger it had to answer
  kCamerasSilent = 6,        // FAILED (both cameras): both silent past twice the frame timeout
  kTriggerTimeout = 7,       // STALE (trigger, and the cameras with it): no trigger for the trigger timeout
  kNoTriggerSinceStart = 8,  // STALE (trigger, and the cameras with it): no trigger since the start
  kFrameRateDeviation = 9,   // DEGRADED (camera): frame rate further than the tolerance from the trigger rate
  kFrameRateRange = 10,      // DEGRADED (camera): frame rate outside [min, max] over a full window
  kMissingFrames = 11,       // DEGRADED/FAILED (camera): share of the window's triggers without its frame
  kCrcRejects = 12,          // DEGRADED/FAILED (camera): share of its frames rejected by CRC
  kRecoveredShare = 13,      // DEGRADED/FAILED (estimation): share of the window's samples RECOVERED (7 of 8)
  kHostLatency = 14,         // DEGRADED/FAILED (estimation): worst BladeState host latency in the window
  kDeadlineMissed = 15,      // DEGRADED (acquisition, estimation): the subscriber's deadline missed, no data since
  kSamplesLost = 16,         // DEGRADED (acquisition, estimation): samples lost on the bus within a window
  kRedundancyLost = 17,      // DEGRADED (estimation): a BladeState writer lost, another still alive
  kNoWriterAlive = 18,       // FAILED (estimation): no BladeState writer alive (after some were)
  kExternalWatchdog = 19,    // DEGRADED (health): a stroke of the external watchdog failed
  kCountersStale = 20,       // STALE (cameras): the acquisition's counters not answered for the frame timeout
};
inline constexpr int kLastReasonCode = 20;

// The code's name as written above ("kFrameTimeout"); "?" for a number that is not a code.
constexpr const char* reason_code_name(ReasonCode code) {
  switch (code) {
    case ReasonCode::kWindowStale:
      return "kWindowStale";
    case ReasonCode::kWindowLoss:
      return "kWindowLoss";
    case ReasonCode::kPingLate:
      return "kPingLate";
    case ReasonCode::kPingUnanswered:
      return "kPingUnanswered";
    case ReasonCode::kFrameTimeout:
      return "kFrameTimeout";
    case ReasonCode::kCamerasSilent:
      return "kCamerasSilent";
    case ReasonCode::kTriggerTimeout:
      return "kTriggerTimeout";
    case ReasonCode::kNoTriggerSinceStart:
      return "kNoTriggerSinceStart";
    case ReasonCode::kFrameRateDeviation:
      return "kFrameRateDeviation";
    case ReasonCode::kFrameRateRange:
      return "kFrameRateRange";
    case ReasonCode::kMissingFrames:
      return "kMissingFrames";
    case ReasonCode::kCrcRejects:
      return "kCrcRejects";
    case ReasonCode::kRecoveredShare:
      return "kRecoveredShare";
    case ReasonCode::kHostLatency:
      return "kHostLatency";
    case ReasonCode::kDeadlineMissed:
      return "kDeadlineMissed";
    case ReasonCode::kSamplesLost:
      return "kSamplesLost";
    case ReasonCode::kRedundancyLost:
      return "kRedundancyLost";
    case ReasonCode::kNoWriterAlive:
      return "kNoWriterAlive";
    case ReasonCode::kExternalWatchdog:
      return "kExternalWatchdog";
    case ReasonCode::kCountersStale:
      return "kCountersStale";
  }
  return "?";
}

// The codes of an assessment's reasons: a set (the codes are below 32).
class ReasonCodes {
 public:
  constexpr ReasonCodes() = default;
  constexpr ReasonCodes(ReasonCode code)  // NOLINT(google-explicit-constructor): a code is a set of one
      : bits_(std::uint32_t{1} << static_cast<unsigned>(code)) {}
  constexpr ReasonCodes operator|(ReasonCodes other) const { return from_bits(bits_ | other.bits_); }
  constexpr bool contains(ReasonCode code) const { return (bits_ & ReasonCodes(code).bits_) != 0; }
  constexpr bool empty() const { return bits_ == 0; }
  constexpr std::uint32_t bits() const { return bits_; }
  friend constexpr bool operator==(ReasonCodes, ReasonCodes) = default;

 private:
  static constexpr ReasonCodes from_bits(std::uint32_t bits) {
    ReasonCodes c;
    c.bits_ = bits;
    return c;
  }
  std::uint32_t bits_ = 0;
};

}  // namespace rsms::health
