#include "platform/config/parameter_table.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "platform/config/config_error.hpp"

namespace rsms::config {

namespace {

std::string choice_list(const Parameter& p) {
  std::string list;
  for (std::size_t i = 0; i < p.choices.size(); ++i)
    list += (i == 0 ? "" : i + 1 == p.choices.size() ? " or " : ", ") + std::string(p.choices[i]);
  return list;
}

}  // namespace

ParameterValues::ParameterValues(std::span<const Parameter> table, ParameterWording wording)
    : table_(table), wording_(wording) {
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

std::string_view ParameterValues::text(std::string_view key) const {
  const Parameter* p = find(key);
  if (p == nullptr || p->choices.empty()) throw std::out_of_range("no text parameter '" + std::string(key) + "'");
  return p->choices[static_cast<std::size_t>(get(key))];
}

void ParameterValues::set(std::string_view key, double value, const std::string& source) {
  const Parameter* p = find(key);
  if (p == nullptr) {
    throw ConfigError(source, std::string(key), std::string(wording_.unknown_key), "",
                      wording_.unknown_key_bound.empty() ? "one of " + parameter_keys(table_)
                                                         : std::string(wording_.unknown_key_bound));
  }
  std::string bound = "[" + format_number(p->min) + ", " + format_number(p->max) + "]";
  if (wording_.unit_in_bound) bound += " " + std::string(p->unit);
  if (!std::isfinite(value) || value < p->min || value > p->max) {
    throw ConfigError(source, std::string(key), std::string(wording_.out_of_bounds), format_number(value), bound);
  }
  if (p->whole_number && value != std::floor(value)) {
    throw ConfigError(source, std::string(key), "is not a whole number", format_number(value), bound);
  }
  values_[std::string(key)] = value == 0.0 ? 0.0 : value;  // -0 (in bounds) is 0: written back as 0, not "-0"
}

void ParameterValues::load(const YamlFile& file) {
  for (const std::string& key : file.keys()) {
    const Parameter* p = find(key);
    if (p == nullptr || p->choices.empty()) {
      set(key, p == nullptr ? 0.0 : file.read_finite_double(key), file.path());  // set() refuses an unknown key
      continue;
    }
    const YamlNode node = file[key];
    const auto chosen = std::find(p->choices.begin(), p->choices.end(), node.text());
    if (!node.is_text() || chosen == p->choices.end())
      throw ConfigError(file.path(), key, "is not one of its words", node.text(), choice_list(*p));
    values_[key] = static_cast<double>(chosen - p->choices.begin());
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
    const bool word = !p.choices.empty();
    std::snprintf(line, sizeof line, "%-31s %-10s %-10s %-10s %-10s %-10s %s\n", std::string(p.key).c_str(),
                  std::string(p.unit).c_str(),
                  word ? std::string(current.text(p.key)).c_str() : format_number(current.get(p.key)).c_str(),
                  word ? std::string(p.choices[static_cast<std::size_t>(p.default_value)]).c_str()
                       : format_number(p.default_value).c_str(),
                  word ? "-" : format_number(p.min).c_str(), word ? "-" : format_number(p.max).c_str(),
                  std::string(p.description).c_str());
    out += line;
  }
  return out;
}

std::string parameter_docs_row(const Parameter& p) {
  const auto number = [](double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%.10g", v);
    return std::string(text);
  };
  if (!p.choices.empty()) {
    return "| " + std::string(p.key) + " | " + std::string(p.unit) + " | " +
           std::string(p.choices[static_cast<std::size_t>(p.default_value)]) + " | - | - | " +
           std::string(p.description) + " |";
  }
  return "| " + std::string(p.key) + " | " + std::string(p.unit) + " | " + number(p.default_value) + " | " +
         number(p.min) + " | " + number(p.max) + " | " + std::string(p.description) + " |";
}

}  // namespace rsms::config
