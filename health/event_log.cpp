#include "health/event_log.hpp"

#include <cctype>

namespace rsms::health {

std::string reason_signature(const std::string& reason) {
  std::string out;
  out.reserve(reason.size());
  for (std::size_t i = 0; i < reason.size(); ++i) {
    const char c = reason[i];
    const bool digit = std::isdigit(static_cast<unsigned char>(c)) != 0;
    const bool point_in_number = c == '.' && !out.empty() && out.back() == '#' && i + 1 < reason.size() &&
                                 std::isdigit(static_cast<unsigned char>(reason[i + 1])) != 0;
    if (digit || point_in_number) {
      if (out.empty() || out.back() != '#') out += '#';
      continue;
    }
    out += c;
  }
  return out;
}

EventKey event_key(const Assessment& a) {
  return {a.level, a.codes, a.codes.empty() ? reason_signature(a.reason) : std::string()};
}

std::string EventLog::line(const std::string& source, HealthLevel level, const std::string& reason) {
  return source + " " + to_string(level) + (reason.empty() ? "" : ": " + reason);
}

std::vector<std::string> EventLog::record(const std::string& source, const Assessment& event) {
  std::vector<std::string> lines;
  Current& c = current_[source];
  EventKey key = event_key(event);
  const HealthLevel level = event.level;
  if (c.count != 0 && c.key == key) {
    ++c.count;
    ++c.unlogged;
    c.text = line(source, level, event.reason);
    return lines;
  }
  if (c.unlogged > 0 && c.key.level != HealthLevel::kOk) {
    lines.push_back(c.text + " (x" + std::to_string(c.count) + ")");
  }
  const bool quiet = level == HealthLevel::kOk && (c.count == 0 || c.key.level == HealthLevel::kOk);
  c = {std::move(key), line(source, level, event.reason), 1, 0};
  if (!quiet) lines.push_back(c.text);
  return lines;
}

std::vector<std::string> EventLog::flush() {
  std::vector<std::string> lines;
  for (auto& [source, c] : current_) {
    if (c.unlogged == 0 || c.key.level == HealthLevel::kOk) continue;
    lines.push_back(c.text + " (x" + std::to_string(c.count) + ")");
    c.unlogged = 0;
  }
  return lines;
}

std::uint64_t EventLog::count(const std::string& source) const {
  const auto found = current_.find(source);
  return found == current_.end() ? 0 : found->second.count;
}

}  // namespace rsms::health
