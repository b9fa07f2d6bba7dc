#pragma once
// `rsms replay --reprocess`: runs the recorded StereoCentroids through estimation again with the calibration
// and target stored in the recording's session table, and compares the result with the recorded BladeState
// (same blade_id and seq_no) bit for bit. Deterministic: each sample's estimate is a pure function of the
// sample (no clock, no randomness, no state carried between samples); the estimates are computed on several
// threads but compared, counted and digested in order of arrival, so the same file gives the same bits
// whatever the number of threads.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "components/estimation/sample_estimator.hpp"
#include "tools/recording/recording_reader.hpp"

namespace rsms::recording {

// The estimator's blobs from a recorded camera's blobs (float pixels widened to double, exactly).
std::vector<estimation::Blob> to_estimator_blobs(const std::vector<rsms::Blob>& blobs);
void to_estimator_blobs(const std::vector<rsms::Blob>& blobs, std::vector<estimation::Blob>& out);  // reuses out

// The estimator the session of `reader` was run with: the calibration and target texts of its session row
// (the first, when there are several with the same texts): calibration and target files, or the virtual rig's
// description and "pattern: X" as `rsms run` stores them. Throws RecordingError naming the file and the
// column when there is no session, the sessions disagree, or a text does not load.
estimation::SampleEstimator estimator_from_session(RecordingReader& reader);

struct ReprocessedSample {
  std::uint16_t blade_id = 0;
  std::uint64_t seq_no = 0;
  bool estimated = false;  // false: the sample was incomplete (a camera without a frame); not estimated
  estimation::SampleEstimate estimate;
};

struct ReprocessResult {
  std::uint64_t samples = 0;                 // StereoCentroids rows read
  std::uint64_t estimated = 0;               // complete samples run through the estimator
  std::uint64_t incomplete = 0;              // samples with a camera missing (the component's DEGRADED/MISSING path)
  std::array<std::uint64_t, 5> by_status{};  // of the estimated samples, index: estimation::SampleStatus
  // Against the recorded BladeState of the same blade and seq_no: status, and the three angles bit for bit
  // unless INVALID (whose angles must not be used; the estimation stage publishes NaN).
  std::uint64_t compared = 0;
  std::uint64_t identical = 0;
  std::uint64_t differing = 0;
  std::vector<std::string> first_differences;  // at most 5, for the message
  std::uint64_t digest = 0;  // FNV-1a over every estimate's status, angles, t, sigma, disks, dropped, residual
  std::vector<ReprocessedSample> results;  // filled when asked for
};

// `workers`: estimating threads (0: one per hardware thread); the result does not depend on it.
ReprocessResult reprocess_recording(RecordingReader& reader, bool keep_results, unsigned workers = 0);

// The digest step for one estimate (exposed so that tests and benchmarks can check it).
std::uint64_t digest_estimate(std::uint64_t digest, std::uint16_t blade_id, std::uint64_t seq_no,
                              const estimation::SampleEstimate& estimate);

}  // namespace rsms::recording
