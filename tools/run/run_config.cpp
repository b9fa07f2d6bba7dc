#include "tools/run/run_config.hpp"

#include <array>
#include <cmath>
#include <sstream>

#include "platform/config/parameter_table.hpp"
#include "platform/config/yaml_file.hpp"

namespace rsms::tools {

namespace {

constexpr std::array<std::string_view, 3> kPatterns{"A", "B", "C"};

// Every key of the run configuration: the one declaration (tools/docs/run.md shows it, a test keeps the two equal).
constexpr std::array kParameters{
    config::Parameter{"rpm", "rev/min", 293.0, 100.0, 500.0, "rotor speed, constant"},
    config::Parameter{"noise_px", "px", 0.05, 0.0, 2.0, "1-sigma centroid noise of the simulated cameras"},
    config::Parameter{"byte_error_rate", "1/byte", 0.0, 0.0, 0.1,
                      "probability of a flipped bit per byte on the camera links"},
    config::Parameter{"drop_rate", "1/frame", 0.0, 0.0, 0.5, "probability that a camera drops a frame"},
    config::Parameter{"processing_delay_ms", "ms", 20.0, 0.0, 25.0, "trigger to first byte (paper §4.3)"},
    config::Parameter{"seed", "-", 1.0, 0.0, 2147483647.0, "seed of the noise and the faults", true},
    config::Parameter{"blade_id", "-", 0.0, 0.0, 4.0, "the blade this stereo system looks at", true},
    config::Parameter{"pattern", "-", 2.0, 0.0, 2.0, "target pattern A, B or C", false, kPatterns},
};

constexpr config::ParameterWording kWording{"is not a key of the run configuration",
                                            "a key listed in tools/docs/run.md", "is out of range", false};

RunConfig from_values(const config::ParameterValues& v) {
  RunConfig c;
  c.rig.rpm = v.get("rpm");
  c.rig.noise_px = v.get("noise_px");
  c.rig.byte_error_rate = v.get("byte_error_rate");
  c.rig.drop_rate = v.get("drop_rate");
  c.rig.processing_delay_ms = v.get("processing_delay_ms");
  c.rig.seed = static_cast<std::uint64_t>(v.get("seed"));
  c.rig.blade_id = static_cast<std::uint16_t>(v.get("blade_id"));
  const std::string_view p = v.text("pattern");
  c.rig.pattern = p == "A" ? estimation::Pattern::A : p == "B" ? estimation::Pattern::B : estimation::Pattern::C;
  return c;
}

}  // namespace

std::span<const config::Parameter> run_parameters() { return kParameters; }

RunConfig default_run_config() { return from_values(config::ParameterValues(kParameters, kWording)); }

RunConfig load_run_config(const std::string& path) {
  config::ParameterValues values(kParameters, kWording);
  values.load(config::read_map_file(path, "the keys in tools/docs/run.md"));
  return from_values(values);
}

std::string to_yaml(const RunConfig& c) {
  std::ostringstream s;
  s << "%YAML:1.0\n---\n";
  s << "rpm: " << c.rig.rpm << "\n";
  s << "noise_px: " << c.rig.noise_px << "\n";
  s << "byte_error_rate: " << c.rig.byte_error_rate << "\n";
  s << "drop_rate: " << c.rig.drop_rate << "\n";
  s << "processing_delay_ms: " << c.rig.processing_delay_ms << "\n";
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
