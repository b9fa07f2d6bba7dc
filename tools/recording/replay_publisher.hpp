#pragma once
// `rsms replay`: republishes a recording on DDS with the recorded timing (the recorder's arrival times)
// scaled by a rate factor, or as fast as the readers take it. Every topic that has rows gets a writer with
// the topic's XML profile except for its history, which is KEEP_ALL: a write then waits for the readers
// instead of overwriting samples they have not acknowledged yet, so a fast replay loses nothing.
#include <array>
#include <chrono>
#include <cstdint>
#include <functional>

#include "platform/dds/participant.hpp"
#include "tools/recording/recording_reader.hpp"

namespace rsms::recording {

struct ReplayOptions {
  double rate_factor = 1.0;          // 2.0 plays twice as fast as recorded
  bool as_fast_as_possible = false;  // ignore the recorded timing
  int wait_readers = 0;              // before the first sample, wait until every writer has this many readers
  std::chrono::milliseconds wait_timeout{10000};  // bound on that wait and on the final acknowledgments
  std::function<bool()> stop_requested;           // polled between samples and while waiting (SIGINT)
  std::function<void(double elapsed_s, const std::array<std::uint64_t, kTopicCount>& published)> progress;
};

struct ReplayResult {
  std::array<std::uint64_t, kTopicCount> published{};
  std::array<std::uint64_t, kTopicCount> refused{};  // writes Fast DDS refused within the wait timeout
  bool readers_matched = true;                       // false: wait_readers not reached within wait_timeout
  bool all_acknowledged = true;                      // false: some reliable readers had not acknowledged at the end
  bool stopped = false;                              // stop_requested() ended it early
  double duration_s = 0.0;
};

// Throws RecordingError (file) or dds::DdsError (bus). Blocks until the replay is done.
ReplayResult replay_recording(RecordingReader& reader, dds::DdsParticipant& participant, const ReplayOptions& options);

}  // namespace rsms::recording
