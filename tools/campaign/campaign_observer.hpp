#pragma once
// CampaignObserver: the fault campaign's judge (issue 7 item 6; ground side). It is told when each fault
// occurrence was injected and sees what the system reported: every BladeState (with its error against the
// rig's truth), every HealthStatus, the camera link changes and the RotorHarmonics. From those alone it
// decides, per fault, whether the system detected it, how fast, what became of the samples meanwhile, and
// whether the stream came back; and over the whole run whether any wrong number was marked usable and whether
// the counters add up. Pure: values and times in (seconds from the rig's start), a report out; no I/O.
//
// What counts as detection, per kind (the first such report after the injection, until 1 s after the end):
//  - camera faults (stall, unplug, corruption, drops): a HealthStatus not OK for that camera (unit
//    "camera-L"/"camera-R"), a link of that camera going down, or a sample whose reason names that camera
//    ("left: ..."/"right: ...");
//  - blob-level faults (spurious blobs, missing disks, sunlight): the record of a frame the fault damaged (the
//    rig's ground truth, on_damaged_frame) that came out RECOVERED, DEGRADED or INVALID; any other sample in the
//    fault's window is no evidence of it;
//  - rpm steps and ramps: a RotorHarmonics whose measured rpm is more than 2 % off nominal (the system tracks
//    the new speed);
//  - lost 1/rev pulses: a sample flagged trigger_extrapolated, or a HealthStatus not OK for the "trigger" unit;
//  - estimation killed: a HealthStatus of the estimation about its BladeState writers (the health component
//    follows their liveliness). The triggers between the kill and the first one answered after it get no
//    BladeState (without a backup until the restarted process answers, with one during the handover): they are
//    counted as lost with the process, never silently;
//  - network partition (the estimation computer's link down, then up): the same HealthStatus about the
//    BladeState writers, whose liveliness the partition cuts. The triggers from the partition until the first
//    one answered after the link is back get no BladeState (or only late ones): counted as lost in the
//    partition, never silently.
// A HealthStatus counts only when it names the fault's subject (a unit, the writers): a component may still be
// DEGRADED from an earlier fault.
// A fault that damaged nothing by the rig's ground truth (blob faults: no frame changed; camera faults: no frame
// of that camera stalled, lost at the unplug, corrupted or dropped) is NOTHING DAMAGED: never detected, whatever
// was reported meanwhile (it was not its doing), and no failure.
#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "rsms_idl/BladeState.h"
#include "rsms_idl/HealthStatus.h"
#include "rsms_idl/RotorHarmonics.h"
#include "simulation/fault_plan.hpp"

