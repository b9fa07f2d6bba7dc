#pragma once
// The one way a configuration file declares its keys: a table of parameters, each with its key, unit, default,
// bounds and a one-line meaning (PX4's parameter files; STYLE.md "One declaration per configuration key"). The
// loader validates against it, the defaults come from it and from nowhere else, `--print-config` prints it and each
// file's docs show it, row for row (parameter_docs_row, which every docs test compares with its docs page).
// A file names only the keys it changes; an unknown key or a value out of bounds refuses the start with the file,
// key, value and bound (HLR-CFG-001).
#include <map>
#include <span>
#include <string>
#include <string_view>

#include "platform/config/yaml_file.hpp"

namespace rsms::config {

struct Parameter {
  std::string_view key;
  std::string_view unit;
  double default_value;
  double min;
  double max;
  std::string_view description;
  bool whole_number = false;  // a count or an index: a fractional value is refused
  // A text key: its value is one of these words (the value held is the word's index; default_value, min and max
  // are indices). Empty: a number.
  std::span<const std::string_view> choices = {};
};

// How one file's refusals are worded (its tests and docs quote them).
struct ParameterWording {
  std::string_view unknown_key;             // "is not a health parameter"
  std::string_view unknown_key_bound = "";  // what was expected instead; empty: "one of <every key>"
  std::string_view out_of_bounds = "is out of bounds";
  bool unit_in_bound = true;  // "[0.1, 60] s" or "[100, 500]"
};

// The values of one table's keys: every default until set() or load() changes one.
class ParameterValues {
 public:
  // `table` must outlive the values (a static array).
  ParameterValues(std::span<const Parameter> table, ParameterWording wording);

  std::span<const Parameter> table() const noexcept { return table_; }
  const Parameter* find(std::string_view key) const noexcept;
  double get(std::string_view key) const;             // throws std::out_of_range for a key not in the table
  std::string_view text(std::string_view key) const;  // a text key's word (std::out_of_range as get)
  // Validated against the table; throws ConfigError naming `source`, the key, the value and the bound.
  void set(std::string_view key, double value, const std::string& source);
  // Every top-level key of `file` on top of the current values: an unknown key, a value that is not a number or one
  // out of bounds throws ConfigError naming the file, the key, the value and the bound.
  void load(const YamlFile& file);

 private:
  std::span<const Parameter> table_;
  ParameterWording wording_;
  std::map<std::string, double, std::less<>> values_;
};

// The keys of a table, comma-separated ("one of ..." in messages).
std::string parameter_keys(std::span<const Parameter> table);

// The table as text, one line per key: key, unit, value, default, min, max, meaning (for --print-config).
std::string describe_parameters(const ParameterValues& current);

// A parameter's row in its docs page: "| key | unit | default | min | max | description |" (numbers as %.10g; a
// text key: its default word and "-" for min and max).
std::string parameter_docs_row(const Parameter& p);

}  // namespace rsms::config
