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

std::string EventLog::line(const std::string& source, HealthLevel level, const std::string& reason) {
  return source + " " + to_string(level) + (reason.empty() ? "" : ": " + reason);
}

std::vector<std::string> EventLog::record(const std::string& source, HealthLevel level, const std::string& reason) {
  std::vector<std::string> lines;
  Current& c = current_[source];
  const std::string signature = reason_signature(reason);
  if (c.count != 0 && c.level == level && c.signature == signature) {
    ++c.count;
    ++c.unlogged;
    c.text = line(source, level, reason);
    return lines;
  }
  if (c.unlogged > 0 && c.level != HealthLevel::kOk) lines.push_back(c.text + " (x" + std::to_string(c.count) + ")");
  const bool quiet = level == HealthLevel::kOk && (c.count == 0 || c.level == HealthLevel::kOk);
  c = {level, signature, line(source, level, reason), 1, 0};
  if (!quiet) lines.push_back(c.text);
  return lines;
}

std::vector<std::string> EventLog::flush() {
  std::vector<std::string> lines;
  for (auto& [source, c] : current_) {
    if (c.unlogged == 0 || c.level == HealthLevel::kOk) continue;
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