namespace rsms::campaign {

// An output not marked INVALID or MISSING further than this from the truth on any angle is wrong (HLR-ACC-001).
inline constexpr double kWrongThresholdDeg = 0.5;
// Effects are attributed to a fault until this long after its end (reconnects, the assembler's timeout).
inline constexpr double kSettleAfterFaultS = 1.0;
// A trigger's record leaves the acquisition at most the assembler's timeout (60 ms) after the trigger: the
// triggers of the last 100 ms before a kill may be inside the killed process.
inline constexpr double kInFlightAtKillS = 0.1;
// After an estimation kill or a network partition, BladeState must flow again within this long of the fault's
// end (a restart, a link back): the stream resumes by itself, or the run fails.
inline constexpr double kResumeWithinS = 5.0;

// A fault's verdict in the report: what became of it, over its occurrences.
inline constexpr const char* kDetected = "DETECTED";               // every occurrence that damaged something was
inline constexpr const char* kNotDetected = "NOT DETECTED";        // an occurrence damaged something, unreported
inline constexpr const char* kNotInjected = "NOT INJECTED";        // an occurrence was not injected (the reason)
inline constexpr const char* kNothingDamaged = "NOTHING DAMAGED";  // injected, and it changed no frame
inline constexpr const char* kNotScheduled = "NOT SCHEDULED";      // it starts after the end of the run

struct StatusCounts {
  std::uint64_t valid = 0, recovered = 0, degraded = 0, invalid = 0, missing = 0;
  std::uint64_t total() const { return valid + recovered + degraded + invalid + missing; }
};

// The rig's ground truth of the camera faults: per camera, its frames so far that were stalled, lost at an unplug
// (unplugged or lost in the cable), corrupted (a bit flipped) and dropped.
struct CameraDamage {
  std::uint64_t stalled = 0, unplugged = 0, corrupted = 0, dropped = 0;
};
using RigDamage = std::array<CameraDamage, 2>;

struct FaultResult {
  std::string name;
  std::string kind;
  bool optional = false;                    // the plan's `optional`: not injected, it does not fail the run
  std::string verdict;                      // kDetected, kNotDetected, kNotInjected, kNothingDamaged, kNotScheduled
  std::string not_injected_reason;          // why the campaign could not inject it (kNotInjected)
  std::uint64_t occurrences = 0;            // scheduled in the run
  std::uint64_t injected = 0;               // of those, injected
  std::uint64_t detected = 0;               // of those injected, detected
  std::uint64_t nothing_damaged = 0;        // of those injected, damaged nothing (not detected: nothing to detect)
  std::optional<double> time_to_detect_ms;  // the worst over the occurrences detected with a time
  std::string detected_by;                  // the first occurrence's first evidence
  std::uint64_t samples_affected = 0;       // not VALID, triggered from the start to kSettleAfterFaultS after
  StatusCounts during;                      // every sample triggered in that span, by status
  std::uint64_t frames_damaged = 0;         // blob-level and camera faults: frames the rig changed (ground truth)
  std::uint64_t lost_with_process = 0;      // estimation killed without a backup: triggers never answered
  std::uint64_t lost_in_partition = 0;      // network partition: triggers never answered
  std::optional<double> restored_after_ms;  // the worst: fault end -> the next VALID sample's trigger
  // Estimation killed or network partition: the worst time from the fault's end (restart, link up) to the first
  // BladeState that arrived after it (the stream resuming by itself).
  std::optional<double> resumed_after_ms;
  std::uint64_t not_resumed = 0;  // occurrences after which no BladeState came within kResumeWithinS
  std::string outcome;
};

struct CampaignReport {
  std::uint64_t samples = 0;  // BladeStates observed
  StatusCounts statuses;
  std::uint64_t wrong = 0;  // usable samples off by more than kWrongThresholdDeg
  double max_usable_error_deg = 0.0;
  std::uint64_t duplicates = 0;  // BladeStates for a seq no already answered with other values, or never triggered
  std::vector<std::string> duplicate_examples;  // the first 20 of them, with both answers, for the diagnosis
  // The same BladeState again, bit for bit: a writer taking the ownership over re-delivers a sample the previous
  // owner had already delivered (a restarted primary). Harmless to the numbers, reported, not counted twice.
  std::uint64_t repeated = 0;
  std::uint64_t lost_with_process = 0;  // triggers without a BladeState while no estimation process was alive
  std::uint64_t lost_in_partition = 0;  // triggers without a BladeState while the network was partitioned
  std::uint64_t not_resumed = 0;        // kills and partitions after which no BladeState came within kResumeWithinS
  std::uint64_t unaccounted = 0;        // triggers without a BladeState, and no fault explains it
  std::vector<double> unaccounted_trigger_s;  // the first 20 of them: their trigger times, for the diagnosis
  std::uint64_t triggers = 0;                 // as the trigger generator counted them (set by the shell)
  std::uint64_t records = 0;                  // records (StereoCentroids) as the acquisition counted them
  std::uint64_t records_seen = 0;             // records the judge was handed (on_trigger), its own count
  std::uint64_t records_incomplete = 0;       // records without both frames, as the acquisition counted them
  std::uint64_t records_incomplete_seen = 0;  // the same, as the judge saw them
  // Samples whose status contradicts their record: MISSING for a record with both frames, VALID or RECOVERED
  // (stereo) for a record without both.
  std::uint64_t inconsistent = 0;
  // counters_add_up: every check of independent counts held (the list says which did not, with the numbers).
  bool counters_add_up = false;
  std::vector<std::string> counter_mismatches;
  // Complete: every fault of the plan was scheduled within the run and injected at every occurrence.
  bool complete = false;
  std::vector<std::string> not_injected;   // names of the faults NOT INJECTED (optional ones included)
  std::vector<std::string> not_scheduled;  // names of the faults NOT SCHEDULED (the run ended before them)
  std::vector<FaultResult> faults;
};

// What the chain counted, each part on its own (the shell reads them at the end): the judge's report checks them
// against each other and against what it saw.
struct ChainCounts {
  std::uint64_t triggers = 0;            // the trigger generator's count of triggers issued
  std::uint64_t records = 0;             // the acquisition's count of records handed out (one per trigger)
  std::uint64_t records_incomplete = 0;  // of those, without both frames (the acquisition's count)
  std::uint64_t seq_in_order = 0;        // the acquisition audit's: every seq no below this was published
  std::uint64_t seq_duplicates = 0;      // the acquisition audit's: seq nos published twice
};

class CampaignObserver {
 public:
  // Every occurrence of `plan` that starts before `until_s` is expected.
  CampaignObserver(const simulation::FaultPlan& plan, double until_s, double nominal_rpm);

