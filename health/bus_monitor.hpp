#pragma once
// Bus-level detection on one subscribed topic: the bus's deadline-missed and sample-lost reports become a
// health assessment naming the writer. A deadline missed keeps the topic DEGRADED until data comes again;
// samples lost keep it DEGRADED for `hold` after the last loss. Every report is counted. Pure: events and
// times in, an assessment out.
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>

#include "health/window_health.hpp"

namespace rsms::health {

class BusMonitor {
 public:
  BusMonitor(std::string topic, std::chrono::nanoseconds hold) : topic_(std::move(topic)), hold_(hold) {}

  // `writer`: the writer's participant name and GUID ("rsms-estimation-primary (0f..)") or its GUID alone.
  void deadline_missed(const std::string& writer, std::chrono::nanoseconds now);
  // `total`: the reader's total count of lost samples (the status's total_count).
  void samples_lost(const std::string& writer, std::uint64_t total, std::chrono::nanoseconds now);
  void data(std::chrono::nanoseconds now);

  Assessment assess(std::chrono::nanoseconds now) const;
  const std::string& topic() const { return topic_; }
  std::uint64_t deadlines_missed() const { return deadlines_; }
  std::uint64_t samples_lost() const { return lost_; }

 private:
  std::string topic_;
  std::chrono::nanoseconds hold_;
  std::uint64_t deadlines_ = 0;
  std::uint64_t lost_ = 0;
  bool in_deadline_ = false;
  std::string deadline_writer_;
  std::optional<std::chrono::nanoseconds> last_loss_;
  std::string loss_writer_;
};

}  // namespace rsms::health
