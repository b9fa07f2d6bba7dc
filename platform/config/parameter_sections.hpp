#pragma once
// Sections of a configuration file: a key whose value is a map of its own table's keys ("trigger:", "health:"),
// or a list of such maps, one per repeated thing ("blades:", one map per blade). Why: a deployment file holds one
// computer's whole configuration (issue 17), and per-blade or per-link keys are the same table again, not
// `blade0_left_device`, `blade1_left_device`, ... A section's keys load through ParameterValues::load(file, map),
// which names them by their path in the file ("blades[1].left.baud").
#include <cstddef>
#include <string_view>
#include <vector>

#include "platform/config/yaml_file.hpp"

namespace rsms::config {

// The map under `key` of `parent` (a map of `file`). Throws ConfigError naming the file and the key's path when
// it is absent or empty and `required`, or when it is not a map; absent and not required: an absent node.
YamlNode section(const YamlFile& file, const YamlNode& parent, std::string_view key, bool required);

// The maps of the list under `key` of `parent`: a sequence of maps of at least `min` and at most `max` elements.
// Throws ConfigError naming the file, the key (or the element, "blades[2]") and the bound otherwise.
std::vector<YamlNode> repeated_section(const YamlFile& file, const YamlNode& parent, std::string_view key,
                                       std::size_t min, std::size_t max);

}  // namespace rsms::config
