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

// "[a, b, c]", each number formatted by `number`.
template <typename Format>
std::string list_text(std::span<const double> values, Format number) {
  std::string text = "[";
  for (std::size_t i = 0; i < values.size(); ++i) text += (i == 0 ? "" : ", ") + number(values[i]);
  return text + "]";
}

}  // namespace

ParameterValues::ParameterValues(std::span<const Parameter> table, ParameterWording wording)
    : table_(table), wording_(wording) {
  for (const auto& p : table_) {
    if (p.length > 0) {
      lists_.emplace(std::string(p.key), std::vector<double>(p.default_list.begin(), p.default_list.end()));
      continue;
    }
    values_.emplace(std::string(p.key), p.default_value);
    if (p.free_text) texts_.emplace(std::string(p.key), std::string(p.default_text));
  }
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
  if (p != nullptr && p->free_text) return texts_.find(key)->second;
  if (p == nullptr || p->choices.empty()) throw std::out_of_range("no text parameter '" + std::string(key) + "'");
  return p->choices[static_cast<std::size_t>(get(key))];
}

std::span<const double> ParameterValues::list(std::string_view key) const {
  const auto found = lists_.find(key);
  if (found == lists_.end()) throw std::out_of_range("no list parameter '" + std::string(key) + "' in the table");
  return found->second;
}

void ParameterValues::refuse_unknown(const std::string& name, const std::string& source,
                                     std::span<const std::string_view> sections) const {
  std::string known = parameter_keys(table_);
  for (std::string_view s : sections) known += ", " + std::string(s);
  throw ConfigError(source, name, std::string(wording_.unknown_key), "",
                    wording_.unknown_key_bound.empty() ? "one of " + known : std::string(wording_.unknown_key_bound));
}

void ParameterValues::set(std::string_view key, double value, const std::string& source) {
  const Parameter* p = find(key);
  if (p == nullptr) refuse_unknown(std::string(key), source, {});
  assign(*p, std::string(key), value, source);
}

void ParameterValues::set_text(std::string_view key, std::string_view value, const std::string& source) {
  const Parameter* p = find(key);
  if (p == nullptr) refuse_unknown(std::string(key), source, {});
  assign_text(*p, std::string(key), value, source);
}

void ParameterValues::assign(const Parameter& p, const std::string& name, double value, const std::string& source) {
  if (p.length > 0)
    throw ConfigError(source, name, "is a list", format_number(value), std::to_string(p.length) + " numbers");
  std::string bound = "[" + format_number(p.min) + ", " + format_number(p.max) + "]";
  if (wording_.unit_in_bound) bound += " " + std::string(p.unit);
  if (!std::isfinite(value) || value < p.min || value > p.max) {
    throw ConfigError(source, name, std::string(wording_.out_of_bounds), format_number(value), bound);
  }
  if (p.whole_number && value != std::floor(value)) {
    throw ConfigError(source, name, "is not a whole number", format_number(value), bound);
  }
  values_[std::string(p.key)] = value == 0.0 ? 0.0 : value;  // -0 (in bounds) is 0: written back as 0, not "-0"
}

void ParameterValues::assign_list(const Parameter& p, const YamlNode& node, const std::string& source) {
  const bool fixed = p.min_length == 0;
  const std::string count =
      fixed ? std::to_string(p.length)
            : std::to_string(p.min_length) + " to " + std::to_string(p.length) +
                  (p.length_step > 1 ? " (a multiple of " + std::to_string(p.length_step) + ")" : std::string());
  std::string bound = count + " numbers in [" + format_number(p.min) + ", " + format_number(p.max) + "]";
  if (wording_.unit_in_bound) bound += " " + std::string(p.unit);
  const std::size_t n = node.size();
  const bool length_ok =
      fixed ? n == p.length : n >= p.min_length && n <= p.length && (n - p.min_length) % p.length_step == 0;
  if (!node.is_sequence() || !length_ok) {
    const std::string value = node.is_sequence() ? std::to_string(n) + " elements" : node.text();
    throw ConfigError(source, node.name(), "is not a list of " + count + " numbers", value, bound);
  }
  std::vector<double> numbers;
  for (std::size_t i = 0; i < n; ++i) {
    const YamlNode element = node[i];
    if (!element.is_number()) throw ConfigError(source, element.name(), "is not a number", element.text(), bound);
    const double v = element.number();
    if (!std::isfinite(v) || v < p.min || v > p.max)
      throw ConfigError(source, element.name(), std::string(wording_.out_of_bounds), format_number(v), bound);
    if (p.whole_number && v != std::floor(v))
      throw ConfigError(source, element.name(), "is not a whole number", format_number(v), bound);
    numbers.push_back(v == 0.0 ? 0.0 : v);
  }
  lists_[std::string(p.key)] = std::move(numbers);
}

