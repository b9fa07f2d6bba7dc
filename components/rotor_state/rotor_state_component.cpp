#include "components/rotor_state/rotor_state_component.hpp"

#include <boost/asio/post.hpp>

#include <chrono>

namespace rsms::rotor_state {

namespace {

std::int64_t steady_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

std::int64_t utc_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace

RotorStateComponent::RotorStateComponent(platform::Strand strand, dds::DdsParticipant& participant,
                                         RotorStateStage stage, Observer observer)
    : strand_(std::move(strand)),
      stage_(std::move(stage)),
      observer_(std::move(observer)),
      states_(participant, dds::kRotorStateTopic) {}

void RotorStateComponent::post(rsms::BladeState sample) {
  boost::asio::post(strand_, [this, s = std::move(sample), received = steady_now_ns()] { process(s, received); });
}

void RotorStateComponent::finish(std::function<void()> done) { boost::asio::post(strand_, std::move(done)); }

void RotorStateComponent::subscribe_to_blade_states(dds::DdsParticipant& participant) {
  // The DDS thread only hands the sample to the strand.
  blade_states_ = std::make_unique<dds::TypedReader<BladeStatePubSubType>>(
      participant, dds::kBladeStateTopic,
      dds::TypedReader<BladeStatePubSubType>::Handlers{[this](rsms::BladeState&& s) { post(std::move(s)); }, {}});
}

void RotorStateComponent::process(const rsms::BladeState& sample, std::int64_t received_ns) {
  if (sample.blade_id() != stage_.blade_id()) return;
  // The trigger's UTC: now in UTC less the trigger's age on the steady clock. Whether the host clock is synchronised
  // is the deployment's to say (a later slice); until then it is not claimed.
  const std::int64_t steady = steady_now_ns();
  const std::int64_t utc = utc_now_ns() - (steady - sample.trigger_time_ns());
  rsms::RotorState state = stage_.process(sample, utc, false);
  state.host_latency_ns(steady_now_ns() - received_ns);
  states_.write(state);
  ++written_;
  if (observer_) observer_(state);
}

}  // namespace rsms::rotor_state
