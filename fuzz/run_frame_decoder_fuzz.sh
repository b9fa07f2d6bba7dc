#!/usr/bin/env bash
# Builds the camera link decoder fuzzer with clang and runs it for a bounded time (default 60 s).
# Usage: fuzz/run_frame_decoder_fuzz.sh [SECONDS] [BUILD_DIR]     exit status: libFuzzer's (0 = no finding)
set -euo pipefail
seconds=${1:-60}
root=$(cd "$(dirname "$0")/.." && pwd)
build=${2:-$root/build-fuzz}
if [ ! -f "$build/build.ninja" ]; then
  CXX=clang++ cmake -S "$root" -B "$build" -G Ninja -DRSMS_FUZZ=ON -DRSMS_BUILD_TESTS=OFF -DRSMS_BUILD_BENCH=OFF >/dev/null
fi
cmake --build "$build" -j2 --target frame_decoder_fuzz
corpus="$build/fuzz-corpus/frame_decoder"
mkdir -p "$corpus"
# Seed: one valid 8-blob frame (the ICD's example layout), so the fuzzer starts from the interesting path.
printf '\x00\xeb\x90\x14\x01\x00\x01\x23\x45\x06\x00\x02\x50\x20\x3c\x10\x00\x99\x00\x01\x77\xff\xff\xff\x18\xff' \
  >"$corpus/seed-icd-example"
exec "$build/fuzz/frame_decoder_fuzz" -max_total_time="$seconds" -max_len=4096 -print_final_stats=1 \
  -artifact_prefix="$build/" "$corpus"
