#include "health/acquisition_reader.hpp"

namespace rsms::health {

AcquisitionSnapshot snapshot_of(const acquisition::AcquisitionCounters& counters, std::chrono::nanoseconds time) {
  AcquisitionSnapshot s;
  s.time = time;
  s.triggers = counters.triggers;
  for (int c = 0; c < 2; ++c) {
    const auto& decoder = counters.camera[c].decoder;
    s.cameras[c].frames = decoder.frames_accepted;
    s.cameras[c].crc_rejects = decoder.bad_crc;
    s.cameras[c].rejects = decoder.frames_rejected();
  }
  return s;
}

AcquisitionReader acquisition_reader(acquisition::AcquisitionComponent& acquisition) {
  return [&acquisition](std::function<void(const AcquisitionSnapshot&)> hand_on) {
    acquisition.read_counters([hand_on = std::move(hand_on)](const acquisition::AcquisitionCounters& c) {
      hand_on(snapshot_of(c, acquisition::AcquisitionComponent::now()));
    });
  };
}

}  // namespace rsms::health
