#pragma once
// The rotor-state filter's configuration: every key with its unit, default, bounds and meaning in ONE table
// (rotor_state_parameters()), which the loader validates against and components/rotor_state/docs/README.md shows
// (a test keeps the docs equal to the table). A file names only the keys it changes; an unknown key or a value out
// of bounds refuses the start with the file, key, value and bound (HLR-CFG-001). The defaults are the table's: the
// initialisers of BladeFilterParameters are not.
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "components/rotor_state/blade_filter.hpp"
#include "components/rotor_state/rotor_state_stage.hpp"
#include "platform/config/parameter_table.hpp"

namespace rsms::rotor_state {

std::span<const config::Parameter> rotor_state_parameters();

class RotorStateConfig {
 public:
  RotorStateConfig();                                                  // every default, from the table
  double get(std::string_view key) const { return values_.get(key); }  // std::out_of_range for a key not there
  void set(std::string_view key, double value, const std::string& source) { values_.set(key, value, source); }
  const config::ParameterValues& values() const noexcept { return values_; }
  // The blade filter's parameters these values select.
  BladeFilterParameters filter_parameters() const;
  // The stage's options: the status thresholds from the table, the rotor's blade count and the measured blade.
  RotorStateStageOptions stage_options(int blade_count, std::uint16_t blade_id) const;

 private:
  friend RotorStateConfig load_rotor_state_config(const std::string& path);
  config::ParameterValues values_;
};

// Reads `path` (YAML, platform/config) on top of the defaults. Throws config::ConfigError naming the file, key,
// value and bound.
RotorStateConfig load_rotor_state_config(const std::string& path);

}  // namespace rsms::rotor_state
