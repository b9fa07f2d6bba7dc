#include "health/bus_monitor.hpp"

namespace rsms::health {

void BusMonitor::deadline_missed(const std::string& writer, std::chrono::nanoseconds) {
  ++deadlines_;
  in_deadline_ = true;
  deadline_writer_ = writer;
}

void BusMonitor::samples_lost(const std::string& writer, std::uint64_t total, std::chrono::nanoseconds now) {
  if (total > lost_) lost_ = total;  // the reader's running total
  last_loss_ = now;
  loss_writer_ = writer;
}

void BusMonitor::data(std::chrono::nanoseconds) { in_deadline_ = false; }

Assessment BusMonitor::assess(std::chrono::nanoseconds now) const {
  Assessment out{HealthLevel::kOk, ""};
  if (in_deadline_) {
    out = {
        HealthLevel::kDegraded,
        "deadline missed on " + topic_ + " (writer " + (deadline_writer_.empty() ? "unknown" : deadline_writer_) + ")",
        ReasonCode::kDeadlineMissed};
  }
  if (last_loss_ && now - *last_loss_ <= hold_) {
    out = worse_of(out, {HealthLevel::kDegraded,
                         std::to_string(lost_) + " samples lost on " + topic_ + " (writer " +
                             (loss_writer_.empty() ? "unknown" : loss_writer_) + ")",
                         ReasonCode::kSamplesLost});
  }
  return out;
}

}  // namespace rsms::health
