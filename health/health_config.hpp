#pragma once
// The health monitoring's configuration: every key with its unit, default, bounds and meaning in ONE table
// (health_parameters()), which the loader validates against, `rsms health --print-config` prints and
// health/docs/README.md shows (a test keeps the docs equal to the table). A file names only the keys it
// changes; an unknown key, a value out of bounds or thresholds that cross refuse the start with the file, key,
// value and bound (HLR-CFG-001). A key set on the command line goes through set() and check_ordered().
#include <map>
#include <span>
#include <string>
#include <string_view>

#include "health/health_component.hpp"

namespace rsms::health {

struct HealthParameter {
  std::string_view key;
  std::string_view unit;
  double default_value;
  double min;
  double max;
  std::string_view description;
  bool whole_number = false;  // a count: a fractional value is refused
};

std::span<const HealthParameter> health_parameters();

class HealthConfig {
 public:
  HealthConfig();                          // every default
  double get(std::string_view key) const;  // throws std::out_of_range for a key not in the table
  void set(std::string_view key, double value, const std::string& source);  // validated; throws ConfigError
  // The health component's options these values select.
  HealthComponentOptions component_options() const;

 private:
  std::map<std::string, double, std::less<>> values_;
};

// Throws config::ConfigError naming `source` and the pair when a warn (or lower) key is above its fatal (or
// upper) key: loss_degraded_fraction / loss_failed_fraction, ping_*_warn_s / ping_*_fatal_s, ...
void check_ordered(const HealthConfig& config, const std::string& source);

// Reads `path` (YAML, platform/config; keys of health_parameters()), on top of the defaults. Throws
// config::ConfigError naming the file, key, value and bound.
HealthConfig load_health_config(const std::string& path);

// The table as text: key, unit, default, min, max, description (for --print-config).
std::string describe_health_parameters(const HealthConfig& current);

}  // namespace rsms::health
