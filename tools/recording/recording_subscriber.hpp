#pragma once
// The recorder's DDS side: one participant with a reader on every RSMS topic (SessionConfiguration included,
// TRANSIENT_LOCAL, so a recorder started late still stores how the session was configured). The readers'
// handlers run on Fast DDS threads and only stamp the arrival time and offer the sample to the Recorder's
// queue (recorder.hpp); all SQLite work happens on the Recorder's writer thread.
#include <array>
#include <memory>

#include "platform/dds/participant.hpp"
#include "platform/dds/typed_reader.hpp"
#include "tools/recording/recorder.hpp"

namespace rsms::recording {

class RecordingSubscriber {
 public:
  // Throws dds::DdsError when the participant or a reader cannot be created.
  RecordingSubscriber(const dds::ParticipantOptions& options, Recorder& recorder);
  ~RecordingSubscriber();  // readers first, then the participant (DDS-NOTES: teardown order)
  RecordingSubscriber(const RecordingSubscriber&) = delete;
  RecordingSubscriber& operator=(const RecordingSubscriber&) = delete;

  // Writers currently matched per topic (index: Topic).
  std::array<int, kTopicCount> matched_writers() const;

 private:
  dds::DdsParticipant participant_;  // declared first: destroyed last
  std::unique_ptr<dds::TypedReader<rsms::StereoCentroidsPubSubType>> centroids_;
  std::unique_ptr<dds::TypedReader<rsms::BladeStatePubSubType>> blade_state_;
  std::unique_ptr<dds::TypedReader<rsms::RotorHarmonicsPubSubType>> harmonics_;
  std::unique_ptr<dds::TypedReader<rsms::HealthStatusPubSubType>> health_;
  std::unique_ptr<dds::TypedReader<rsms::SessionConfigurationPubSubType>> session_;
};

}  // namespace rsms::recording
