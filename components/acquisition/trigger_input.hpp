#pragma once
// What the host learns of each trigger the trigger generator (TG) fires, and the abstract source it comes from.
//
// Paper §4.2/§4: the TG fires N/rev from the measured 1/rev period and "the trigger signal is also recorded by
// the computer", so that the host knows when each image was really taken (the camera frames arrive over RS-422
// much later). A TriggerReport is that record. Where it comes from is a TriggerInput:
//  - the trigger-unit link (docs/trigger-link-icd.md): the TG sends one frame per trigger over a serial line (or
//    UDP on the bench); trigger_report_codec.hpp encodes and decodes it, LinkTriggerInput reads it from a serial
//    port or UDP socket, and reported_trigger.hpp turns each report into the acquisition's trigger;
//  - later, if an installation wires only the bare trigger pulse: a GPIO or modem-line (DCD/CTS) edge input,
//    which would fill revolution, k and counter by counting and time from the host's own edge time stamp.
// Whatever the source, the consumer sees the same value type in the order the TG fired the triggers.
#include <cstdint>
#include <functional>
#include <string>

namespace rsms::acquisition {

// TriggerReport::flags (ICD §4). Reserved bits are carried through unchanged.
inline constexpr std::uint8_t kTriggerFlagExtrapolated = 0x01;  // timed without this revolution's 1/rev pulse
inline constexpr std::uint8_t kTriggerFlagPulseLost = 0x02;     // no 1/rev pulse at all for this revolution yet
inline constexpr std::uint8_t kTriggerFlagRestart = 0x04;       // first report since the TG started: counter and
                                                                //   clock restarted, do not unwrap across it
inline constexpr std::uint8_t kTriggerFlagResumed = 0x08;       // first trigger after the TG stopped (too many lost
                                                                //   pulses) and measured afresh
inline constexpr std::uint8_t kTriggerFlagsDefined = 0x0F;

// One trigger as the TG reports it. All values are the TG's own: its revolution count, its trigger counter,
// its clock (microseconds since its power-up, wrapping), not the host's.
struct TriggerReport {
  std::uint32_t revolution = 0;       // the TG's revolution count (wraps at 2^32)
  std::uint8_t k = 0;                 // index within the revolution, 0..triggers_per_rev-1
  std::uint8_t triggers_per_rev = 1;  // N configured in the TG, 1..255
  std::uint32_t counter = 0;          // the TG's trigger count: +1 per trigger fired, wraps at 2^32
  std::uint32_t time_us = 0;          // TG clock at the trigger, microseconds, wraps every 2^32 us (71.58 min)
  std::uint32_t period_us = 0;        // the measured 1/rev period the revolution was timed with, microseconds
  std::uint8_t flags = 0;             // kTriggerFlag*
  friend bool operator==(const TriggerReport&, const TriggerReport&) = default;
};

// A source of trigger reports (one trigger unit). Implementations: the trigger-unit link reader (LinkTriggerInput);
// a GPIO/modem-line edge input (later). Threading is the implementation's: it calls the sink on its own strand,
// one report at a time, in firing order.
class TriggerInput {
 public:
  using Sink = std::function<void(const TriggerReport&)>;

  TriggerInput() = default;
  TriggerInput(const TriggerInput&) = delete;
  TriggerInput& operator=(const TriggerInput&) = delete;
  virtual ~TriggerInput() = default;

  // Starts delivering reports to `sink`.
  virtual void start(Sink sink) = 0;
  // Stops; the sink is not called after stop() returns.
  virtual void stop() = 0;
  // For logs and health: what it reads, e.g. "serial /dev/ttyS3 115200 8N1".
  virtual std::string describe() const = 0;
};

}  // namespace rsms::acquisition
