#include "tools/run/run_config.hpp"

#include <cmath>
#include <limits>
#include <set>
#include <sstream>

#include "platform/config/config_error.hpp"
#include "platform/config/yaml_file.hpp"

namespace rsms::tools {

namespace {

struct NumberKey {
  const char* name;
  double min, max;
  double SimulatedAcquisitionOptions::*field;
};
constexpr NumberKey kNumbers[] = {
    {"rpm", 100.0, 500.0, &SimulatedAcquisitionOptions::rpm},
    {"noise_px", 0.0, 2.0, &SimulatedAcquisitionOptions::noise_px},
    {"byte_error_rate", 0.0, 0.1, &SimulatedAcquisitionOptions::byte_error_rate},
    {"drop_rate", 0.0, 0.5, &SimulatedAcquisitionOptions::drop_rate},
    {"processing_delay_ms", 0.0, 25.0, &SimulatedAcquisitionOptions::processing_delay_ms},
};

std::string number_text(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

RunConfig default_run_config() { return RunConfig{}; }

RunConfig load_run_config(const std::string& path) {
  using config::ConfigError;
  const config::YamlFile fs = config::read_map_file(path, "the keys in tools/docs/run.md");
  RunConfig config = default_run_config();
  std::set<std::string> known{"seed", "pattern", "blade_id"};
  for (const auto& key : kNumbers) known.insert(key.name);
  for (const std::string& name : fs.keys()) {
    if (known.count(name) == 0)
      throw ConfigError(path, name, "is not a key of the run configuration", "", "a key listed in tools/docs/run.md");
  }
  for (const auto& key : kNumbers) {
    const config::YamlNode node = fs[key.name];
    if (node.absent()) continue;
    if (!node.is_number()) throw ConfigError(path, key.name, "is not a number", "", "a number");
    const double v = node.number();
    if (!std::isfinite(v) || v < key.min || v > key.max) {
      throw ConfigError(path, key.name, "is out of range", number_text(v),
                        "[" + number_text(key.min) + ", " + number_text(key.max) + "]");
    }
    config.rig.*key.field = v == 0.0 ? 0.0 : v;  // -0 (in range) is 0: written back as 0, not as "-0"
  }
  if (const config::YamlNode node = fs["seed"]; !node.absent()) {
    if (!node.is_integer() || node.integer() < 0 || node.integer() > std::numeric_limits<int>::max())
      throw ConfigError(path, "seed", "is not a valid seed", "", "an integer >= 0");
    config.rig.seed = static_cast<std::uint64_t>(node.integer());
  }
  if (const config::YamlNode node = fs["blade_id"]; !node.absent()) {
    const long long v = node.is_integer() ? node.integer() : -1;
    if (v < 0 || v > 4) {
      throw ConfigError(path, "blade_id", "is out of range", node.is_integer() ? std::to_string(v) : "",
                        "an integer 0..4");
    }
    config.rig.blade_id = static_cast<std::uint16_t>(v);
  }
  if (const config::YamlNode node = fs["pattern"]; !node.absent()) {
    const std::string p = node.is_text() ? node.text() : "";
    if (p != "A" && p != "B" && p != "C") throw ConfigError(path, "pattern", "is not a pattern", p, "A, B or C");
    config.rig.pattern = p == "A" ? estimation::Pattern::A : p == "B" ? estimation::Pattern::B : estimation::Pattern::C;
  }
  return config;
}

std::string to_yaml(const RunConfig& c) {
  std::ostringstream s;
  s << "%YAML:1.0\n---\n";
  for (const auto& key : kNumbers) s << key.name << ": " << c.rig.*key.field << "\n";
  s << "seed: " << c.rig.seed << "\n";
  s << "blade_id: " << c.rig.blade_id << "\n";
  s << "pattern: \""
    << (c.rig.pattern == estimation::Pattern::A   ? "A"
        : c.rig.pattern == estimation::Pattern::B ? "B"
                                                  : "C")
    << "\"\n";
  return s.str();
}

}  // namespace rsms::tools
