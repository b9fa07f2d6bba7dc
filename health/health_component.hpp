#pragma once
// The health component: the imperative shell around the health assessment (health_assessor.hpp, which does all
// the judging). It reads the clock, owns a strand of the process's io_context and runs two loops on it:
//  - the window loop (window_health.hpp): once per window it judges acquisition (MISSING records) and
//    estimation (INVALID samples) over the window and publishes every HealthStatus it keeps (the periodic
//    publication; TRANSIENT_LOCAL: a late joiner sees the last state);
//  - the watchdog loop, every `tick`: the keyed pings of the watched strands and of its own (ping_watchdog.hpp),
//    the per-camera frame watchdogs and the trigger watchdog (arrival_watchdog.hpp), the per-camera and
//    estimation rate monitors over a sliding window (rate_monitors.hpp), the bus monitors (bus_monitor.hpp); a
//    HealthStatus whose state or reason (numbers aside) changed is published at once; the external watchdog
//    is stroked from here, only while every ping is answered within its fatal threshold.
// The HealthStatus it keeps: component "acquisition" and "estimation" (unit ""), "health" (its own loop), and
// units "camera-L", "camera-R" and "trigger" of "acquisition". In the acquisition's own process
// (Publication::kAcquisitionUnits) it publishes only those three units, under the component kAcquisitionSelf.
// It counts the StereoCentroids records (acquisition) and BladeState samples (estimation) handed to it, from the
// bus or directly by the components of the same process. When it takes BladeState from the bus it also follows
// the liveliness of every BladeState writer (writer_liveliness.hpp) and the bus's deadline-missed and
// sample-lost reports on BladeState and StereoCentroids, the writer named, and the acquisition's own reports of
// its units (kAcquisitionSelf), which its units camera-L, camera-R and trigger then follow.
#include <boost/asio/steady_timer.hpp>

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "health/external_watchdog.hpp"
#include "health/health_assessor.hpp"
#include "platform/dds/participant.hpp"
#include "platform/dds/typed_reader.hpp"
#include "platform/dds/typed_writer.hpp"
#include "platform/runtime/runtime.hpp"
#include "rsms_idl/BladeStatePubSubTypes.h"
#include "rsms_idl/HealthStatusPubSubTypes.h"
#include "rsms_idl/StereoCentroidsPubSubTypes.h"

namespace rsms::health {

// Takes a snapshot (on the acquisition's strand) and hands it to the callback, from any thread.
using AcquisitionReader = std::function<void(std::function<void(const AcquisitionSnapshot&)>)>;

rsms::health_state::HealthState to_wire(HealthLevel level);

class HealthComponent {
 public:
  // Called on the component's strand after each HealthStatus it wrote.
  using Observer = std::function<void(const rsms::HealthStatus&)>;
  // One line of the health log (a new event, an event's end with its count "(x12)", a repeat count), on the
  // strand.
  using EventLine = std::function<void(const std::string&)>;

  // Throws std::invalid_argument on a window <= 0, crossed thresholds (degraded above failed, warn above
  // fatal: the message names the keys and values), a timeout <= 0, or, when the process runs under a systemd
  // unit with WatchdogSec= (its external watchdog then, systemd_watchdog.hpp), a stroke period above half the
  // unit's interval; dds::DdsError from DDS.
  HealthComponent(platform::Strand strand, dds::DdsParticipant& participant, HealthComponentOptions options = {},
                  Observer observer = {});
  ~HealthComponent();
  HealthComponent(const HealthComponent&) = delete;
  HealthComponent& operator=(const HealthComponent&) = delete;

