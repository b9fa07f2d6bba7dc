#pragma once
// The decimation rule of the live view (`rsms view`): what of one blade's samples goes to the browser.
//
// Why a rule at all: at the top trigger rate (263 Hz per blade, five blades) a browser redrawing every sample
// falls behind; a strip chart about 1000 px wide over 30 s shows one pixel per 30 ms anyway. The rule keeps
// what an engineer reads off a strip chart: the envelope of each angle and where samples were unusable.
//
// The rule, per blade, with time buckets [m W, (m + 1) W) of the trigger time (W = bucket width):
//   - a bucket holding at most 2 samples passes through unchanged (at 35 Hz and W = 20 ms, every sample does);
//   - otherwise its usable samples (VALID, RECOVERED, DEGRADED) become at most two points: at the trigger time
//     of the first usable sample each angle's minimum over the bucket, at the time of the last each angle's
//     maximum (per-bucket min/max: the drawn envelope is the true one);
//   - a decimated point carries the worst usable status of its bucket (DEGRADED > RECOVERED > VALID), so a
//     marked sample stays marked, and the number of samples it stands for;
//   - unusable samples (INVALID, MISSING) are never values: each bucket holding any gives one gap point (angles
//     NaN, drawn as a break in the line) at the time of its first unusable sample, with that status.
// So a bucket gives at most 3 points. Points come out in time order.
#include <cstdint>
#include <span>
#include <vector>

#include "rsms_idl/BladeState.h"

namespace rsms::view {

using SampleStatus = rsms::sample_status::SampleStatus;

// One sample of one blade as the view needs it (angles in degrees; times on the host steady clock, ns).
struct ViewSample {
  std::uint16_t blade = 0;
  std::int64_t trigger_time_ns = 0;
  std::uint32_t revolution = 0;
  double azimuth_deg = 0;
  double lag_deg = 0, flap_deg = 0, pitch_deg = 0;
  SampleStatus status = rsms::sample_status::VALID;
  std::int64_t received_wall_ns = 0;  // when the view received it (UTC, ns; 0: unknown): the page's delay figure
};

// One point of a strip chart: a sample passed through, a bucket's minimum or maximum, or a gap (angles NaN).
struct ViewPoint {
  ViewSample sample;
  std::uint32_t represents = 1;  // how many samples of the bucket this point stands for
};

// True for the statuses whose angles may be shown (VALID, RECOVERED, DEGRADED).
bool is_usable(SampleStatus status);

// The rule above on `samples` (one blade, in trigger-time order). Precondition: bucket_ns > 0.
std::vector<ViewPoint> decimate(std::span<const ViewSample> samples, std::int64_t bucket_ns);

}  // namespace rsms::view
