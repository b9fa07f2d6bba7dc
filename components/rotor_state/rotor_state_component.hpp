#pragma once
// The rotor-state component: the imperative shell around the rotor-state stage. It owns a strand of the process's
// io_context and the DDS endpoints: it takes the measured blade's BladeState from the bus, runs the stage on its
// strand and writes one RotorState per BladeState (the single-blade estimate). It reads the clocks (the trigger's
// UTC from the steady and system clocks, the host latency) and does nothing clever itself.
#include <functional>
#include <memory>

#include "components/rotor_state/rotor_state_stage.hpp"
#include "platform/dds/participant.hpp"
#include "platform/dds/typed_reader.hpp"
#include "platform/dds/typed_writer.hpp"
#include "platform/runtime/runtime.hpp"
#include "rsms_idl/BladeStatePubSubTypes.h"
#include "rsms_idl/RotorStatePubSubTypes.h"

namespace rsms::rotor_state {

class RotorStateComponent {
 public:
  // Called on the component's strand after each RotorState it wrote.
  using Observer = std::function<void(const rsms::RotorState&)>;

  RotorStateComponent(platform::Strand strand, dds::DdsParticipant& participant, RotorStateStage stage,
                      Observer observer = {});

  // Hands one BladeState over (from the bus or another component of this process); processed on the strand. A
  // BladeState of another blade than the stage's is not this component's and is dropped.
  void post(rsms::BladeState sample);
  // Take BladeState from the bus.
  void subscribe_to_blade_states(dds::DdsParticipant& participant);
  // End of run: `done` runs on the strand after every BladeState posted before this call has been written as its
  // RotorState (the strand keeps the order).
  void finish(std::function<void()> done);

  // Read on the strand, or after the io_context has stopped.
  std::uint64_t written() const noexcept { return written_; }
  const RotorStateStage& stage() const noexcept { return stage_; }

 private:
  void process(const rsms::BladeState& sample, std::int64_t received_ns);

  platform::Strand strand_;
  RotorStateStage stage_;
  Observer observer_;
  dds::TypedWriter<RotorStatePubSubType> states_;
  std::unique_ptr<dds::TypedReader<BladeStatePubSubType>> blade_states_;
  std::uint64_t written_ = 0;
};

}  // namespace rsms::rotor_state
