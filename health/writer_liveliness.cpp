#include "health/writer_liveliness.hpp"

#include <algorithm>

namespace rsms::health {

std::optional<std::string> WriterLiveliness::alive(const std::string& writer, const std::string& name) {
  return set(writer, name, true, "is alive");
}

std::optional<std::string> WriterLiveliness::lost(const std::string& writer, const std::string& name) {
  return set(writer, name, false, "lost liveliness");
}

std::optional<std::string> WriterLiveliness::left(const std::string& writer, const std::string& name) {
  return set(writer, name, false, "left the bus");
}

std::optional<std::string> WriterLiveliness::set(const std::string& writer, const std::string& name, bool alive,
                                                 const char* what) {
  const std::string label = name.empty() ? writer : name + " (" + writer + ")";
  // A writer first heard of by its loss was never alive for us: nothing changes, nothing was lost.
  if ((alive_.count(writer) != 0) == alive) return std::nullopt;
  if (alive) {
    alive_[writer] = label;
  } else {
    alive_.erase(writer);  // one that comes back is heard of again by its liveliness
    ++losses_;
    last_loss_ = label;
  }
  most_alive_ = std::max(most_alive_, alive_.size());
  return topic_ + " writer " + label + " " + what + "; " + std::to_string(alive_.size()) + " of " +
         std::to_string(most_alive_) + " alive";
}

Assessment WriterLiveliness::assessment() const {
  const std::size_t alive = alive_.size();
  if (alive >= most_alive_) return {HealthLevel::kOk, ""};
  const std::string counts = std::to_string(alive) + " of " + std::to_string(most_alive_) + " " + topic_ +
                             " writers alive; lost: " + last_loss_;
  if (alive == 0)
    return {HealthLevel::kFailed, "no " + topic_ + " writer alive (" + counts + ")", ReasonCode::kNoWriterAlive};
  return {HealthLevel::kDegraded, "redundancy lost: " + counts, ReasonCode::kRedundancyLost};
}

}  // namespace rsms::health
