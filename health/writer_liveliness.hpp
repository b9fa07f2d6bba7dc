#pragma once
// Which writers of a topic are alive, from the bus's own liveliness reports: the health component's view of a
// redundant stream (primary and backup estimation both write BladeState; exclusive ownership shows the
// subscribers one of them). The expected number of writers is the most that were ever alive at once; fewer
// alive than that is reported: with one still alive the stream goes on but the redundancy is gone (DEGRADED);
// with none the stream has stopped (FAILED). A writer that comes back, or a restarted process (a new writer),
// restores the count. Pure: events in, an assessment out.
#include <cstddef>
#include <map>
#include <optional>
#include <string>

#include "health/window_health.hpp"

namespace rsms::health {

class WriterLiveliness {
 public:
  explicit WriterLiveliness(std::string topic) : topic_(std::move(topic)) {}

  // A writer (its GUID, and the participant name when known) asserted liveliness / lost it / left the bus.
  // Each returns a line describing the change, or nothing when the writer's state did not change.
  std::optional<std::string> alive(const std::string& writer, const std::string& name);
  std::optional<std::string> lost(const std::string& writer, const std::string& name);
  std::optional<std::string> left(const std::string& writer, const std::string& name);

  // OK while as many writers are alive as ever were at once; DEGRADED when fewer but some; FAILED when none
  // (after some were). OK also when no writer was ever seen: the window assessment reports the silence.
  Assessment assessment() const;

  std::size_t alive_count() const { return alive_.size(); }
  std::size_t expected_count() const { return most_alive_; }
  std::size_t losses() const { return losses_; }

 private:
  std::optional<std::string> set(const std::string& writer, const std::string& name, bool alive, const char* what);

  std::string topic_;
  std::map<std::string, std::string> alive_;  // GUID -> "rsms-estimation-primary (GUID)" or the GUID alone
  std::size_t most_alive_ = 0;
  std::size_t losses_ = 0;
  std::string last_loss_;  // the label of the writer lost last
};

}  // namespace rsms::health
