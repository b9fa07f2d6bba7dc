#pragma once
// A sliding window over cumulative counters: snapshots of the counters, one per bucket (window / buckets),
// kept for one window; the counts of the last window are the counters now minus the oldest snapshot still in
// it. A per-bucket maximum (e.g. the worst latency) rides along. Pure: times and counters in.
#include <chrono>
#include <cstddef>
#include <deque>

namespace rsms::health {

template <typename Counters>
class SlidingWindow {
 public:
  SlidingWindow(std::chrono::nanoseconds window, std::size_t buckets)
      : window_(window), bucket_(window / static_cast<long>(buckets == 0 ? 1 : buckets)) {}

  // The counters as they are at `now` (cumulative), and the largest value seen in the bucket being filled.
  void update(std::chrono::nanoseconds now, const Counters& cumulative, double bucket_max = 0.0) {
    if (snapshots_.empty() || now - snapshots_.back().time >= bucket_) {
      snapshots_.push_back({now, cumulative, bucket_max});
    } else if (bucket_max > snapshots_.back().max) {
      snapshots_.back().max = bucket_max;
    }
    while (snapshots_.size() > 1 && now - snapshots_[1].time >= window_) snapshots_.pop_front();
  }
  // The oldest snapshot within the window (the base the window's counts are taken from), its age, and the
  // largest bucket maximum of the window.
  const Counters& base() const { return snapshots_.front().counters; }
  std::chrono::nanoseconds span(std::chrono::nanoseconds now) const {
    return snapshots_.empty() ? std::chrono::nanoseconds{0} : now - snapshots_.front().time;
  }
  double max() const {
    double m = 0.0;
    for (const auto& s : snapshots_) m = s.max > m ? s.max : m;
    return m;
  }
  bool empty() const { return snapshots_.empty(); }
  std::chrono::nanoseconds window() const { return window_; }

 private:
  struct Snapshot {
    std::chrono::nanoseconds time;
    Counters counters;
    double max;
  };
  std::chrono::nanoseconds window_;
  std::chrono::nanoseconds bucket_;
  std::deque<Snapshot> snapshots_;
};

}  // namespace rsms::health
