#include "platform/config/parameter_sections.hpp"

#include <string>

#include "platform/config/config_error.hpp"

namespace rsms::config {

YamlNode section(const YamlFile& file, const YamlNode& parent, std::string_view key, bool required) {
  YamlNode node = parent[key];
  if (node.absent() || node.is_null()) {
    if (required) throw ConfigError(file.path(), node.name(), "is missing", "", "a map of keys");
    return node;
  }
  if (!node.is_map()) throw ConfigError(file.path(), node.name(), "is not a map of keys", node.text(), "a map of keys");
  return node;
}

std::vector<YamlNode> repeated_section(const YamlFile& file, const YamlNode& parent, std::string_view key,
                                       std::size_t min, std::size_t max) {
  const YamlNode list = parent[key];
  const std::string bound = std::to_string(min) + " to " + std::to_string(max) + " maps of keys, one per item";
  if (list.absent() || list.is_null()) {
    if (min == 0) return {};
    throw ConfigError(file.path(), list.name(), "is missing", "", bound);
  }
  if (!list.is_sequence()) throw ConfigError(file.path(), list.name(), "is not a list", list.text(), bound);
  if (list.size() < min || list.size() > max)
    throw ConfigError(file.path(), list.name(), "has the wrong number of items", std::to_string(list.size()), bound);
  std::vector<YamlNode> items;
  for (std::size_t i = 0; i < list.size(); ++i) {
    YamlNode item = list[i];
    if (!item.is_map()) throw ConfigError(file.path(), item.name(), "is not a map of keys", item.text(), bound);
    items.push_back(item);
  }
  return items;
}

}  // namespace rsms::config
