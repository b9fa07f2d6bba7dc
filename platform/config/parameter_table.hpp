#pragma once
// The one way a configuration file declares its keys: a table of parameters, each with its key, unit, default,
// bounds and a one-line meaning (PX4's parameter files; STYLE.md "One declaration per configuration key"). The
// loader validates against it, the defaults come from it and from nowhere else, `--print-config` prints it and each
// file's docs show it, row for row (parameter_docs_row, which every docs test compares with its docs page).
// A file names only the keys it changes; an unknown key or a value out of bounds refuses the start with the file,
// key, value and bound (HLR-CFG-001).
#include <cstddef>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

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
  // A free-text key (a device path, a file, an address, a name): its value is the scalar as written, at most
  // kMaxParameterTextBytes bytes of printable text, default `default_text`; default_value, min and max are unused.
  // Why a kind of its own and not a word: a path cannot be listed in advance, and a file that names a device must
  // still say the key, the value and the bound when the value is wrong.
  bool free_text = false;
  std::string_view default_text = "";
  // A fixed-length list of numbers (a 3-vector in mm, five distortion terms): its value is exactly `length` numbers,
  // each within [min, max] (and whole where whole_number), default `default_list`; default_value is unused. 0: one
  // number. Why a kind of its own: a point or a direction is one key in a file (`aim_point_hub_mm: [50, 0, -30]`),
  // and writing it as three keys would change every file.
  std::size_t length = 0;
  std::span<const double> default_list = {};
  // A list of `min_length` to `length` numbers in steps of `length_step` (1 to 16 LED positions: 3 to 48 numbers in
  // steps of 3); 0: exactly `length`.
  std::size_t min_length = 0;
  std::size_t length_step = 1;
};

inline constexpr std::size_t kMaxParameterTextBytes = 1024;

// A free-text row: `text_parameter("device", "path", "", "the tty of the camera link")`.
constexpr Parameter text_parameter(std::string_view key, std::string_view unit, std::string_view default_text,
                                   std::string_view description) {
  Parameter p{key, unit, 0.0, 0.0, 0.0, description};
  p.free_text = true;
  p.default_text = default_text;
  return p;
}

// A fixed-length list row: `list_parameter("aim_point_hub_mm", "mm", kAim, -1e4, 1e4, "where the cameras aim")`,
// its length that of `defaults` (a static array).
constexpr Parameter list_parameter(std::string_view key, std::string_view unit, std::span<const double> defaults,
                                   double min, double max, std::string_view description) {
  Parameter p{key, unit, 0.0, min, max, description};
  p.length = defaults.size();
  p.default_list = defaults;
  return p;
}

// A list row of `min_length` to `max_length` numbers in steps of `step` (x y z triples: step 3), default `defaults`.
constexpr Parameter list_parameter(std::string_view key, std::string_view unit, std::span<const double> defaults,
                                   std::size_t min_length, std::size_t max_length, std::size_t step, double min,
                                   double max, std::string_view description) {
  Parameter p = list_parameter(key, unit, defaults, min, max, description);
  p.length = max_length;
  p.min_length = min_length;
  p.length_step = step;
  return p;
}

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
  double get(std::string_view key) const;  // throws std::out_of_range for a key not in the table
  // A word key's word or a free-text key's text (std::out_of_range for a number key or one not in the table).
  std::string_view text(std::string_view key) const;
  // A fixed-length list key's numbers (std::out_of_range for any other key).
  std::span<const double> list(std::string_view key) const;
  // Validated against the table; throws ConfigError naming `source`, the key, the value and the bound.
  void set(std::string_view key, double value, const std::string& source);
  // A free-text key's value, validated as load() validates it.
  void set_text(std::string_view key, std::string_view value, const std::string& source);
  // Every top-level key of `file` on top of the current values: an unknown key, a value that is not a number or one
  // out of bounds throws ConfigError naming the file, the key, the value and the bound.
  void load(const YamlFile& file);
  // Every key of `map`, a map of `file` (its top level or a section such as "blades[0].left"), on top of the
  // current values; errors name the key by its path in the file ("blades[0].left.baud"). Keys in `sections` are
  // left to the caller (parameter_sections.hpp reads them) and are named among the known keys in the refusal of an
  // unknown one. A `map` that is absent or `key:` with nothing after it changes nothing.
  void load(const YamlFile& file, const YamlNode& map, std::span<const std::string_view> sections = {});

 private:
  void assign(const Parameter& p, const std::string& name, double value, const std::string& source);
  void assign_list(const Parameter& p, const YamlNode& node, const std::string& source);
  void assign_text(const Parameter& p, const std::string& name, std::string_view value, const std::string& source);
  [[noreturn]] void refuse_unknown(const std::string& name, const std::string& source,
                                   std::span<const std::string_view> sections) const;

  std::span<const Parameter> table_;
  ParameterWording wording_;
  std::map<std::string, double, std::less<>> values_;
  std::map<std::string, std::string, std::less<>> texts_;          // free-text keys
  std::map<std::string, std::vector<double>, std::less<>> lists_;  // fixed-length list keys
};

// The keys of a table, comma-separated ("one of ..." in messages).
std::string parameter_keys(std::span<const Parameter> table);

// The table as text, one line per key: key, unit, value, default, min, max, meaning (for --print-config).
std::string describe_parameters(const ParameterValues& current);

// A parameter's row in its docs page: "| key | unit | default | min | max | description |" (numbers as %.10g; a
// word key: its default word and "-" for min and max; a free-text key: its default text, "-" when empty; a list
// key: its default numbers as "[a, b, c]").
std::string parameter_docs_row(const Parameter& p);

}  // namespace rsms::config
