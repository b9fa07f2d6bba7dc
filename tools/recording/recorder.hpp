#pragma once
// The recorder's threading: DDS reader threads offer samples to a bounded queue (a short lock, never a wait
// for the disk) and one writer thread drains it into the RecordingWriter. When the queue is full the sample
// is dropped and counted per topic, so a stalled disk can never stall the DDS threads; the summary shows it.
#include <array>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "tools/recording/recording_writer.hpp"

namespace rsms::recording {

struct RecorderStats {
  std::array<std::uint64_t, kTopicCount> received{};  // offered by the DDS side
  std::array<std::uint64_t, kTopicCount> dropped{};   // refused because the queue was full
  std::array<std::uint64_t, kTopicCount> rows{};      // written to the file (committed or in the open batch)
  std::uint64_t commits = 0;
  std::size_t queued = 0;
  std::string error;  // the writer thread's failure, if it failed (it then stops writing)
};

class Recorder {
 public:
  static constexpr std::size_t kDefaultQueueCapacity = 65536;  // ~30 min of all topics at 35 Hz on a stall

  explicit Recorder(std::unique_ptr<RecordingWriter> writer, std::size_t queue_capacity = kDefaultQueueCapacity);
  ~Recorder();  // stop()
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  // Safe from any thread; never blocks on I/O. False when the sample was dropped (queue full or stopped).
  bool offer(Arrival&& arrival);

  // Writes what is queued, commits, marks the file closed and joins the writer thread. Idempotent.
  void stop();

  RecorderStats stats() const;

 private:
  void run();

  std::unique_ptr<RecordingWriter> writer_;
  const std::size_t capacity_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<Arrival> queue_;
  bool stopping_ = false;
  RecorderStats stats_;  // guarded by mutex_
  std::thread thread_;
};

// The host steady clock (CLOCK_MONOTONIC, shared by every process of the host) in nanoseconds.
std::int64_t steady_now_ns();

}  // namespace rsms::recording
