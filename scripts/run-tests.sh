#!/usr/bin/env bash
# The README's test command (and CI's, through .ci/run): installs what is missing, builds, and runs in phases
#   1. the whole test suite on the normal build (build/)
#   2. the whole test suite again on an ASan+UBSan build (build-asan/)
#   3. every libFuzzer target for a bounded time (fuzz/run into build-fuzz/; $RSMS_FUZZ_SECONDS each, 60)
# Every phase runs even when an earlier one failed (CI shows everything at once); the exit status is 1 if any
# failed. A summary with each phase's time and result comes last.
#   scripts/run-tests.sh             all three phases (CI: 16 min measured on a quiet 2-core machine with a warm ccache)
#   scripts/run-tests.sh --quick     phase 1 only (the developer's quick path; or RSMS_QUICK=1)
#   scripts/run-tests.sh --sanitize  phase 2 only
#   scripts/run-tests.sh --fuzz      phase 3 only
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh

phases=(suite sanitize fuzz)
args="$*"  # for the results file: the command as run
case "${1:-}" in
  "") [ "${RSMS_QUICK:-0}" = 1 ] && phases=(suite) ;;
  --quick) phases=(suite) ;;
  --sanitize) phases=(sanitize) ;;
  --fuzz) phases=(fuzz) ;;
  *)
    echo "usage: scripts/run-tests.sh [--quick | --sanitize | --fuzz]" >&2
    exit 2
    ;;
esac

# One build folder's whole CTest suite. (Called in an `if`, where set -e does not apply: hence the returns.)
run_suite() {
  local build_dir=$1
  shift
  rm -f "$build_dir/ctest-output.txt"  # an earlier run's counts must never stand in for this one's
  scripts/build.sh "$build_dir" "$@" || return 1
  # A fresh build folder has no test times: borrow the normal build's, so that CTest starts the longest tests
  # first (under ASan the image tests take minutes; started last, they would run alone at the end).
  local costs=Testing/Temporary/CTestCostData.txt
  if [ ! -f "$build_dir/$costs" ] && [ -f "build/$costs" ]; then
    mkdir -p "$build_dir/Testing/Temporary" && cp "build/$costs" "$build_dir/$costs"
  fi
  # Stale Fast DDS shared-memory files of killed processes would only slow discovery; remove them first.
  command -v fastdds >/dev/null && fastdds shm clean >/dev/null 2>&1 || true
  # Its output is kept for the run's results file (scripts/run_results.py; pipefail keeps CTest's status).
  ctest --test-dir "$build_dir" -j "${RSMS_JOBS:-$(nproc)}" --output-on-failure --timeout 900 |
    tee "$build_dir/ctest-output.txt"
}

phase_suite() { run_suite build; }

phase_sanitize() {
  # new_delete_type_mismatch=0: Fast DDS 2.9's own RTPSReader/RTPSWriter destructors trip it inside libfastrtps
  # (every process that deletes a reader or writer aborted); nothing of ours does.
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:new_delete_type_mismatch=0 \
    UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    run_suite build-asan -DRSMS_SANITIZE=ON -DRSMS_BUILD_BENCH=OFF
}

fuzz_output=${RSMS_FUZZ_BUILD:-build-fuzz}.output.txt
phase_fuzz() {
  rm -f "$fuzz_output"
  fuzz/run "${RSMS_FUZZ_SECONDS:-60}" | tee "$fuzz_output"
}

declare -A title=([suite]="the test suite (build/)" [sanitize]="the test suite under ASan+UBSan (build-asan/)"
  [fuzz]="the libFuzzer targets, ${RSMS_FUZZ_SECONDS:-60} s each (build-fuzz/)")
declare -A took result
start_all=$SECONDS
n=0
for phase in "${phases[@]}"; do
  n=$((n + 1))
  echo
  echo "=== run-tests phase $n/${#phases[@]}: ${title[$phase]} ($(date -u +%H:%M:%S) UTC) ==="
  start=$SECONDS
  if "phase_$phase"; then result[$phase]=passed; else result[$phase]=FAILED; fi
  took[$phase]=$((SECONDS - start))
  echo "=== run-tests phase $n/${#phases[@]}: ${title[$phase]}: ${result[$phase]} in ${took[$phase]} s ==="
done

echo
echo "=== run-tests summary ==="
failed=0
for phase in "${phases[@]}"; do
  printf '%-8s %-7s %6d s  %s\n' "$phase" "${result[$phase]}" "${took[$phase]}" "${title[$phase]}"
  [ "${result[$phase]}" = passed ] || failed=1
done
printf '%-8s %-7s %6d s\n' total "$([ $failed = 0 ] && echo passed || echo FAILED)" $((SECONDS - start_all))

# The run's figures (phase times, test counts, fuzzer runs) with its commit: a results file a record can quote.
results_args=(--out build/run-tests-results.json --total $((SECONDS - start_all)) --command "scripts/run-tests.sh${args:+ $args}")
for phase in "${phases[@]}"; do
  results_args+=(--phase "$phase" "${result[$phase]}" "${took[$phase]}")
  case $phase in
    suite) results_args+=(--ctest suite build/ctest-output.txt) ;;
    sanitize) results_args+=(--ctest sanitize build-asan/ctest-output.txt) ;;
    fuzz) results_args+=(--fuzz "$fuzz_output") ;;
  esac
done
python3 scripts/run_results.py "${results_args[@]}" || echo "run-tests: no results file (scripts/run_results.py failed)"
exit $failed
