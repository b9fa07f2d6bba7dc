#pragma once
// RecordedBlobSource: the simulated smart cameras fed from a recording (issue 5 item 5: "from a recording").
// The StereoCentroids of the file are read once; for trigger seq no n, camera c sends exactly the blobs and
// flags camera c sent for the n-th recorded trigger (cyclically when the run is longer than the recording).
// A camera that delivered no frame for that recorded trigger sends a frame with no blobs. Ground side.
#include <cstdint>
#include <string>
#include <vector>

#include "components/acquisition/frame_codec.hpp"
#include "components/acquisition/trigger_generator.hpp"

namespace rsms::recording {

class RecordedBlobSource {
 public:
  // Throws RecordingError naming the file when it cannot be read or holds no StereoCentroids of `blade_id`.
  RecordedBlobSource(const std::string& recording_path, std::uint16_t blade_id);

  // The simulation::BlobSource signature.
  void operator()(const acquisition::Trigger& trigger, std::uint8_t camera_id, acquisition::CameraFrame& frame) const;

  std::size_t size() const { return frames_.size(); }  // recorded triggers

 private:
  struct Recorded {
    bool received = false;
    std::uint8_t flags = 0;
    std::vector<acquisition::FrameBlob> blobs;
  };
  std::vector<std::array<Recorded, 2>> frames_;  // in recorded seq no order
};

}  // namespace rsms::recording
