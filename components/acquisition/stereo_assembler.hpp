#pragma once
// StereoAssembler: pairs the left and right camera frames of each trigger; every trigger yields exactly one
// StereoSample, complete or MISSING (which camera, why). Pure logic with injected time.
//
// Rules (docs/camera-link-icd.md §8, docs/acquisition.md):
//  - on_trigger(t) opens a sample for t.seq_no with deadline t.time + timeout. Seq numbers must be
//    contiguous (the TriggerGenerator's are); a gap closes every open sample first (counted).
//  - on_frame(f, now) first closes every sample whose deadline is <= now (so a frame that arrives at or after
//    its deadline is late, never merged). It then maps f to the sample whose seq no is
//    (f.frame_counter - counter_offset[camera]) mod 2^32 and checks f.trigger_index == k. Frames that are
//    late, duplicated, mismatched (wrong k), for no issued trigger, or from an unknown camera id are
//    counted and discarded.
//  - A sample is emitted as soon as both frames are in (so outputs may leave seq order by up to the
//    timeout); a timed-out one is emitted by advance(now) or on_frame(), in seq order.
//  - Too many open samples (more than max_pending) force the oldest out as MISSING (kOverflow).
#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "components/acquisition/frame_codec.hpp"
#include "components/acquisition/trigger_generator.hpp"

namespace rsms::acquisition {

enum class MissingReason : std::uint8_t {
  kNone,           // the frame is there
  kNeverArrived,   // no frame for this trigger before the timeout
  kIndexMismatch,  // a frame with this trigger's counter came with another trigger index (discarded)
  kOverflow,       // forced out: more open samples than max_pending
  kShutdown,       // close_all() before the frame was due
};
const char* to_string(MissingReason reason);

// One camera's part of a sample; maps onto idl/StereoCentroids.idl CameraCentroids.
struct CameraCentroids {
  bool received = false;
  std::uint32_t frame_counter = 0;
  std::uint8_t flags = 0;  // the frame's flags byte, as sent (ICD §4)
  std::uint8_t blob_count = 0;
  std::array<FrameBlob, kMaxBlobs> blobs{};
  std::span<const FrameBlob> used_blobs() const { return {blobs.data(), blob_count}; }
};

// One trigger's record; maps field for field onto idl/StereoCentroids.idl StereoCentroids (LLR-ACQ-013).
// `reason` of the IDL is describe_reason(sample), built from the per-camera reasons.
struct StereoSample {
  std::uint16_t blade_id = 0;
  std::uint64_t seq_no = 0;
  std::uint32_t revolution = 0;
  std::uint16_t k = 0;
  std::uint16_t triggers_per_rev = 0;
  double azimuth_deg = 0.0;
  std::chrono::nanoseconds trigger_time{0};
  bool trigger_extrapolated = false;
  bool complete = false;
  CameraCentroids left;
  CameraCentroids right;
  MissingReason left_reason = MissingReason::kNone;
  MissingReason right_reason = MissingReason::kNone;
  std::chrono::nanoseconds frame_bytes_time{0};  // arrival of the later frame (0 if none arrived)
};

// "" when complete, else e.g. "right: no frame within the timeout".
std::string describe_reason(const StereoSample& sample);

struct AssemblerConfig {
  std::chrono::nanoseconds timeout{std::chrono::milliseconds(60)};  // ~2 trigger periods at 35 Hz
  std::uint16_t blade_id = 0;
  std::uint16_t triggers_per_rev = 7;
  std::array<std::uint32_t, 2> counter_offset{0, 0};  // camera frame counter at seq no 0 (left, right)
  std::size_t max_pending = 64;
};
std::string validate(const AssemblerConfig& config);

struct CameraCounters {
  std::uint64_t accepted = 0;       // frames merged into their sample
  std::uint64_t never_arrived = 0;  // closed samples without this camera's frame
  std::uint64_t late = 0;           // frames after their sample's deadline
  std::uint64_t duplicate = 0;      // a second frame for the same sample
  std::uint64_t mismatched = 0;     // right counter, wrong trigger index
  std::uint64_t unexpected = 0;     // counter of no trigger issued so far
};

struct AssemblerCounters {
  std::uint64_t triggers = 0;
  std::uint64_t complete = 0;
  std::uint64_t missing = 0;
  std::uint64_t overflow = 0;
  std::uint64_t seq_gaps = 0;
  std::uint64_t unknown_camera = 0;
  std::array<CameraCounters, 2> camera{};  // [0] left, [1] right
};

class StereoAssembler {
 public:
  using Sink = std::function<void(const StereoSample&)>;
  StereoAssembler(AssemblerConfig config, Sink sink);  // throws std::invalid_argument if config is invalid

  void on_trigger(const Trigger& trigger);
  void on_frame(const CameraFrame& frame, std::chrono::nanoseconds now);
  void advance(std::chrono::nanoseconds now);  // closes every sample whose deadline is <= now
  void close_all();                            // end of run: every open sample out as MISSING (kShutdown)

  // The earliest deadline of an open sample (for the shell's timer).
  std::optional<std::chrono::nanoseconds> next_deadline() const;
  std::size_t pending() const { return static_cast<std::size_t>(next_seq_ - oldest_seq_); }
  const AssemblerCounters& counters() const { return counters_; }

 private:
  struct Slot {
    bool open = false;
    std::chrono::nanoseconds deadline{0};
    StereoSample sample;
  };
  Slot& slot(std::uint64_t seq) { return slots_[seq % slots_.size()]; }
  const Slot& slot(std::uint64_t seq) const { return slots_[seq % slots_.size()]; }
  void close_missing(Slot& s, MissingReason reason);
  void emit(Slot& s);
  void drop_closed_front();

  AssemblerConfig config_;
  Sink sink_;
  std::vector<Slot> slots_;
  bool started_ = false;
  std::uint64_t oldest_seq_ = 0;  // oldest sample not yet known to be closed
  std::uint64_t next_seq_ = 0;    // seq no the next trigger must carry
  AssemblerCounters counters_{};
};

}  // namespace rsms::acquisition
