#include "platform/config/parameter_table.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "platform/config/config_error.hpp"

namespace rsms::config {

ParameterValues::ParameterValues(std::span<const Parameter> table, std::string_view what) : table_(table), what_(what) {
  for (const auto& p : table_) values_.emplace(std::string(p.key), p.default_value);
}

const Parameter* ParameterValues::find(std::string_view key) const noexcept {
  for (const auto& p : table_) {
    if (p.key == key) return &p;
  }
  return nullptr;
}

double ParameterValues::get(std::string_view key) const {
  const auto found = values_.find(key);
  if (found == values_.end()) throw std::out_of_range("no parameter '" + std::string(key) + "' in the table");
  return found->second;
}

void ParameterValues::set(std::string_view key, double value, const std::string& source) {
  const Parameter* p = find(key);
  if (p == nullptr)
    throw ConfigError(source, std::string(key), "is not " + what_, "", "one of " + parameter_keys(table_));
  const std::string bound = "[" + format_number(p->min) + ", " + format_number(p->max) + "] " + std::string(p->unit);
  if (!std::isfinite(value) || value < p->min || value > p->max) {
    throw ConfigError(source, std::string(key), "is out of bounds", format_number(value), bound);
  }
  if (p->whole_number && value != std::floor(value)) {
    throw ConfigError(source, std::string(key), "is not a whole number", format_number(value), bound);
  }
  values_[std::string(key)] = value == 0.0 ? 0.0 : value;  // -0 (in bounds) is 0: written back as 0, not "-0"
}

void ParameterValues::load(const YamlFile& file) {
  for (const std::string& key : file.keys()) {
    if (find(key) == nullptr) {
      throw ConfigError(file.path(), key, "is not " + what_, "", "one of " + parameter_keys(table_));
    }
    set(key, file.read_finite_double(key), file.path());
  }
}

std::string parameter_keys(std::span<const Parameter> table) {
  std::string known;
  for (const auto& p : table) known += (known.empty() ? "" : ", ") + std::string(p.key);
  return known;
}

std::string describe_parameters(const ParameterValues& current) {
  std::string out = "key                             unit       value      default    min        max        meaning\n";
  for (const auto& p : current.table()) {
    char line[512];
    std::snprintf(line, sizeof line, "%-31s %-10s %-10s %-10s %-10s %-10s %s\n", std::string(p.key).c_str(),
                  std::string(p.unit).c_str(), format_number(current.get(p.key)).c_str(),
                  format_number(p.default_value).c_str(), format_number(p.min).c_str(), format_number(p.max).c_str(),
                  std::string(p.description).c_str());
    out += line;
  }
  return out;
}

std::string parameter_docs_row(const Parameter& p) {
  const auto number = [](double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%g", v);
    return std::string(text);
  };
  return "| " + std::string(p.key) + " | " + std::string(p.unit) + " | " + number(p.default_value) + " | " +
         number(p.min) + " | " + number(p.max) + " | " + std::string(p.description) + " |";
}

}  // namespace rsms::config
