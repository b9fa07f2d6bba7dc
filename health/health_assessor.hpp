#pragma once
// The health component's judgement, pure: what the component is handed (records, samples, the acquisition's
// counters, ping answers, bus reports, the acquisition's own reports) and `now` in; every unit's assessment
// (level, reason, counts, counters), whether it is to be published, and the health log's lines out. No clock,
// no thread, no DDS: the shell (health_component.hpp) reads the clock, runs the timers and writes HealthStatus;
// tests drive time by hand (`now += 5ms; assessor.tick(now)`).
#include <array>
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "health/arrival_watchdog.hpp"
#include "health/bus_monitor.hpp"
#include "health/event_log.hpp"
#include "health/health_parameters.hpp"
#include "health/ping_watchdog.hpp"
#include "health/rate_monitors.hpp"
#include "health/sliding_window.hpp"
#include "health/window_health.hpp"
#include "health/writer_liveliness.hpp"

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

// Defaults: the health table (health_parameters.hpp), the one declaration of each value.
struct WatchdogOptions {
  std::chrono::milliseconds tick{health_default_ms("watchdog_tick_s")};  // the watchdog loop's period
  // A ping to each strand at most this often.
  std::chrono::milliseconds ping_period{health_default_ms("ping_period_s")};
  PingThresholds acquisition_ping{health_default_ns("ping_acquisition_warn_s"),
                                  health_default_ns("ping_acquisition_fatal_s")};
  PingThresholds estimation_ping{health_default_ns("ping_estimation_warn_s"),
                                 health_default_ns("ping_estimation_fatal_s")};
  PingThresholds health_ping{health_default_ns("ping_health_warn_s"), health_default_ns("ping_health_fatal_s")};
  // 1.5 trigger periods at 35 Hz: a stall is reported within 2 trigger periods (57 ms) of the last frame.
  std::chrono::nanoseconds frame_timeout{health_default_ns("frame_timeout_s")};
  std::chrono::nanoseconds trigger_timeout{health_default_ns("trigger_timeout_s")};
  // The external watchdog's stroke period.
  std::chrono::milliseconds stroke_period{health_default_ms("external_watchdog_period_s")};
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
  std::chrono::milliseconds window{health_default_ms("window_s")};  // > 0; also the sliding-window monitors' span
  Publication publication = Publication::kAll;
  WindowThresholds thresholds;
  WatchdogOptions watchdogs;
  CameraThresholds cameras;
  EstimationThresholds estimation;
};

// One StereoCentroids record as the assessment sees it.
struct RecordArrival {
  bool complete = false;
  std::array<bool, 2> received{};    // camera L, camera R
  std::int64_t trigger_time_ns = 0;  // as the record carries them (host steady clock, or another host's)
  std::int64_t frame_time_ns = 0;
};

// A BladeState sample's status (rsms::sample_status on the wire).
enum class SampleStatus { kValid, kRecovered, kDegraded, kInvalid, kMissing };

// A report of the bus on a subscribed topic.
enum class BusTopic { kBladeState, kStereoCentroids };
struct BusReport {
  enum class Kind { kDeadlineMissed, kSampleLost, kLivelinessRecovered, kLivelinessLost, kWriterUnmatched };
  Kind kind = Kind::kDeadlineMissed;
  BusTopic topic = BusTopic::kBladeState;
  std::string writer;            // its GUID (empty when not known)
  std::string writer_name;       // its participant's name (empty when not known)
  std::uint64_t total_lost = 0;  // kSampleLost: the reader's total count
};

// The units the component judges, in the order they are published.
enum class Unit : std::uint8_t { kAcquisition, kEstimation, kHealth, kCameraL, kCameraR, kTrigger };
inline constexpr std::array<Unit, 6> kUnits{Unit::kAcquisition, Unit::kEstimation, Unit::kHealth,
                                            Unit::kCameraL,     Unit::kCameraR,    Unit::kTrigger};
