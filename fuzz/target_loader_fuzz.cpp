// libFuzzer target for the target loader (LLR-BLD-004): whatever the file holds, load_target returns a target
// or throws ConfigError (fuzz_loader). Beyond that: a target that loads passes validate_target_model, saves,
// and loads back unchanged.
#include "components/estimation/target_file.hpp"
#include "fuzz/fuzz_check.hpp"
#include "fuzz/loader_fuzz.hpp"

using namespace rsms::estimation;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return rsms::fuzz::fuzz_loader(
      data, size, load_target, [](const TargetModel& target, rsms::fuzz::FuzzInputFile& saved) {
        validate_target_model(target, "loaded target");
        save_target(saved.path(), target);
        const TargetModel again = load_target(saved.path());
        rsms::fuzz::fuzz_check(again.pattern == target.pattern && again.L1_mm == target.L1_mm &&
                                   again.L2_mm == target.L2_mm && again.p_f0_hub == target.p_f0_hub,
                               "a loaded target saves and loads back unchanged");
      });
}
