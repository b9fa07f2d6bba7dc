#include "components/acquisition/stereo_assembler.hpp"

#include <algorithm>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace rsms::acquisition {

const char* to_string(MissingReason reason) {
  switch (reason) {
    case MissingReason::kNone:
      return "received";
    case MissingReason::kNeverArrived:
      return "no frame within the timeout";
    case MissingReason::kIndexMismatch:
      return "frame discarded: trigger index disagrees with the trigger";
    case MissingReason::kOverflow:
      return "forced out: too many samples pending";
    case MissingReason::kShutdown:
      return "acquisition stopped before the frame was due";
  }
  return "?";
}

std::string describe_reason(const StereoSample& s) {
  if (s.complete) return {};
  std::string out;
  if (s.left_reason != MissingReason::kNone) out += std::string("left: ") + to_string(s.left_reason);
  if (s.right_reason != MissingReason::kNone) {
    if (!out.empty()) out += "; ";
    out += std::string("right: ") + to_string(s.right_reason);
  }
  return out;
}

std::string validate(const AssemblerConfig& c) {
  std::ostringstream why;
  if (c.timeout <= std::chrono::nanoseconds::zero()) {
    why << "timeout = " << c.timeout.count() << " ns must be > 0";
  } else if (c.max_pending < 1 || c.max_pending > 100000) {
    why << "max_pending = " << c.max_pending << " is outside 1..100000";
  } else if (c.triggers_per_rev < 1 || c.triggers_per_rev > 255) {
    why << "triggers_per_rev = " << c.triggers_per_rev << " is outside 1..255";
  }
  return why.str();
}

StereoAssembler::StereoAssembler(AssemblerConfig config, Sink sink) : config_(config), sink_(std::move(sink)) {
  if (const std::string why = validate(config_); !why.empty()) {
    throw std::invalid_argument("AssemblerConfig: " + why);
  }
  slots_.resize(config_.max_pending);
}

std::optional<std::chrono::nanoseconds> StereoAssembler::next_deadline() const {
  for (std::uint64_t seq = oldest_seq_; seq < next_seq_; ++seq) {
    if (slot(seq).open) return slot(seq).deadline;
  }
  return std::nullopt;
}

void StereoAssembler::emit(Slot& s) {
  s.open = false;
  if (s.sample.complete) {
    ++counters_.complete;
  } else {
    ++counters_.missing;
  }
  for (int cam = 0; cam < 2; ++cam) {
    if (!(cam == 0 ? s.sample.left : s.sample.right).received) ++counters_.camera[cam].never_arrived;
  }
  sink_(s.sample);
}

void StereoAssembler::close_missing(Slot& s, MissingReason reason) {
  StereoSample& x = s.sample;
  for (auto [part, why] : {std::pair{&x.left, &x.left_reason}, std::pair{&x.right, &x.right_reason}}) {
    if (part->received) continue;
    // A frame discarded for a wrong trigger index is the more specific reason for a timeout.
    if (!(reason == MissingReason::kNeverArrived && *why == MissingReason::kIndexMismatch)) *why = reason;
  }
  x.complete = false;
  emit(s);
}

void StereoAssembler::drop_closed_front() {
  while (oldest_seq_ < next_seq_ && !slot(oldest_seq_).open) ++oldest_seq_;
}

void StereoAssembler::advance(std::chrono::nanoseconds now) {
  drop_closed_front();
  while (oldest_seq_ < next_seq_) {
    Slot& s = slot(oldest_seq_);
    if (s.open) {
      if (s.deadline > now) break;
      close_missing(s, MissingReason::kNeverArrived);
    }
    ++oldest_seq_;
  }
}

void StereoAssembler::close_all() {
  for (; oldest_seq_ < next_seq_; ++oldest_seq_) {
    Slot& s = slot(oldest_seq_);
    if (s.open) close_missing(s, MissingReason::kShutdown);
  }
}

