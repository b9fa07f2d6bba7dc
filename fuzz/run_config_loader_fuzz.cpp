// libFuzzer target for the `rsms run` configuration loader (LLR-BLD-005): whatever the file holds,
// load_run_config returns a configuration or throws ConfigError (fuzz_loader). Beyond that: the YAML text of a
// loaded configuration (what the recorder stores) loads back to the same text.
#include <string>

#include "fuzz/fuzz_check.hpp"
#include "fuzz/loader_fuzz.hpp"
#include "tools/run/run_config.hpp"

using namespace rsms::tools;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return rsms::fuzz::fuzz_loader(
      data, size, load_run_config, [](const RunConfig& config, rsms::fuzz::FuzzInputFile& saved) {
        const std::string text = to_yaml(config);
        saved.write(reinterpret_cast<const std::uint8_t*>(text.data()), text.size());
        rsms::fuzz::fuzz_check(to_yaml(load_run_config(saved.path())) == text,
                               "the YAML of a loaded run configuration loads back to itself");
      });
}
