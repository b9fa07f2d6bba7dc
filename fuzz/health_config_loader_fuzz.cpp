// libFuzzer target for the health configuration loader (LLR-BLD-006): whatever the file holds,
// load_health_config returns a configuration or throws ConfigError (fuzz_loader). Beyond that: every value of
// a loaded configuration is within its bounds (a whole number where the table says so, thresholds not
// crossed), and writing every key back with 17 significant digits loads to the same values.
#include <cmath>
#include <cstdio>
#include <string>

#include "fuzz/fuzz_check.hpp"
#include "fuzz/loader_fuzz.hpp"
#include "health/health_config.hpp"

using namespace rsms::health;
using rsms::fuzz::fuzz_check;

namespace {
void check_loaded(const HealthConfig& config, rsms::fuzz::FuzzInputFile& saved) {
  std::string text = "%YAML:1.0\n---\n";
  for (const auto& p : health_parameters()) {
    const double v = config.get(p.key);
    fuzz_check(std::isfinite(v) && v >= p.min && v <= p.max, "a loaded value is within its bounds");
    fuzz_check(!p.whole_number || v == std::floor(v), "a loaded count is a whole number");
    char line[128];
    std::snprintf(line, sizeof line, "%s: %.17g\n", std::string(p.key).c_str(), v);
    text += line;
  }
  fuzz_check(config.get("loss_degraded_fraction") <= config.get("loss_failed_fraction"), "thresholds not crossed");
  (void)config.component_options();
  (void)describe_health_parameters(config);
  saved.write(reinterpret_cast<const std::uint8_t*>(text.data()), text.size());
  const HealthConfig again = load_health_config(saved.path());
  for (const auto& p : health_parameters()) {
    fuzz_check(again.get(p.key) == config.get(p.key), "a loaded health configuration writes back unchanged");
  }
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // The path overload (load_health_config also reads a section of another file, e.g. a deployment file).
  const auto load = [](const std::string& path) { return load_health_config(path); };
  return rsms::fuzz::fuzz_loader(data, size, load, check_loaded);
}
