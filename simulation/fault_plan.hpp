#pragma once
// FaultPlan: the faults of a fault campaign (issue 7 item 6), read from a YAML file (ground side). Each fault
// has a kind, a start and a duration relative to the rig's start, and the parameters of its kind; the plan
// repeats with its period, so a campaign longer than one period replays every fault again (the long soak runs
// "with all faults active" this way). Pure: the file is parsed into values; what a fault does is applied by the
// virtual rig (projected_blob_source, simulated_camera, rotor_pulse_source) and by `rsms campaign`.
//
// File format (YAML read by platform/config; every key with its unit, default and bounds in simulation/docs/faults.md):
//   %YAML:1.0
//   period_s: 60
//   faults:
//     - name: left camera stalled
//       kind: camera_stall
//       camera: left
//       start_s: 4
//       duration_s: 1
//     - ...
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "simulation/image_renderer.hpp"
#include "simulation/rotor_model.hpp"

namespace rsms::simulation {

enum class FaultKind {
  kCameraStall,       // the camera makes its frames but sends none
  kCameraUnplug,      // the camera's pty closed; a new one behind the same path after the duration
  kByteCorruption,    // bits flipped in the camera's bytes at `rate` per byte
  kFrameDrops,        // frames not sent at `rate` per frame
  kSun,               // the paper's sunlight positions (§5.1.4): upper, middle or lower
  kSpuriousBlobs,     // a disk displaced or an extra blob, in one camera, at `rate` per sample
  kMissingDisk,       // one disk missing in one camera, at `rate` per sample
  kRpmStep,           // rotor speed steps to `rpm_percent` of nominal, and back at the end
  kRpmRamp,           // ramps to `rpm_percent` over the first half of the duration, back over the second
  kLostPulses,        // the 1/rev pulse is not delivered
  kEstimationKilled,  // the estimation process SIGKILLed (with or without a backup): a process-level phase
  kNetworkPartition,  // a link of the multi-host network down, then up: a process-level phase
};
std::string_view fault_kind_name(FaultKind kind);  // the file's spelling, e.g. "camera_stall"
std::optional<FaultKind> parse_fault_kind(std::string_view text);
// True for faults the in-process virtual rig injects; false for the process-level ones.
bool is_rig_fault(FaultKind kind);

struct Fault {
  std::string name;  // unique in the plan
  FaultKind kind = FaultKind::kCameraStall;
  double start_s = 0.0;     // from the rig's start, s
  double duration_s = 1.0;  // s
  int camera = 0;           // 0 left, 1 right (camera faults)
  double rate = 1.0;        // per byte (corruption), per frame (drops) or per sample (blob faults)
  SunPosition sun = SunPosition::kNone;
  double rpm_percent = 100.0;  // rpm faults, of the nominal speed
  bool with_backup = false;    // estimation_killed: a backup estimation is running
  // The campaign may skip it (it cannot always be injected, e.g. the network partition needs root): when it is
  // not injected the report says so and the campaign is not complete, but it still passes. Not optional (the
  // default), a fault that was not injected fails the campaign.
  bool optional = false;
  double end_s() const { return start_s + duration_s; }
};

struct FaultPlan {
  double period_s = 0.0;  // the plan repeats every period_s (>= the last fault's end)
  std::vector<Fault> faults;
};

// Reads and validates `path`; throws config::ConfigError naming the file, the key (faults[i].key), the
// value and the bound. Faults of one kind that change the rotor speed must not overlap.
FaultPlan load_fault_plan(const std::string& path);

// The shipped plan with every fault (share/rsms/simulation/fault_campaign.yaml, found beside the executable:
// platform/runtime/data_paths.hpp): the default of `rsms campaign --faults`.
std::string default_fault_plan_path();

// One occurrence of a fault: the n-th repetition of plan.faults[index].
struct FaultOccurrence {
  std::size_t index = 0;
  std::uint64_t repetition = 0;
  double start_s = 0.0, end_s = 0.0;
};
// Every occurrence that starts before `until_s`, in order of start.
std::vector<FaultOccurrence> occurrences_until(const FaultPlan& plan, double until_s);

// The blob-level faults active at `t_s` (for ProjectedBlobSource): the most recent of each kind wins.
struct ActiveBlobFaults {
  const Fault* spurious = nullptr;
  const Fault* missing = nullptr;
  const Fault* sun = nullptr;
};
ActiveBlobFaults blob_faults_at(const FaultPlan& plan, double t_s);

// The rotor speed over the first `until_s` seconds: nominal, with every rpm step and ramp of the plan.
RotorSpeedProfile speed_profile(const FaultPlan& plan, double nominal_rpm, double until_s);

}  // namespace rsms::simulation
