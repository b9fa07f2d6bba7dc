#pragma once
// The interim health component: the imperative shell around the window assessment (window_health.hpp). It owns
// a strand of the process's io_context; it counts the StereoCentroids records (acquisition) and the BladeState
// samples (estimation) handed to it, from the bus or directly by the components of the same process, and once
// per window judges each component over the window's records and publishes one HealthStatus per component
// (TRANSIENT_LOCAL: a late joiner sees the last state). `rsms run` and `rsms health` both use it.
// When it takes BladeState from the bus it also follows the liveliness of every BladeState writer (primary and
// backup estimation): a writer lost is published at once, with the writer named, and keeps estimation at least
// DEGRADED until as many writers are alive again (writer_liveliness.hpp).
#include <boost/asio/steady_timer.hpp>

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>

#include "health/window_health.hpp"
#include "health/writer_liveliness.hpp"
#include "platform/dds/participant.hpp"
#include "platform/dds/typed_reader.hpp"
#include "platform/dds/typed_writer.hpp"
#include "platform/runtime/runtime.hpp"
#include "rsms_idl/BladeStatePubSubTypes.h"
#include "rsms_idl/HealthStatusPubSubTypes.h"
#include "rsms_idl/StereoCentroidsPubSubTypes.h"

namespace rsms::health {

// Cumulative counts of what the component has been handed.
struct ComponentCounts {
  std::uint64_t records = 0;  // acquisition: StereoCentroids records; estimation: BladeState samples
  std::uint64_t valid = 0;    // estimation only
  std::uint64_t recovered = 0;
  std::uint64_t degraded = 0;
  std::uint64_t invalid = 0;
  std::uint64_t missing = 0;  // acquisition: incomplete records; estimation: MISSING samples
  std::uint64_t paired = 0;   // acquisition only: complete records
};

struct HealthComponentOptions {
  std::chrono::milliseconds window{1000};  // > 0
  WindowThresholds thresholds;
};

rsms::health_state::HealthState to_wire(HealthLevel level);

class HealthComponent {
 public:
  // Called on the component's strand after each HealthStatus it wrote (one per component per window).
  using Observer = std::function<void(const rsms::HealthStatus&)>;

  // Throws std::invalid_argument on a window <= 0 or degraded > failed thresholds; dds::DdsError from DDS.
  HealthComponent(platform::Strand strand, dds::DdsParticipant& participant, HealthComponentOptions options = {},
                  Observer observer = {});

  // Hand one record over from another component of this process; counted on this component's strand.
  void post(rsms::StereoCentroids record);
  void post(rsms::BladeState state);
  // Also take StereoCentroids and BladeState from the bus (health in its own process), and follow the
  // BladeState writers' liveliness. Reader callbacks only post to the strand. `on_bus_change` (optional) is
  // called on the strand with one line per change of a writer's liveliness, before the HealthStatus it causes.
  void subscribe(dds::DdsParticipant& participant, std::function<void(const std::string&)> on_bus_change = {});

  // Starts the window timer (the first HealthStatus one window from now); stop() cancels it. Both are posted
  // to the strand; `done` (optional) runs on the strand once the timer is cancelled.
  void start();
  void stop(std::function<void()> done = {});

  // Read on the strand, or after the io_context has stopped.
  const ComponentCounts& acquisition() const { return acquisition_; }
  const ComponentCounts& estimation() const { return estimation_; }
  std::uint64_t windows() const { return windows_; }
  std::uint64_t published() const { return published_; }
  const WriterLiveliness& blade_state_writers() const { return blade_state_writers_; }

 private:
  void schedule();
  void judge();
  void bus_event(const dds::BusEvent& event, const std::string& writer_name);
  WindowCounts acquisition_window() const;
  WindowCounts estimation_window() const;
  void publish(const char* component, const ComponentCounts& now, const Assessment& assessment,
               std::uint64_t records_in_window);

  platform::Strand strand_;
  HealthComponentOptions options_;
  Observer observer_;
  boost::asio::steady_timer timer_;
  dds::TypedWriter<HealthStatusPubSubType> writer_;
  std::unique_ptr<dds::TypedReader<StereoCentroidsPubSubType>> centroids_;
  std::unique_ptr<dds::TypedReader<BladeStatePubSubType>> states_;
  ComponentCounts acquisition_, estimation_;
  ComponentCounts acquisition_before_, estimation_before_;  // at the start of the window
  HealthLevel acquisition_level_ = HealthLevel::kOk, estimation_level_ = HealthLevel::kOk;  // last windows'
  WriterLiveliness blade_state_writers_{"BladeState"};
  std::function<void(const std::string&)> on_bus_change_;
  std::uint64_t seq_ = 0;
  std::uint64_t windows_ = 0;
  std::uint64_t published_ = 0;
  bool running_ = false;
};

}  // namespace rsms::health