// Camera 0 (L) or 1 (R).
constexpr Unit camera_unit(int camera) { return camera == 0 ? Unit::kCameraL : Unit::kCameraR; }
// camera-L, camera-R and trigger: the units the acquisition's own process also publishes (kAcquisitionSelf).
constexpr bool acquisition_unit(Unit u) { return u >= Unit::kCameraL; }
// "" for the components, "camera-L", "camera-R", "trigger" for the units.
const char* unit_name(Unit u);

// One value per unit, indexed by its name.
template <typename T>
class PerUnit {
 public:
  T& operator[](Unit u) { return values_[static_cast<std::size_t>(u)]; }
  const T& operator[](Unit u) const { return values_[static_cast<std::size_t>(u)]; }

 private:
  std::array<T, kUnits.size()> values_{};
};

// One unit's assessment, with what its HealthStatus carries.
struct UnitReport {
  Unit unit = Unit::kAcquisition;
  std::string component;  // "acquisition", "estimation", "health", or kAcquisitionSelf
  std::string name;       // unit_name(unit)
  Assessment assessment{HealthLevel::kOk, ""};
  ComponentCounts counts;  // triggers = valid + recovered + degraded + invalid + missing
  std::vector<std::pair<const char*, std::uint64_t>> counters;
  std::vector<std::string> log;  // the health log's lines of this publication, before it
};

// What one assessment publishes: the units to publish (changed, or all when periodic), in order, then lines of
// the health log not tied to a publication (the repeat counts at the end of a window).
struct HealthAssessment {
  std::chrono::nanoseconds time{0};  // the `now` it was made at (the HealthStatus time)
  std::vector<UnitReport> publish;
  std::vector<std::string> log;
};

// What a bus report changes: the health log's lines, and a line for a writer whose liveliness changed.
struct BusReportResult {
  std::vector<std::string> log;
  std::optional<std::string> liveliness_change;
};

class HealthAssessor {
 public:
  // Throws std::invalid_argument on a window <= 0, crossed thresholds (degraded above failed, warn above
  // fatal: the message names the keys and values) or a period <= 0.
  explicit HealthAssessor(HealthComponentOptions options);

  // Judge component `component` by the answers of the pings `ping_due` hands out for it (the health loop's own,
  // "health", is index 0). Returns the ping's index. Validates warn <= fatal.
  std::size_t watch_ping(const std::string& component, PingThresholds thresholds);

  // What the component is handed, each at `now` (host steady clock).
  void record(const RecordArrival& record, std::chrono::nanoseconds now);
  void sample(SampleStatus status, std::int64_t host_latency_ns, std::chrono::nanoseconds now);
  void snapshot(const AcquisitionSnapshot& s);  // at s.time
  BusReportResult bus_report(const BusReport& report, std::chrono::nanoseconds now);
  // The acquisition's own report (kAcquisitionSelf) of unit `unit_name`, published every `window` (0: unknown,
  // this component's window); held for two of them. False when `unit_name` is not one of its units.
  bool acquisition_report(const std::string& unit_name, const Assessment& reported, std::chrono::nanoseconds window,
                          std::chrono::nanoseconds now);
  // The acquisition's own reports are taken (the component subscribed): its units carry from_acquisition.
  void take_acquisition_reports() { takes_reports_ = true; }

  // The loops. start(): the first window begins. The pings to post now, (index, key). read_due(): whether to read
  // the acquisition's counters now (none outstanding; the read counts as posted). stroke_due(): whether to stroke
  // the external watchdog now (its period passed and every ping within its fatal threshold); stroked() its result.
  void start(std::chrono::nanoseconds now);
  std::vector<std::pair<std::size_t, std::uint64_t>> pings_due(std::chrono::nanoseconds now);
  void ping_answered(std::size_t index, std::uint64_t key, std::chrono::nanoseconds at);
  bool read_due(std::chrono::nanoseconds now);
  bool stroke_due(std::chrono::nanoseconds now);
  void stroked(bool ok, const std::string& error);

