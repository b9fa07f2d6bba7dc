#include "simulation/acquisition_audit.hpp"

namespace rsms::simulation {

AcquisitionAudit::AcquisitionAudit(const SentFrameLog& left, const SentFrameLog& right,
                                   std::array<std::uint32_t, 2> first_counter)
    : logs_{&left, &right}, first_counter_(first_counter) {}

namespace {
bool same_frame(const rsms::CameraCentroids& got, const acquisition::CameraFrame& sent, std::uint16_t k) {
  if (got.frame_counter() != sent.frame_counter || sent.trigger_index != k) return false;
  if (got.blobs().size() != sent.blob_count) return false;
  for (std::size_t i = 0; i < got.blobs().size(); ++i) {
    const auto& a = got.blobs()[i];
    const auto& b = sent.blobs[i];
    // Exact: both sides are the same 16-bit wire values converted to float.
    if (a.x_px() != b.x_px || a.y_px() != b.y_px || a.area_px() != b.area_px) return false;
  }
  return true;
}
}  // namespace

void AcquisitionAudit::check(const rsms::StereoCentroids& s) {
  ++counters_.samples;
  ++(s.complete() ? counters_.paired : counters_.missing);
  const std::uint64_t seq = s.seq_no();
  if (seq < counters_.next_seq || ahead_.count(seq) != 0) {
    ++counters_.duplicate_seq;
  } else {
    if (!ahead_.empty() && seq < *ahead_.rbegin()) ++counters_.out_of_order;
    ahead_.insert(seq);
    while (!ahead_.empty() && *ahead_.begin() == counters_.next_seq) {
      ahead_.erase(ahead_.begin());
      ++counters_.next_seq;
    }
  }
  for (int cam = 0; cam < 2; ++cam) {
    const rsms::CameraCentroids& part = cam == 0 ? s.left() : s.right();
    CameraAuditCounters& c = counters_.camera[cam];
    const auto counter = static_cast<std::uint32_t>(seq + first_counter_[cam]);
    const std::optional<SentFrame> sent = logs_[cam]->find(part.received() ? part.frame_counter() : counter);
    if (part.received()) {
      ++c.accepted;
      if (!sent) {
        ++c.unverifiable;
      } else if (sent->status != SentStatus::kSent || sent->corrupted || part.frame_counter() != counter ||
                 !same_frame(part, sent->frame, s.k())) {
        ++c.corrupted_accepted;
      } else {
        ++c.verified;
      }
    } else {
      ++c.lost;
      ++(sent && sent->status == SentStatus::kSent ? c.lost_rejected : c.lost_never_arrived);
    }
  }
}

}  // namespace rsms::simulation
