#include "tools/recording/recorded_blob_source.hpp"

#include <algorithm>

#include "tools/recording/recording_reader.hpp"
#include "tools/recording/sqlite_db.hpp"

namespace rsms::recording {

RecordedBlobSource::RecordedBlobSource(const std::string& recording_path, std::uint16_t blade_id) {
  RecordingReader reader(recording_path);
  auto samples = reader.all<rsms::StereoCentroids>();
  std::erase_if(samples, [&](const rsms::StereoCentroids& s) { return s.blade_id() != blade_id; });
  // Arrival order is not trigger order when a MISSING record is closed after later samples.
  std::stable_sort(samples.begin(), samples.end(), [](const rsms::StereoCentroids& a, const rsms::StereoCentroids& b) {
    return a.seq_no() < b.seq_no();
  });
  if (samples.empty()) {
    throw RecordingError(recording_path + ": no StereoCentroids of blade " + std::to_string(blade_id) +
                         " to feed the simulated cameras with");
  }
  frames_.reserve(samples.size());
  for (const rsms::StereoCentroids& s : samples) {
    std::array<Recorded, 2> f;
    for (int cam = 0; cam < 2; ++cam) {
      const rsms::CameraCentroids& c = cam == 0 ? s.left() : s.right();
      f[cam].received = c.received();
      f[cam].flags = c.frame_flags();
      const std::size_t n = std::min<std::size_t>(c.blobs().size(), acquisition::kMaxBlobs);
      for (std::size_t i = 0; i < n; ++i) {
        f[cam].blobs.push_back({c.blobs()[i].x_px(), c.blobs()[i].y_px(), c.blobs()[i].area_px()});
      }
    }
    frames_.push_back(std::move(f));
  }
}

void RecordedBlobSource::operator()(const acquisition::Trigger& trigger, std::uint8_t camera_id,
                                    acquisition::CameraFrame& frame) const {
  const Recorded& r = frames_[trigger.seq_no % frames_.size()][camera_id == 0 ? 0 : 1];
  frame.flags = r.received ? r.flags : std::uint8_t{0};
  frame.blob_count = r.received ? static_cast<std::uint8_t>(r.blobs.size()) : std::uint8_t{0};
  std::copy_n(r.blobs.begin(), frame.blob_count, frame.blobs.begin());
}

}  // namespace rsms::recording
