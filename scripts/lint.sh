#!/usr/bin/env bash
# Checks formatting (.clang-format) and runs clang-tidy (.clang-tidy) on every project source file.
#   scripts/lint.sh [BUILD_DIR]   (needs a configured build folder for compile_commands.json; default build)
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${1:-build}
[ -f "$build_dir/compile_commands.json" ] || { echo "lint: configure $build_dir first (scripts/build.sh)"; exit 2; }
mapfile -t sources < <(git ls-files '*.cpp' '*.hpp' | grep -v '^fuzz/')
status=0
unformatted=$(clang-format --dry-run -Werror "${sources[@]}" 2>&1 | grep -oE '^[^:]+\.(cpp|hpp)' | sort -u || true)
if [ -n "$unformatted" ]; then
  echo "lint: not clang-formatted:"; echo "$unformatted" | sed 's/^/  /'; status=1
fi
mapfile -t units < <(printf '%s\n' "${sources[@]}" | grep '\.cpp$')
findings=$(printf '%s\n' "${units[@]}" | xargs -P "$(nproc)" -n 4 clang-tidy -p "$build_dir" --quiet 2>/dev/null |
  grep -E '^/.*(error|warning):' || true)
if [ -n "$findings" ]; then
  echo "$findings"; status=1
fi
[ $status -eq 0 ] && echo "lint: ${#sources[@]} files formatted, ${#units[@]} translation units pass clang-tidy"
exit $status
