#pragma once
// AcquisitionAudit: checks what the acquisition published against what the simulated cameras sent (ground
// side; the acquisition itself never sees this truth).
//
// For every StereoCentroids and camera:
//  - a received part must be a frame the camera sent intact (status kSent, no bit flipped) with exactly the
//    blobs, frame counter and trigger index it encoded; anything else counts as a corrupted frame accepted;
//  - a part not received is a lost frame, and is classified at trigger level (docs/simulated-cameras.md):
//      rejected      = the camera had written the frame's bytes into the link, and the host did not accept
//                      it (the decoder rejected the damaged bytes, or the assembler discarded it: late or
//                      wrong trigger index);
//      never_arrived = the camera never put the frame on the link (dropped, stalled, unplugged, overrun,
//                      or lost unread in the pty at an unplug).
//    So lost = rejected + never_arrived by construction, and accepted + lost = samples per camera.
// It also checks that every seq no is published exactly once. Memory is bounded (no per-trigger history).
#include <array>
#include <cstdint>
#include <set>

#include "rsms_idl/StereoCentroids.h"
#include "simulation/simulated_camera.hpp"

namespace rsms::simulation {

struct CameraAuditCounters {
  std::uint64_t accepted = 0;            // parts received
  std::uint64_t verified = 0;            // of those, identical to an intact frame the camera sent
  std::uint64_t corrupted_accepted = 0;  // of those, a frame sent damaged, not sent at all, or different
  std::uint64_t unverifiable = 0;        // of those, no longer in the camera's log ring (must stay 0)
  std::uint64_t lost = 0;                // parts not received
  std::uint64_t lost_rejected = 0;       // of those, sent on the link and not accepted
  std::uint64_t lost_never_arrived = 0;  // of those, never put on the link
};

struct AuditCounters {
  std::uint64_t samples = 0, paired = 0, missing = 0;
  std::uint64_t duplicate_seq = 0;  // a seq no published twice
  std::uint64_t next_seq = 0;       // all seq nos below this have been published
  std::uint64_t out_of_order = 0;   // samples published after a later seq no (allowed, up to the timeout)
  std::array<CameraAuditCounters, 2> camera{};
};

class AcquisitionAudit {
 public:
  // `first_counter`: each camera's frame counter at seq no 0 (its SimulatedCameraConfig::first_frame_counter).
  AcquisitionAudit(const SentFrameLog& left, const SentFrameLog& right,
                   std::array<std::uint32_t, 2> first_counter = {});
  void check(const rsms::StereoCentroids& sample);
  const AuditCounters& counters() const { return counters_; }
  // Seq nos between next_seq and the highest published that are still missing (must be 0 at the end).
  std::uint64_t gaps() const {
    return ahead_.size() > 0 ? *ahead_.rbegin() + 1 - counters_.next_seq - ahead_.size() : 0;
  }

 private:
  std::array<const SentFrameLog*, 2> logs_;
  std::array<std::uint32_t, 2> first_counter_;
  std::set<std::uint64_t> ahead_;  // published seq nos above next_seq (bounded by the assembler's window)
  AuditCounters counters_{};
};

}  // namespace rsms::simulation