  const std::vector<simulation::FaultOccurrence>& occurrences() const { return occurrences_; }

  // Fault `fault_index` of the plan cannot be injected by this campaign (e.g. the partition without root): none
  // of its occurrences will be; the report says NOT INJECTED with `reason`.
  void not_injectable(std::size_t fault_index, const std::string& reason);

  // Occurrence i (index into occurrences()) was injected at t_s; `damage`: the rig's camera counts then (what a
  // camera fault damaged is their difference at the lift).
  void injected(std::size_t i, double t_s, const RigDamage& damage = {});
  // Occurrence i ended (was lifted) at t_s, with the rig's camera counts then.
  void lifted(std::size_t i, double t_s, const RigDamage& damage = {});
  // The end of the run lifts every occurrence still on (cut short by the run's end).
  void end_of_run(double t_s, const RigDamage& damage = {});
  // The rig changed `camera`'s frame of trigger `seq` (at trigger_s) by a blob-level fault (ground truth), before
  // any BladeState for it can arrive: it is the frame of the blob-level occurrences on at trigger_s.
  void on_damaged_frame(std::uint64_t seq, int camera, double trigger_s);

  // A trigger the acquisition closed (its StereoCentroids; `paired`: with both frames), before any BladeState for
  // it can arrive.
  void on_trigger(std::uint64_t seq, double trigger_s, bool paired);
  // A sample, triggered at trigger_s and observed at seen_s; error_deg = estimate - truth (lag, flap, pitch).
  void on_sample(const rsms::BladeState& s, double trigger_s, double seen_s, const std::array<double, 3>& error_deg);
  void on_health(const rsms::HealthStatus& h, double seen_s);
  void on_link(int camera, bool up, const std::string& detail, double seen_s);
  void on_harmonics(const rsms::RotorHarmonics& h, double seen_s);

  // The report, with the chain's own counts.
  CampaignReport report(const ChainCounts& chain) const;
  // The report against the judge's own view of the chain (`triggers` issued, each closed as one record, the
  // records it saw): for the progress lines and unit tests; the campaign's verdict uses the chain's counts.
  CampaignReport report(std::uint64_t triggers) const;

 private:
  struct Track {
    bool injected = false, lifted = false, detected = false;
    double injected_s = 0.0, lifted_s = 0.0;
    std::optional<double> detect_s;
    std::string evidence;
    std::uint64_t damaged_before = 0, damaged_after = 0;  // camera faults: the rig's count at injection and lift
    std::uint64_t frames_damaged = 0;                     // blob faults: on_damaged_frame in the occurrence
    StatusCounts during;
    std::optional<double> restored_s;
    std::optional<double> resumed_trigger_s;        // the first answered trigger at or after the injection
    std::optional<double> answered_after_lift_s;    // the first answered trigger at or after the lift
    std::optional<double> first_seen_after_lift_s;  // when the first sample after the lift arrived
    std::uint64_t lost = 0;                         // set by report(): triggers lost with the process or the network
  };
  void evidence(std::size_t i, double seen_s, const std::string& what);
  double run_end_s_ = -1.0;  // end_of_run()'s time; before it, the report judges no resumption
  bool open_for_evidence(const Track& t, std::size_t i, double seen_s) const;

  const simulation::FaultPlan& plan_;
  double nominal_rpm_;
  std::vector<std::string> not_injectable_;  // per fault of the plan: why it cannot be injected (empty: it can)
  std::vector<simulation::FaultOccurrence> occurrences_;
  std::vector<Track> tracks_;
  CampaignReport totals_;
  struct Pending {
    double trigger_s = 0.0;
    bool paired = false;
  };
  std::map<std::uint64_t, Pending> pending_;  // triggers not answered yet, by seq no
  struct Answer {
    std::uint64_t seq = 0;
    rsms::sample_status::SampleStatus status{};
    double lag = 0, flap = 0, pitch = 0;
    bool used = false;
  };
  std::map<std::uint64_t, unsigned> damaged_;  // seq nos of damaged frames not answered yet -> camera bits
  std::array<Answer, 256> recent_{};  // the last answers, by seq no modulo 256: repeats are told from duplicates
};

// "left" / "right" for camera 0 / 1, and the HealthStatus unit name of the camera.
const char* side_name(int camera);
const char* camera_unit(int camera);

}  // namespace rsms::campaign