  // Hand one record over from another component of this process; counted on this component's strand.
  void post(rsms::StereoCentroids record);
  void post(rsms::BladeState state);
  // A snapshot of the acquisition's counters (any thread).
  void post(const AcquisitionSnapshot& snapshot);
  // Also take StereoCentroids and BladeState from the bus (health in its own process), and follow the
  // BladeState writers' liveliness and both topics' deadlines and lost samples. Also take the acquisition's own
  // HealthStatus of camera-L, camera-R and trigger (kAcquisitionSelf): while the last one of a unit was heard
  // within two of its windows (its window_ms) and records still come (one within the trigger timeout), that unit
  // is published as the acquisition reports it (counter from_acquisition 1), else from the records. Reader
  // callbacks only post to the strand. `on_bus_change` (optional) is called on the strand with one line per
  // change of a writer's liveliness, before the HealthStatus it causes.
  void subscribe(dds::DdsParticipant& participant, std::function<void(const std::string&)> on_bus_change = {});

  // Before start(). Ping `strand` (the strand of component "acquisition" or "estimation": the thresholds of
  // the options of that name; any other name takes the estimation's) every ping period; the delay of the
  // answer judges that component.
  void watch_strand(const std::string& component, platform::Strand strand);
  void watch_strand(const std::string& component, platform::Strand strand, PingThresholds thresholds);
  // Before start(). Read the acquisition's counters every tick (the per-camera frame watchdogs' and the trigger
  // watchdog's fast signal, and the CRC rejects); a read not answered is not repeated until it is.
  void watch_acquisition(AcquisitionReader reader);
  // Before start(). Stroked every stroke period from the watchdog loop while every ping is answered within
  // its fatal threshold. Replaces the systemd watchdog of a supervised process (systemd can drive a hardware
  // watchdog itself: RuntimeWatchdogSec= of systemd-system.conf).
  void set_external_watchdog(std::unique_ptr<ExternalWatchdog> watchdog);
  // Before start(). The health log's lines.
  void set_event_log(EventLine line);

  // Starts both loops (the first periodic HealthStatus one window from now); stop() cancels them. Both are
  // posted to the strand; `done` (optional) runs on the strand once the timers are cancelled.
  void start();
  void stop(std::function<void()> done = {});

  // Read on the strand, or after the io_context has stopped.
  const ComponentCounts& acquisition() const { return assessor_.acquisition(); }
  const ComponentCounts& estimation() const { return assessor_.estimation(); }
  std::uint64_t windows() const { return assessor_.windows(); }
  std::uint64_t published() const { return published_; }
  const WriterLiveliness& blade_state_writers() const { return assessor_.blade_state_writers(); }
  std::uint64_t strokes() const { return assessor_.strokes(); }
  const std::vector<PingWatchdog>& pings() const { return assessor_.pings(); }
  const BusMonitor& blade_state_bus() const { return assessor_.blade_state_bus(); }
  const BusMonitor& centroids_bus() const { return assessor_.centroids_bus(); }

 private:
  void schedule();
  void schedule_tick();
  void tick();
  void bus_event(const dds::BusEvent& event, const std::string& writer_name);
  void acquisition_report(const rsms::HealthStatus& h);
  // Logs the assessment's lines and writes the HealthStatus it publishes.
  void publish(const HealthAssessment& assessment);
  void log(const std::vector<std::string>& lines) const;

  platform::Strand strand_;
  HealthAssessor assessor_;
  Observer observer_;
  boost::asio::steady_timer timer_;
  boost::asio::steady_timer tick_timer_;
  dds::TypedWriter<HealthStatusPubSubType> writer_;
  std::unique_ptr<dds::TypedReader<StereoCentroidsPubSubType>> centroids_;
  std::unique_ptr<dds::TypedReader<BladeStatePubSubType>> states_;
  std::unique_ptr<dds::TypedReader<HealthStatusPubSubType>> acquisition_reports_;
  std::function<void(const std::string&)> on_bus_change_;
  EventLine event_line_;
  std::vector<platform::Strand> ping_strands_;  // [i] answers the assessor's ping i ([0] this strand)
  AcquisitionReader acquisition_reader_;
  std::unique_ptr<ExternalWatchdog> external_;
  PerUnit<std::uint64_t> seq_{};  // the next HealthStatus seq_no of each unit
  std::uint64_t published_ = 0;
  bool running_ = false;
};

}  // namespace rsms::health
