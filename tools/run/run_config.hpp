#pragma once
// The configuration of `rsms run` (the embedded default on the virtual rig): a YAML file (platform/config)
// whose every key has a unit, a default, a minimum, a maximum and a description (the table in
// tools/docs/run.md). Every value is validated at load; an error names the file, the key, the value and the
// bound, and the process does not start.
#include <span>
#include <string>

#include "platform/config/parameter_table.hpp"
#include "tools/run/simulated_acquisition.hpp"

namespace rsms::tools {

struct RunConfig {
  SimulatedAcquisitionOptions rig;
};

// Every key with unit, default, bounds and meaning: the one declaration (tools/docs/run.md shows it).
std::span<const config::Parameter> run_parameters();
// Defaults for every key, from the table (what `rsms run` uses without --config); the fields without a key keep
// SimulatedAcquisitionOptions' own.
RunConfig default_run_config();
// Reads `path`; keys not in the file keep their defaults; unknown keys are errors. Throws
// config::ConfigError (file, key, value, bound).
RunConfig load_run_config(const std::string& path);
// The configuration as YAML text, as published in SessionConfiguration and stored by the recorder.
std::string to_yaml(const RunConfig& config);

}  // namespace rsms::tools