  // The watchdog loop's tick: the sliding windows advance, then every unit is assessed; the changed ones are to
  // be published.
  HealthAssessment tick(std::chrono::nanoseconds now);
  // The window loop: each component judged over the window, then every unit is to be published, then the
  // repeat counts of the health log.
  HealthAssessment close_window(std::chrono::nanoseconds now);
  // Every unit's assessment at `now`; the changed ones are to be published (or all when `periodic`). A unit never
  // published counts as OK, so nothing is published before the first window unless something is wrong.
  HealthAssessment assess(std::chrono::nanoseconds now, bool periodic = false);

  const HealthComponentOptions& options() const { return options_; }
  const ComponentCounts& acquisition() const { return acquisition_; }
  const ComponentCounts& estimation() const { return estimation_; }
  std::uint64_t windows() const { return windows_; }
  const WriterLiveliness& blade_state_writers() const { return blade_state_writers_; }
  std::uint64_t strokes() const { return strokes_; }
  const std::vector<PingWatchdog>& pings() const { return pings_; }
  const BusMonitor& blade_state_bus() const { return blade_state_bus_; }
  const BusMonitor& centroids_bus() const { return centroids_bus_; }

 private:
  struct CameraCounts {
    std::uint64_t triggers = 0, frames = 0, missing = 0, crc_rejects = 0;
  };
  struct EstimationCounts {
    std::uint64_t samples = 0, recovered = 0;
  };
  // The acquisition's own last report of a unit, when heard and until when it holds.
  struct Report {
    Assessment assessment{HealthLevel::kOk, ""};
    std::chrono::nanoseconds valid_until{0};
    bool heard = false;
  };

  WindowCounts acquisition_window() const;
  WindowCounts estimation_window() const;
  Assessment ping_assessment(const std::string& component, std::chrono::nanoseconds now) const;
  Assessment camera_stall(int camera, std::chrono::nanoseconds now) const;
  void assess_acquisition(UnitReport& r, std::chrono::nanoseconds now) const;
  void assess_estimation_unit(UnitReport& r, std::chrono::nanoseconds now);
  void assess_health(UnitReport& r, std::chrono::nanoseconds now);
  void assess_trigger(UnitReport& r, std::chrono::nanoseconds now) const;
  void assess_camera_unit(int camera, UnitReport& r, const Assessment& trigger, std::chrono::nanoseconds now);
  // The acquisition's own report of `r`'s unit in place of its own verdict, when it is to be followed.
  void follow(UnitReport& r, bool records_come, std::chrono::nanoseconds now) const;

  HealthComponentOptions options_;
  PerUnit<Report> reports_;      // for the acquisition units
  PerUnit<EventKey> published_;  // each unit's event as last published (never published: OK)
  ComponentCounts acquisition_, estimation_;
  ComponentCounts acquisition_before_, estimation_before_;  // at the start of the window
  HealthLevel acquisition_level_ = HealthLevel::kOk, estimation_level_ = HealthLevel::kOk;  // last windows'
  Assessment acquisition_window_{HealthLevel::kOk, ""}, estimation_window_{HealthLevel::kOk, ""};
  std::uint64_t acquisition_window_records_ = 0, estimation_window_records_ = 0;
  WriterLiveliness blade_state_writers_{"BladeState"};
  EventLog event_log_;
  bool takes_reports_ = false;

  // Watchdogs.
  std::vector<PingWatchdog> pings_;  // [0] the health loop's own
  bool read_outstanding_ = false;
  std::chrono::nanoseconds read_posted_{0};
  std::optional<AcquisitionSnapshot> last_snapshot_;
  ArrivalWatchdog trigger_watchdog_;
  std::array<ArrivalWatchdog, 2> camera_watchdogs_;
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

  std::chrono::nanoseconds started_at_{0};
  std::optional<std::chrono::nanoseconds> first_trigger_at_;  // the first trigger (or record) seen
  std::optional<std::chrono::nanoseconds> last_record_at_;    // when the last StereoCentroids record was handled
  std::uint64_t windows_ = 0;
};

}  // namespace rsms::health
