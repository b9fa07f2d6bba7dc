#!/usr/bin/env bash
# The README's test command: installs what is missing, builds, and runs the whole test suite with CTest.
#   scripts/run-tests.sh            the suite on the normal build (build/)
#   scripts/run-tests.sh --sanitize the suite on an ASan+UBSan build (build-asan/)
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh

build_dir=build
cmake_options=()
if [ "${1:-}" = "--sanitize" ]; then
  build_dir=build-asan
  cmake_options=(-DRSMS_SANITIZE=ON -DRSMS_BUILD_BENCH=OFF)
  # new_delete_type_mismatch=0: Fast DDS 2.9's own RTPSReader/RTPSWriter destructors trip it inside libfastrtps
  # (every process that deletes a reader or writer aborted); nothing of ours does.
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:new_delete_type_mismatch=0
  export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
fi
scripts/build.sh "$build_dir" "${cmake_options[@]}"
# Stale Fast DDS shared-memory files of killed processes would only slow discovery; remove them first.
command -v fastdds >/dev/null && fastdds shm clean >/dev/null 2>&1 || true
ctest --test-dir "$build_dir" -j "${RSMS_JOBS:-$(nproc)}" --output-on-failure --timeout 900
