#pragma once
// fuzz_check: a property of the code under test that the fuzzer found broken. Prints what, then aborts, so
// that libFuzzer saves the input as a crash artifact (a plain assert would vanish under NDEBUG).
#include <cstdio>
#include <cstdlib>

namespace rsms::fuzz {

inline void fuzz_check(bool ok, const char* what) {
  if (ok) return;
  std::fprintf(stderr, "fuzz_check failed: %s\n", what);
  std::abort();
}

}  // namespace rsms::fuzz