void StereoAssembler::on_trigger(const Trigger& trigger) {
  if (!started_) {
    started_ = true;
    oldest_seq_ = next_seq_ = trigger.seq_no;
  } else if (trigger.seq_no != next_seq_) {
    ++counters_.seq_gaps;
    close_all();
    oldest_seq_ = next_seq_ = trigger.seq_no;
  }
  if (pending() == slots_.size()) {
    ++counters_.overflow;
    Slot& oldest = slot(oldest_seq_);
    if (oldest.open) close_missing(oldest, MissingReason::kOverflow);
    ++oldest_seq_;
    drop_closed_front();
  }
  ++counters_.triggers;
  Slot& s = slot(next_seq_);
  s.open = true;
  s.deadline = trigger.time + config_.timeout;
  StereoSample& x = s.sample;
  x.blade_id = config_.blade_id;
  x.seq_no = trigger.seq_no;
  x.revolution = trigger.revolution;
  x.k = trigger.k;
  x.triggers_per_rev = config_.triggers_per_rev;
  x.azimuth_deg = trigger.azimuth_deg;
  x.trigger_time = trigger.time;
  x.trigger_extrapolated = trigger.extrapolated;
  x.complete = false;
  x.left.received = x.right.received = false;
  x.left.blob_count = x.right.blob_count = 0;
  x.left_reason = x.right_reason = MissingReason::kNone;
  x.frame_bytes_time = std::chrono::nanoseconds::zero();
  ++next_seq_;
}

void StereoAssembler::on_frame(const CameraFrame& frame, std::chrono::nanoseconds now) {
  advance(now);
  if (frame.camera_id > 1) {
    ++counters_.unknown_camera;
    return;
  }
  const int cam = frame.camera_id;
  CameraCounters& cc = counters_.camera[cam];
  if (!started_) {
    ++cc.unexpected;
    return;
  }
  // Position relative to the oldest open sample, in the camera's 32-bit counter space.
  const std::uint32_t target = frame.frame_counter - config_.counter_offset[cam];
  const auto delta = static_cast<std::int32_t>(target - static_cast<std::uint32_t>(oldest_seq_));
  const auto seq_signed = static_cast<std::int64_t>(oldest_seq_) + delta;
  if (seq_signed >= static_cast<std::int64_t>(next_seq_)) {
    ++cc.unexpected;
    return;
  }
  const auto seq = static_cast<std::uint64_t>(seq_signed);
  // A closed sample stays in its slot until the slot is reused, so a frame for it can still be told apart:
  // a second copy of a frame that was merged (duplicate) or a frame after the timeout (late).
  if (seq_signed < 0 || slot(seq).sample.seq_no != seq) {
    ++cc.late;
    return;
  }
  Slot& s = slot(seq);
  CameraCentroids& part = cam == 0 ? s.sample.left : s.sample.right;
  if (!s.open) {
    ++(part.received ? cc.duplicate : cc.late);
    return;
  }
  if (frame.trigger_index != s.sample.k) {
    ++cc.mismatched;
    (cam == 0 ? s.sample.left_reason : s.sample.right_reason) = MissingReason::kIndexMismatch;
    return;
  }
  if (part.received) {
    ++cc.duplicate;
    return;
  }
  part.received = true;
  part.frame_counter = frame.frame_counter;
  part.flags = frame.flags;
  part.blob_count = frame.blob_count;
  std::copy_n(frame.blobs.begin(), frame.blob_count, part.blobs.begin());
  (cam == 0 ? s.sample.left_reason : s.sample.right_reason) = MissingReason::kNone;
  s.sample.frame_bytes_time = std::max(s.sample.frame_bytes_time, now);
  ++cc.accepted;
  if (s.sample.left.received && s.sample.right.received) {
    s.sample.complete = true;
    emit(s);
    drop_closed_front();
  }
}

}  // namespace rsms::acquisition
