#pragma once
// The health monitoring's configuration: every key with its unit, default, bounds and meaning in ONE table
// (health_parameters()), which the loader validates against, `rsms health --print-config` prints and
// health/docs/README.md shows (a test keeps the docs equal to the table). A file names only the keys it
// changes; an unknown key, a value out of bounds or thresholds that cross refuse the start with the file, key,
// value and bound (HLR-CFG-001). A key set on the command line goes through set() and check_ordered().
#include <span>
#include <string>
#include <string_view>

#include "health/health_component.hpp"
#include "health/health_parameters.hpp"
#include "platform/config/parameter_table.hpp"

namespace rsms::health {

// A row of the table: platform/config's parameter (key, unit, default, min, max, description, whole_number).
using HealthParameter = config::Parameter;

std::span<const HealthParameter> health_parameters();  // kHealthParameters (health_parameters.hpp)

class HealthConfig {
 public:
  HealthConfig();                                                            // every default, from the table
  double get(std::string_view key) const { return values_.get(key); }        // std::out_of_range for a key not there
  void set(std::string_view key, double value, const std::string& source) {  // validated; throws ConfigError
    values_.set(key, value, source);
  }
  const config::ParameterValues& values() const noexcept { return values_; }
  // The health component's options these values select: every field that has a key, from these values (a
  // default-constructed HealthComponentOptions holds the table's defaults too: health_parameters.hpp).
  HealthComponentOptions component_options() const;

 private:
  friend HealthConfig load_health_config(const config::YamlFile& file, const config::YamlNode& section);
  config::ParameterValues values_;
};

// Throws config::ConfigError naming `source` and the pair when a warn (or lower) key is above its fatal (or
// upper) key: loss_degraded_fraction / loss_failed_fraction, ping_*_warn_s / ping_*_fatal_s, ...
// `section`: the keys' section in the file ("health" names them "health.loss_degraded_fraction"); empty: top level.
void check_ordered(const HealthConfig& config, const std::string& source, const std::string& section = "");

// Reads `path` (YAML, platform/config; keys of health_parameters()), on top of the defaults. Throws
// config::ConfigError naming the file, key, value and bound.
HealthConfig load_health_config(const std::string& path);
// The keys of `section`, a map of `file` (the `health:` section of a deployment file, flight; or the
// file's top level), on top of the defaults, checked as a file is. Errors name the key by its path ("health.window_s").
HealthConfig load_health_config(const config::YamlFile& file, const config::YamlNode& section);

// The table as text: key, unit, default, min, max, description (for --print-config).
std::string describe_health_parameters(const HealthConfig& current);

}  // namespace rsms::health
