#include "tools/recording/recording_subscriber.hpp"

namespace rsms::recording {

namespace {

template <typename PubSubType>
std::unique_ptr<dds::TypedReader<PubSubType>> make_reader(dds::DdsParticipant& participant, const dds::TopicSpec& spec,
                                                          Recorder& recorder) {
  typename dds::TypedReader<PubSubType>::Handlers handlers;
  // On a DDS thread: stamp and hand over, nothing else.
  handlers.on_sample = [&recorder](typename PubSubType::type&& sample) {
    recorder.offer(Arrival{steady_now_ns(), RecordedSample(std::move(sample))});
  };
  return std::make_unique<dds::TypedReader<PubSubType>>(participant, spec, std::move(handlers));
}

}  // namespace

RecordingSubscriber::RecordingSubscriber(const dds::ParticipantOptions& options, Recorder& recorder)
    : participant_(options) {
  // Session configuration first: it is the context of everything after it.
  session_ = make_reader<rsms::SessionConfigurationPubSubType>(participant_, dds::kSessionConfigurationTopic, recorder);
  health_ = make_reader<rsms::HealthStatusPubSubType>(participant_, dds::kHealthStatusTopic, recorder);
  harmonics_ = make_reader<rsms::RotorHarmonicsPubSubType>(participant_, dds::kRotorHarmonicsTopic, recorder);
  blade_state_ = make_reader<rsms::BladeStatePubSubType>(participant_, dds::kBladeStateTopic, recorder);
  centroids_ = make_reader<rsms::StereoCentroidsPubSubType>(participant_, dds::kStereoCentroidsTopic, recorder);
}

RecordingSubscriber::~RecordingSubscriber() {
  centroids_.reset();
  blade_state_.reset();
  harmonics_.reset();
  health_.reset();
  session_.reset();
}

std::array<int, kTopicCount> RecordingSubscriber::matched_writers() const {
  std::array<int, kTopicCount> out{};
  out[static_cast<std::size_t>(Topic::kStereoCentroids)] = centroids_->matched_writers();
  out[static_cast<std::size_t>(Topic::kBladeState)] = blade_state_->matched_writers();
  out[static_cast<std::size_t>(Topic::kRotorHarmonics)] = harmonics_->matched_writers();
  out[static_cast<std::size_t>(Topic::kHealthStatus)] = health_->matched_writers();
  out[static_cast<std::size_t>(Topic::kSessionConfiguration)] = session_->matched_writers();
  return out;
}

}  // namespace rsms::recording
