#include "platform/config/config_error.hpp"

#include <cmath>
#include <cstdio>
#include <utility>

namespace rsms::config {
namespace {

std::string compose(const std::string& file, const std::string& key, const std::string& problem,
                    const std::string& value, const std::string& bound) {
  std::string text = file + ":";
  if (!key.empty()) text += " " + key;
  text += " " + problem;
  if (!value.empty() || !bound.empty()) {
    text += " (";
    text += value;
    if (!value.empty() && !bound.empty()) text += ", ";
    if (!bound.empty()) text += "expected " + bound;
    text += ")";
  }
  return text;
}

}  // namespace

ConfigError::ConfigError(std::string file, std::string key, std::string problem, std::string value, std::string bound)
    : std::runtime_error(compose(file, key, problem, value, bound)),
      file_(std::move(file)),
      key_(std::move(key)),
      value_(std::move(value)),
      bound_(std::move(bound)) {}

std::string format_number(double value) {
  if (std::isnan(value)) return "nan";  // printf may say "-nan"; the sign of a NaN means nothing
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", value);
  return buffer;
}

}  // namespace rsms::config
