#pragma once
// The estimation stage of the data path on wire values: one StereoCentroids in, exactly one BladeState out
// (VALID, RECOVERED, DEGRADED, INVALID or MISSING, with its reason), and one RotorHarmonics per blade and revolution
// when the revolution closes. Pure: no DDS, no clock (the host time is an argument), no I/O. The estimation
// component (estimation_component.hpp) moves these values between the bus and this stage.
#include <cstdint>
#include <optional>
#include <vector>

#include "components/estimation/harmonics.hpp"
#include "components/estimation/monocular_estimator.hpp"
#include "components/estimation/sample_estimator.hpp"
#include "rsms_idl/BladeState.h"
#include "rsms_idl/RotorHarmonics.h"
#include "rsms_idl/StereoCentroids.h"

namespace rsms::estimation {

// Sample accounting: triggers = valid + recovered + degraded + invalid + missing, always (HLR-ACT-001).
struct SampleCounters {
  std::uint64_t triggers = 0, valid = 0, recovered = 0, degraded = 0, invalid = 0, missing = 0;
  std::uint64_t harmonics_published = 0, harmonics_undetermined = 0;
};

class EstimationStage {
 public:
  struct Output {
    rsms::BladeState state;
    std::optional<rsms::RotorHarmonics> harmonics;  // set when this sample closed a revolution
  };

  // `triggers_per_rev`: N, for the revolution bookkeeping and the harmonics (>= 3). The monocular estimator
  // (one camera lost: DEGRADED) is made from the stereo estimator's model, target and parameters.
  EstimationStage(SampleEstimator estimator, int triggers_per_rev, const MonocularParameters& monocular = {});

  // One trigger's centroids -> its BladeState: both frames -> the stereo estimate; exactly one camera's frame
  // -> the monocular estimate from that camera (DEGRADED, or INVALID with the reason); none -> MISSING. `host_time_ns`
  // is now on the same steady clock as in.frame_bytes_time_ns(), for the host latency. A revolution closes at its last
  // trigger (k = N-1) or when a later revolution starts; its harmonics come with the sample that closed it.
  Output process(const rsms::StereoCentroids& in, std::int64_t host_time_ns);

  // Closes the open revolution (end of run); nothing when none is open.
  std::optional<rsms::RotorHarmonics> flush();

  const SampleCounters& counters() const { return counters_; }

 private:
  struct OpenRevolution {
    std::uint16_t blade_id = 0;
    std::uint32_t revolution = 0;
    std::vector<AzimuthSample> usable;  // VALID / RECOVERED / DEGRADED samples
    std::int64_t first_time_ns = 0, last_time_ns = 0;
    int first_k = 0, last_k = 0;
  };
  rsms::RotorHarmonics close(const OpenRevolution& rev);
  void count(rsms::sample_status::SampleStatus status);

  SampleEstimator estimator_;
  MonocularEstimator monocular_;
  int triggers_per_rev_;
  std::optional<OpenRevolution> open_;
  struct ClosedRevolution {
    std::uint16_t blade_id = 0;
    std::uint32_t revolution = 0;
  };
  std::optional<ClosedRevolution> closed_;  // the revolution closed last
  std::uint64_t latest_seq_no_ = 0;         // the latest trigger seen
  SampleCounters counters_;
  std::vector<Blob> left_, right_;  // reused: no allocation per sample once warm
};

}  // namespace rsms::estimation