void ParameterValues::assign_text(const Parameter& p, const std::string& name, std::string_view value,
                                  const std::string& source) {
  if (!p.free_text) throw ConfigError(source, name, "is not a text key", std::string(value), "a number or a word");
  const std::string bound = "printable text of at most " + std::to_string(kMaxParameterTextBytes) + " bytes";
  if (value.size() > kMaxParameterTextBytes)
    throw ConfigError(source, name, "is too long", std::to_string(value.size()) + " bytes", bound);
  // A control character (a tab, an escape read from "\e") in a path or an address is a mistake the operator
  // cannot see in the file; refused rather than passed on to open().
  for (const char c : value) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7F)
      throw ConfigError(source, name, "holds a control character", "code " + std::to_string(int(c)), bound);
  }
  texts_[std::string(p.key)] = std::string(value);
}

void ParameterValues::load(const YamlFile& file) { load(file, file.root()); }

void ParameterValues::load(const YamlFile& file, const YamlNode& map, std::span<const std::string_view> sections) {
  if (map.absent() || map.is_null()) return;
  if (!map.is_map()) {
    if (map.name().empty()) file.keys();  // the top level: the file's own refusal ("is not a map of keys")
    throw ConfigError(file.path(), map.name(), "is not a map of keys", "", "a map of " + parameter_keys(table_));
  }
  for (const std::string& key : map.keys()) {
    const YamlNode node = map[key];
    if (std::find(sections.begin(), sections.end(), key) != sections.end()) continue;
    const Parameter* p = find(key);
    if (p == nullptr) refuse_unknown(node.name(), file.path(), sections);
    if (p->length > 0) {
      assign_list(*p, node, file.path());
      continue;
    }
    if (p->free_text) {
      if (node.absent() || node.is_null() || node.is_map() || node.is_sequence())
        throw ConfigError(file.path(), node.name(), "is not text", "", "a scalar (" + std::string(p->unit) + ")");
      assign_text(*p, node.name(), node.text(), file.path());
      continue;
    }
    if (p->choices.empty()) {
      if (node.is_null() || node.absent()) throw ConfigError(file.path(), node.name(), "is missing", "", "");
      if (!node.is_number()) throw ConfigError(file.path(), node.name(), "is not a number", "", "a finite number");
      if (!std::isfinite(node.number())) {
        throw ConfigError(file.path(), node.name(), "is not finite", format_number(node.number()), "a finite number");
      }
      assign(*p, node.name(), node.number(), file.path());
      continue;
    }
    const auto chosen = std::find(p->choices.begin(), p->choices.end(), node.text());
    if (!node.is_text() || chosen == p->choices.end())
      throw ConfigError(file.path(), node.name(), "is not one of its words", node.text(), choice_list(*p));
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
    const bool word = !p.choices.empty() || p.free_text;
    const auto shown = [](double v) { return format_number(v); };
    std::snprintf(line, sizeof line, "%-31s %-10s %-10s %-10s %-10s %-10s %s\n", std::string(p.key).c_str(),
                  std::string(p.unit).c_str(),
                  p.length > 0 ? list_text(current.list(p.key), shown).c_str()
                  : word       ? std::string(current.text(p.key)).c_str()
                               : format_number(current.get(p.key)).c_str(),
                  p.length > 0         ? list_text(p.default_list, shown).c_str()
                  : p.free_text        ? std::string(p.default_text).c_str()
                  : !p.choices.empty() ? std::string(p.choices[static_cast<std::size_t>(p.default_value)]).c_str()
                                       : format_number(p.default_value).c_str(),
                  word ? "-" : format_number(p.min).c_str(), word ? "-" : format_number(p.max).c_str(),
                  std::string(p.description).c_str());
    out += line;
  }
  return out;
}

std::string parameter_docs_row(const Parameter& p) {
  if (p.free_text) {
    return "| " + std::string(p.key) + " | " + std::string(p.unit) + " | " +
           (p.default_text.empty() ? std::string("-") : std::string(p.default_text)) + " | - | - | " +
           std::string(p.description) + " |";
  }
  const auto number = [](double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%.10g", v);
    return std::string(text);
  };
  if (p.length > 0) {
    return "| " + std::string(p.key) + " | " + std::string(p.unit) + " | " + list_text(p.default_list, number) + " | " +
           number(p.min) + " | " + number(p.max) + " | " + std::string(p.description) + " |";
  }
  if (!p.choices.empty()) {
    return "| " + std::string(p.key) + " | " + std::string(p.unit) + " | " +
           std::string(p.choices[static_cast<std::size_t>(p.default_value)]) + " | - | - | " +
           std::string(p.description) + " |";
  }
  return "| " + std::string(p.key) + " | " + std::string(p.unit) + " | " + number(p.default_value) + " | " +
         number(p.min) + " | " + number(p.max) + " | " + std::string(p.description) + " |";
}

}  // namespace rsms::config
