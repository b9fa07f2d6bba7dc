#pragma once
// The trigger-unit link frame (docs/trigger-link-icd.md): encoder, streaming decoder, and the trigger
// generator's firmware model that emits one report per trigger.
//
// Frame = sync 0x14 0x6F | length 20 | type 0x01 | flags | N | k | revolution (u32) | counter (u32) |
//         time us (u32) | period us (u32) | CRC-16/IBM-3740 over everything before it.  Big-endian throughout.
// 25 bytes. The sync word is the complement of the camera link's 0xEB90, so neither decoder takes the other
// link's frames.
#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>

#include "components/acquisition/trigger_generator.hpp"
#include "components/acquisition/trigger_input.hpp"

namespace rsms::acquisition {

inline constexpr std::uint16_t kTriggerSyncWord = 0x146F;
inline constexpr std::uint8_t kTriggerReportType = 0x01;    // type/version 1: this layout
inline constexpr std::size_t kTriggerFramePrefixBytes = 3;  // sync word + length byte
inline constexpr std::size_t kTriggerBodyBytes = 20;        // type .. period: the length byte's only value
inline constexpr std::size_t kTriggerFrameBytes = kTriggerFramePrefixBytes + kTriggerBodyBytes + 2;  // 25

// Encodes `report` into `out`. Returns kTriggerFrameBytes, or 0 if `out` is smaller, triggers_per_rev is 0 or
// k >= triggers_per_rev (the decoder would refuse such a frame, so it is never sent).
std::size_t encode_trigger_report(const TriggerReport& report, std::span<std::byte> out) noexcept;

// What the decoder accepted and rejected, and why. Counters only grow (until reset_counters()).
// Each rejection consumes exactly one byte (the rejected sync word's first byte; the rest is hunted again), so
//   bytes_in == kTriggerFrameBytes * reports_accepted + frames_rejected() + garbage_bytes + buffered()
struct TriggerDecoderCounters {
  std::uint64_t bytes_in = 0;
  std::uint64_t reports_accepted = 0;
  std::uint64_t bad_crc = 0;        // a complete candidate frame whose CRC did not match
  std::uint64_t bad_length = 0;     // a length byte other than 20
  std::uint64_t bad_type = 0;       // CRC valid but a type byte other than kTriggerReportType
  std::uint64_t bad_index = 0;      // CRC valid but N = 0 or k >= N
  std::uint64_t truncated = 0;      // a frame cut short: the next frame started inside it, or flush() hit it
  std::uint64_t garbage_bytes = 0;  // bytes skipped outside any frame while hunting for a sync word
  std::uint64_t frames_rejected() const { return bad_crc + bad_length + bad_type + bad_index + truncated; }
};

// Streaming decoder for one trigger-unit link. Feed it bytes as they arrive, in any chunking; it calls the
// sink once per valid frame, in stream order, with a reference valid only during the call.
//
// Resynchronisation, as the camera link's FrameDecoder: after garbage or a rejected candidate it hunts again
// from the byte after the rejected sync word, so a real frame that starts inside garbage or inside a damaged
// frame is still found; a bad-CRC candidate inside which a valid frame starts is reclassified as truncated.
// Memory: one fixed buffer of two frames; nothing is allocated after construction.
class TriggerReportDecoder {
 public:
  using Sink = std::function<void(const TriggerReport&)>;

  explicit TriggerReportDecoder(Sink sink);

  // Consumes all of `bytes`. Bytes of an incomplete frame at the end are kept for the next call.
  void feed(std::span<const std::byte> bytes);

  // Declares the end of the stream (idle gap, link lost, end of file): a held partial frame is discarded and
  // counted as truncated (or as garbage if not even its length byte had arrived).
  void flush();

  const TriggerDecoderCounters& counters() const { return counters_; }
  void reset_counters() { counters_ = {}; }
  // Bytes held from an incomplete frame (0..kTriggerFrameBytes-1).
  std::size_t buffered() const { return used_; }

 private:
  // Hunts through buf_[0, used_); delivers or rejects every complete candidate; keeps a trailing partial one.
  void scan();
  // Validates a complete candidate at p (sync at p[0]) whose first byte is at stream offset `pos`.
  bool try_frame(const std::byte* p, std::uint64_t pos);
  void drop_front(std::size_t n);

  Sink sink_;
  TriggerReport scratch_{};
  std::array<std::byte, 2 * kTriggerFrameBytes> buf_{};
  std::size_t used_ = 0;
  std::uint64_t buf_pos_ = 0;  // stream offset of buf_[0]
  // The end of the last bad-CRC candidate while no frame has been accepted since (truncation reclassification).
  std::uint64_t last_bad_crc_end_ = 0;
  bool last_bad_crc_open_ = false;
  TriggerDecoderCounters counters_{};
};

// ---- The trigger unit's side: the TG firmware model ----------------------------------------------------------

struct TriggerUnitConfig {
  TriggerGeneratorConfig generator{};
  // The time (on the generator's time line) at which the TG clock reads 0: its power-up.
  std::chrono::nanoseconds clock_zero{0};
  // The counter of the first trigger after power-up (0 on the real TG; set to test the wrap).
  std::uint32_t first_counter = 0;
};

// One trigger as the generator issued it, and the report the TG sends for it.
struct FiredTrigger {
  Trigger trigger;
  TriggerReport report;
};

// The TG as firmware: the project's TriggerGenerator (unchanged) plus what the TG reports of each trigger on the
// trigger-unit link. Driven exactly like the generator (time injected, calls in non-decreasing time order):
// on a pulse at t call poll(t) until it returns nothing, then on_pulse(t); at next_event_time() call poll.
// Not in the virtual rig yet (issue 17 item 5: the emulator writes the encoded reports into a pseudo-terminal).
//
// Flags: EXTRAPOLATED is the generator's Trigger::extrapolated. PULSE_LOST: extrapolated and no 1/rev pulse has
// come for the trigger's revolution (a pulse that came displaced, an outlier, does not count as lost). RESTART:
// the first report after construction or restart(). RESUMED: the first trigger after the generator had stopped.
class TriggerUnitModel {
 public:
  explicit TriggerUnitModel(TriggerUnitConfig config = {});  // throws std::invalid_argument if invalid

  void on_pulse(std::chrono::nanoseconds t);
  std::optional<std::chrono::nanoseconds> next_event_time() const { return generator_.next_event_time(); }
  std::optional<FiredTrigger> poll(std::chrono::nanoseconds now);

  // A TG power cycle at `now`: a fresh generator, the clock reads 0 at `now`, the counter restarts at 0.
  void restart(std::chrono::nanoseconds now);

  const TriggerGenerator& generator() const { return generator_; }

 private:
  TriggerUnitConfig config_;
  TriggerGenerator generator_;
  std::chrono::nanoseconds clock_zero_;
  std::uint32_t counter_;
  bool restart_pending_ = true;
  std::uint64_t stops_seen_ = 0;
  bool have_revolution_ = false;
  std::uint32_t revolution_ = 0;    // of the last trigger
  bool current_has_pulse_ = false;  // the last trigger's revolution got a 1/rev pulse (real, late or displaced)
  bool next_has_pulse_ = false;     // a displaced pulse came for the revolution after it
};

// The TG clock reading at `t`: whole microseconds since `clock_zero` (rounded down), modulo 2^32.
std::uint32_t trigger_unit_clock_us(std::chrono::nanoseconds t, std::chrono::nanoseconds clock_zero) noexcept;

}  // namespace rsms::acquisition
