#pragma once
// fuzz_loader: the body of every loader fuzzer. The input becomes a file (FuzzInputFile); `load(path)`
// either returns a value or throws ConfigError (the documented refusal, naming the file, key, value and bound:
// not a finding). Anything else, a crash, a sanitizer report, another exception or a hang, is a finding.
// A value that loads goes to `check(value, scratch)`, which tests the loader's own properties (round trips
// through `scratch`, a second file) with fuzz_check.
#include <cstddef>
#include <cstdint>
#include <optional>

#include "fuzz/fuzz_input_file.hpp"
#include "platform/config/config_error.hpp"

namespace rsms::fuzz {

template <class Load, class Check>
int fuzz_loader(const std::uint8_t* data, std::size_t size, Load load, Check check) {
  static FuzzInputFile input;
  static FuzzInputFile scratch;
  input.write(data, size);
  std::optional<decltype(load(input.path()))> value;
  try {
    value.emplace(load(input.path()));
  } catch (const config::ConfigError&) {
    return 0;
  }
  check(*value, scratch);  // outside the try: a ConfigError on reading back what a save wrote is a finding
  return 0;
}

}  // namespace rsms::fuzz
