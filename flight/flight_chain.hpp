#pragma once
// FlightChain: the airborne components of one role, composed from a loaded deployment file (issue 17 items 2 and 4;
// docs/README.md "rsms-flight runs the roles"). What each role holds:
//
//   all:         trigger link -> reported triggers -> every blade's acquisition (camera links) -> StereoCentroids
//                on the bus and straight to that blade's estimation -> BladeState, RotorHarmonics; health takes both
//   acquisition: the trigger link and every blade's acquisition; StereoCentroids on the bus
//   estimation:  every blade's estimation (primary or backup strength), StereoCentroids from the bus by blade id
//   health:      the health component on the bus (BladeState and StereoCentroids from it)
//
// The trigger input is a TriggerInput (LinkTriggerInput from the file's trigger link); its reports become triggers
// through the ReportedTriggerConverter (the link latency: one report's transmission at the link's baud rate) and
// each one is handed to every blade's acquisition, which opens one sample per trigger. Nothing here reads a file
// after construction; the calibration and target files are loaded by the constructor (a bad one throws there,
// naming the file, the key and the value).
//
// Threading: the components live on strands of `runtime`; start() and stop() may be called from any thread.
// Lifetime: stop(done), let the runtime run until `done` has been called, then destroy.
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <vector>

#include "components/acquisition/acquisition_component.hpp"
#include "components/acquisition/link_trigger_input.hpp"
#include "components/acquisition/reported_trigger.hpp"
#include "components/estimation/estimation_component.hpp"
#include "flight/deployment_config.hpp"
#include "health/health_component.hpp"
#include "platform/dds/participant.hpp"
#include "platform/dds/typed_reader.hpp"
#include "platform/dds/typed_writer.hpp"
#include "platform/runtime/runtime.hpp"
#include "rsms_idl/StereoCentroidsPubSubTypes.h"

namespace rsms::deployment {

// What the chain did, for the summary line (read after stop's `done`).
struct FlightCounters {
  acquisition::ReportedTriggerCounters reported;              // the trigger unit's reports and the triggers they gave
  acquisition::TriggerInputCounters trigger_link;             // the trigger link's decoder and link state
  std::vector<acquisition::AcquisitionCounters> acquisition;  // per blade (roles all, acquisition)
  std::vector<estimation::SampleCounters> estimation;         // per blade (roles all, estimation)
  std::uint64_t centroids_published = 0;
  std::uint64_t centroids_of_no_blade = 0;  // estimation role: StereoCentroids of a blade not in the file
};

class FlightChain {
 public:
  // `role` is the role to run (the file's, or the command line's). Throws config::ConfigError for a calibration
  // or target file that does not load, std::invalid_argument for a component configuration it refuses,
  // dds::DdsError from DDS.
  FlightChain(platform::Runtime& runtime, dds::DdsParticipant& participant, const DeploymentConfig& config, Role role);
  ~FlightChain();
  FlightChain(const FlightChain&) = delete;
  FlightChain& operator=(const FlightChain&) = delete;

  void start();
  // Stops the trigger input first (no new trigger), then every acquisition (open triggers end as one record each),
  // then the estimations (their open revolution's harmonics), then health; `done` at the end, on a strand.
  void stop(std::function<void()> done);

  // One line per blade and role for the log at start.
  std::string describe() const;
  // Only after stop's `done`.
  FlightCounters counters() const;

 private:
  struct Blade;
  void on_report(const acquisition::TriggerReport& report);
  void stop_acquisitions(std::size_t i, std::function<void()> done);
  void finish_estimations(std::size_t i, std::function<void()> done);

  platform::Runtime& runtime_;
  DeploymentConfig config_;
  Role role_;
  std::vector<std::unique_ptr<Blade>> blades_;
  std::unique_ptr<dds::TypedWriter<StereoCentroidsPubSubType>> centroids_writer_;
  std::unique_ptr<dds::TypedReader<StereoCentroidsPubSubType>> centroids_reader_;
  std::unique_ptr<health::HealthComponent> health_;
  std::unique_ptr<acquisition::LinkTriggerInput> trigger_input_;
  std::unique_ptr<acquisition::ReportedTriggerConverter> converter_;  // only on the trigger input's sink
  mutable std::mutex counters_mutex_;                                 // the counters the components' strands update
  std::uint64_t centroids_published_ = 0;
  std::uint64_t centroids_of_no_blade_ = 0;
};

}  // namespace rsms::deployment
