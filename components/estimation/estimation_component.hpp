#pragma once
// The estimation component: the imperative shell around the estimation stage. It owns a strand of the
// process's io_context and the DDS endpoints of estimation: it takes StereoCentroids (from the bus, or handed
// over directly by the acquisition component in the same process), runs the stage on its strand, and writes
// BladeState (exclusive ownership: primary or backup strength) and RotorHarmonics. It does nothing clever.
#include <functional>
#include <memory>
#include <optional>

#include "components/estimation/estimation_stage.hpp"
#include "platform/dds/participant.hpp"
#include "platform/dds/typed_reader.hpp"
#include "platform/dds/typed_writer.hpp"
#include "platform/runtime/runtime.hpp"
#include "rsms_idl/BladeStatePubSubTypes.h"
#include "rsms_idl/RotorHarmonicsPubSubTypes.h"
#include "rsms_idl/StereoCentroidsPubSubTypes.h"

namespace rsms::estimation {

enum class EstimationRole { kPrimary, kBackup };

// Exclusive-ownership strengths: the primary's stream wins while it is alive.
inline constexpr std::int32_t kPrimaryStrength = 20;
inline constexpr std::int32_t kBackupStrength = 10;

class EstimationComponent {
 public:
  // Called on the component's strand after each BladeState and each RotorHarmonics it wrote.
  struct Observers {
    std::function<void(const rsms::BladeState&)> on_state;
    std::function<void(const rsms::RotorHarmonics&)> on_harmonics;
  };

  EstimationComponent(platform::Strand strand, dds::DdsParticipant& participant, EstimationStage stage,
                      EstimationRole role, Observers observers = {});

  // Hands one sample over from another component of this process; processed on this component's strand.
  void post(rsms::StereoCentroids sample);
  // Also take StereoCentroids from the bus (estimation in its own process).
  void subscribe_to_centroids(dds::DdsParticipant& participant);
  // End of run: closes the open revolution and publishes its harmonics, then calls `done` (on the strand).
  void finish(std::function<void()> done = {});

  // Read on the strand, or after the io_context has stopped.
  const SampleCounters& counters() const { return stage_.counters(); }

 private:
  void process(const rsms::StereoCentroids& sample);
  void publish(const rsms::RotorHarmonics& harmonics);

  platform::Strand strand_;
  EstimationStage stage_;
  Observers observers_;
  dds::TypedWriter<BladeStatePubSubType> states_;
  dds::TypedWriter<RotorHarmonicsPubSubType> harmonics_;
  std::unique_ptr<dds::TypedReader<StereoCentroidsPubSubType>> centroids_;
};

}  // namespace rsms::estimation
