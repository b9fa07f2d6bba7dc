#include "components/estimation/estimation_component.hpp"

#include <boost/asio/post.hpp>

#include <chrono>

namespace rsms::estimation {

namespace {
std::int64_t steady_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}
}  // namespace

EstimationComponent::EstimationComponent(platform::Strand strand, dds::DdsParticipant& participant,
                                         EstimationStage stage, EstimationRole role, Observers observers)
    : strand_(std::move(strand)),
      stage_(std::move(stage)),
      observers_(std::move(observers)),
      states_(participant, dds::kBladeStateTopic,
              role == EstimationRole::kPrimary ? kPrimaryStrength : kBackupStrength),
      harmonics_(participant, dds::kRotorHarmonicsTopic) {}

void EstimationComponent::post(rsms::StereoCentroids sample) {
  boost::asio::post(strand_, [this, s = std::move(sample)] { process(s); });
}

void EstimationComponent::subscribe_to_centroids(dds::DdsParticipant& participant) {
  // The DDS thread only hands the sample to the strand.
  centroids_ = std::make_unique<dds::TypedReader<StereoCentroidsPubSubType>>(
      participant, dds::kStereoCentroidsTopic,
      dds::TypedReader<StereoCentroidsPubSubType>::Handlers{[this](rsms::StereoCentroids&& s) { post(std::move(s)); },
                                                            {}});
}

void EstimationComponent::process(const rsms::StereoCentroids& sample) {
  const auto out = stage_.process(sample, steady_now_ns());
  states_.write(out.state);
  if (observers_.on_state) observers_.on_state(out.state);
  if (out.harmonics) publish(*out.harmonics);
}

void EstimationComponent::publish(const rsms::RotorHarmonics& harmonics) {
  harmonics_.write(harmonics);
  if (observers_.on_harmonics) observers_.on_harmonics(harmonics);
}

void EstimationComponent::finish(std::function<void()> done) {
  boost::asio::post(strand_, [this, done = std::move(done)] {
    if (auto h = stage_.flush()) publish(*h);
    if (done) done();
  });
}

}  // namespace rsms::estimation
