#include "tools/recording/recorder.hpp"

#include <chrono>
#include <vector>

namespace rsms::recording {

std::int64_t steady_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

Recorder::Recorder(std::unique_ptr<RecordingWriter> writer, std::size_t queue_capacity)
    : writer_(std::move(writer)), capacity_(queue_capacity) {
  thread_ = std::thread([this] { run(); });
}

Recorder::~Recorder() { stop(); }

bool Recorder::offer(Arrival&& arrival) {
  const std::size_t topic = arrival.sample.index();
  {
    const std::lock_guard lock(mutex_);
    ++stats_.received[topic];
    if (stopping_ || queue_.size() >= capacity_ || !stats_.error.empty()) {
      ++stats_.dropped[topic];
      return false;
    }
    queue_.push_back(std::move(arrival));
  }
  wake_.notify_one();
  return true;
}

void Recorder::run() {
  // Wake at least every quarter of the commit interval so that an idle batch is committed in time.
  const auto idle_wake = std::chrono::milliseconds(50);
  std::deque<Arrival> batch;
  for (;;) {
    bool stopping = false;
    {
      std::unique_lock lock(mutex_);
      wake_.wait_for(lock, idle_wake, [this] { return stopping_ || !queue_.empty(); });
      batch.swap(queue_);
      stopping = stopping_;
    }
    try {
      for (const Arrival& arrival : batch) writer_->append(arrival, steady_now_ns());
      writer_->poll(steady_now_ns());
      if (stopping) writer_->close();
    } catch (const std::exception& e) {
      const std::lock_guard lock(mutex_);
      stats_.error = e.what();
      return;
    }
    batch.clear();
    {
      const std::lock_guard lock(mutex_);
      stats_.rows = writer_->rows();
      stats_.commits = writer_->commits();
      if (stopping && queue_.empty()) return;
    }
  }
}

void Recorder::stop() {
  {
    const std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_one();
  if (thread_.joinable()) thread_.join();
}

RecorderStats Recorder::stats() const {
  const std::lock_guard lock(mutex_);
  RecorderStats copy = stats_;
  copy.queued = queue_.size();
  return copy;
}

}  // namespace rsms::recording
