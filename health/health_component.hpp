#pragma once
// The health component: the imperative shell around the health monitoring's pure parts. It owns a strand of
// the process's io_context and runs two loops on it:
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

#include <array>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "health/arrival_watchdog.hpp"
#include "health/bus_monitor.hpp"
#include "health/event_log.hpp"
#include "health/external_watchdog.hpp"
#include "health/ping_watchdog.hpp"
#include "health/rate_monitors.hpp"
#include "health/sliding_window.hpp"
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

// What one camera's channel has done so far, as the acquisition component counts it (cumulative).
struct CameraActivity {
  std::uint64_t frames = 0;       // valid frames decoded
  std::uint64_t crc_rejects = 0;  // frames rejected by their CRC
  std::uint64_t rejects = 0;      // frames rejected for any reason (CRC, length, count, truncated)
};
// A snapshot of the acquisition's counters taken on its strand at `time` (host steady clock): the fastest
// signal of frame and trigger arrival in the same process (a record of a lost frame closes only at the
// assembler timeout, 60 ms after its trigger).
struct AcquisitionSnapshot {
  std::chrono::nanoseconds time{0};
  std::uint64_t triggers = 0;  // triggers issued
  std::array<CameraActivity, 2> cameras{};
};
// Takes a snapshot (on the acquisition's strand) and hands it to the callback, from any thread.
using AcquisitionReader = std::function<void(std::function<void(const AcquisitionSnapshot&)>)>;

struct WatchdogOptions {
  std::chrono::milliseconds tick{5};          // the watchdog loop's period
  std::chrono::milliseconds ping_period{10};  // a ping to each strand at most this often
  PingThresholds acquisition_ping{std::chrono::milliseconds(20), std::chrono::milliseconds(100)};
  PingThresholds estimation_ping{std::chrono::milliseconds(50), std::chrono::milliseconds(200)};
  PingThresholds health_ping{std::chrono::milliseconds(20), std::chrono::milliseconds(100)};
  // 1.5 trigger periods at 35 Hz: a stall is reported within 2 trigger periods (57 ms) of the last frame.
  std::chrono::nanoseconds frame_timeout{std::chrono::microseconds(43000)};
  std::chrono::nanoseconds trigger_timeout{std::chrono::milliseconds(100)};
  std::chrono::milliseconds stroke_period{100};  // the external watchdog's stroke period
};

// The component name under which the acquisition's own process publishes the units it judges from the
// acquisition's counters (camera-L, camera-R, trigger): a subscriber tells that report from the one a health
// process derives from the StereoCentroids records ("acquisition/camera-L").
inline constexpr const char* kAcquisitionSelf = "acquisition-self";

// What the component publishes. kAll: every component and unit (rsms health, rsms run). kAcquisitionUnits: in the
// acquisition's own process (rsms acquisition --publish), only camera-L, camera-R and trigger, as kAcquisitionSelf,
// each with the counter window_ms (its periodic publication period).
enum class Publication { kAll, kAcquisitionUnits };

struct HealthComponentOptions {
  std::chrono::milliseconds window{1000};  // > 0; also the span of the sliding-window monitors
  Publication publication = Publication::kAll;
  WindowThresholds thresholds;
  WatchdogOptions watchdogs;
  CameraThresholds cameras;
  EstimationThresholds estimation;
};

rsms::health_state::HealthState to_wire(HealthLevel level);

class HealthComponent {
 public:
  // Called on the component's strand after each HealthStatus it wrote.
  using Observer = std::function<void(const rsms::HealthStatus&)>;
  // One line of the health log (a new event, an event's end with its count "(x12)", a repeat count), on the
  // strand.
  using EventLine = std::function<void(const std::string&)>;

  // Throws std::invalid_argument on a window <= 0, crossed thresholds (degraded above failed, warn above
  // fatal: the message names the keys and values) or a timeout <= 0; dds::DdsError from DDS.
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
  // its fatal threshold.
  void set_external_watchdog(std::unique_ptr<ExternalWatchdog> watchdog);
  // Before start(). The health log's lines.
  void set_event_log(EventLine line);

  // Starts both loops (the first periodic HealthStatus one window from now); stop() cancels them. Both are
  // posted to the strand; `done` (optional) runs on the strand once the timers are cancelled.
  void start();
  void stop(std::function<void()> done = {});

  // Read on the strand, or after the io_context has stopped.
  const ComponentCounts& acquisition() const { return acquisition_; }
  const ComponentCounts& estimation() const { return estimation_; }
  std::uint64_t windows() const { return windows_; }
  std::uint64_t published() const { return published_; }
  const WriterLiveliness& blade_state_writers() const { return blade_state_writers_; }
  std::uint64_t strokes() const { return strokes_; }
  const std::vector<PingWatchdog>& pings() const { return pings_; }
  const BusMonitor& blade_state_bus() const { return blade_state_bus_; }
  const BusMonitor& centroids_bus() const { return centroids_bus_; }

 private:
  struct Unit;
  struct CameraCounts {
    std::uint64_t triggers = 0, frames = 0, missing = 0, crc_rejects = 0;
  };
  struct EstimationCounts {
    std::uint64_t samples = 0, recovered = 0;
  };

  void schedule();
  void schedule_tick();
  void judge();
  void tick();
  void send_pings(std::chrono::nanoseconds now);
  void stroke(std::chrono::nanoseconds now);
  void count(const rsms::StereoCentroids& record, std::chrono::nanoseconds now);
  void snapshot(const AcquisitionSnapshot& s);
  void bus_event(const dds::BusEvent& event, const std::string& writer_name);
  void acquisition_report(const rsms::HealthStatus& h, std::chrono::nanoseconds now);
  // The acquisition's own report of unit `index` (3..5) in place of `own`, when it is to be followed.
  Assessment followed(std::size_t index, const Assessment& own, bool records_come, std::chrono::nanoseconds now);
  WindowCounts acquisition_window() const;
  WindowCounts estimation_window() const;
  Assessment ping_assessment(const std::string& component, std::chrono::nanoseconds now) const;
  Assessment camera_stall(int camera, std::chrono::nanoseconds now) const;
  // Every unit's assessment at `now`; published when changed, or all of them when `periodic`.
  void evaluate(std::chrono::nanoseconds now, bool periodic);
  void publish(Unit& unit, const Assessment& assessment, std::chrono::nanoseconds now);

  platform::Strand strand_;
  HealthComponentOptions options_;
  Observer observer_;
  boost::asio::steady_timer timer_;
  boost::asio::steady_timer tick_timer_;
  dds::TypedWriter<HealthStatusPubSubType> writer_;
  std::unique_ptr<dds::TypedReader<StereoCentroidsPubSubType>> centroids_;
  std::unique_ptr<dds::TypedReader<BladeStatePubSubType>> states_;
  std::unique_ptr<dds::TypedReader<HealthStatusPubSubType>> acquisition_reports_;
  // The acquisition's own last report of camera-L, camera-R and trigger, when heard and until when it holds.
  struct Report {
    Assessment assessment{HealthLevel::kOk, ""};
    std::chrono::nanoseconds valid_until{0};
    bool heard = false;
  };
  std::array<Report, 3> reports_{};
  ComponentCounts acquisition_, estimation_;
  ComponentCounts acquisition_before_, estimation_before_;  // at the start of the window
  HealthLevel acquisition_level_ = HealthLevel::kOk, estimation_level_ = HealthLevel::kOk;  // last windows'
  Assessment acquisition_window_{HealthLevel::kOk, ""}, estimation_window_{HealthLevel::kOk, ""};
  std::uint64_t acquisition_window_records_ = 0, estimation_window_records_ = 0;
  WriterLiveliness blade_state_writers_{"BladeState"};
  std::function<void(const std::string&)> on_bus_change_;
  EventLine event_line_;
  EventLog event_log_;

  // Watchdogs.
  std::vector<PingWatchdog> pings_;  // [0] the health loop's own
  std::vector<platform::Strand> ping_strands_;
  AcquisitionReader acquisition_reader_;
  bool read_outstanding_ = false;
  std::chrono::nanoseconds read_posted_{0};
  std::optional<AcquisitionSnapshot> last_snapshot_;
  ArrivalWatchdog trigger_watchdog_;
  std::array<ArrivalWatchdog, 2> camera_watchdogs_;
  std::unique_ptr<ExternalWatchdog> external_;
  std::chrono::nanoseconds last_stroke_{0};
  std::uint64_t strokes_ = 0;
  std::uint64_t stroke_failures_ = 0;
  std::string stroke_error_;
  BusMonitor blade_state_bus_, centroids_bus_;

  // Monitors over the sliding window.
  std::array<CameraCounts, 2> camera_counts_{};
  std::array<SlidingWindow<CameraCounts>, 2> camera_windows_;
  std::array<CameraLevels, 2> camera_levels_{};
  EstimationCounts estimation_counts_{};
  SlidingWindow<EstimationCounts> estimation_sliding_;
  EstimationLevels estimation_levels_{};
  double latency_max_ms_ = 0.0;  // the worst host latency since the last tick

  std::vector<std::unique_ptr<Unit>> units_;  // acquisition, estimation, health, camera-L, camera-R, trigger
  std::chrono::nanoseconds started_at_{0};
  std::optional<std::chrono::nanoseconds> first_trigger_at_;  // the first trigger (or record) seen
  std::optional<std::chrono::nanoseconds> last_record_at_;    // when the last StereoCentroids record was handled
  std::uint64_t windows_ = 0;
  std::uint64_t published_ = 0;
  bool running_ = false;
};

}  // namespace rsms::health
