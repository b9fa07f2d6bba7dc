#!/usr/bin/env bash
# Configures and builds RSMS into a build folder (default: build). Shared by the README's two commands.
#   scripts/build.sh [BUILD_DIR] [extra cmake -D options...]
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${1:-build}
shift || true
jobs=${RSMS_JOBS:-$(nproc)}
# ccache hits across build folders and clones (CI builds a fresh clone elsewhere): paths are hashed relative
# to the repository, and the working directory is left out of the hash.
export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$PWD} CCACHE_NOHASHDIR=${CCACHE_NOHASHDIR:-true}
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo "$@" >"$build_dir.configure.log" 2>&1 ||
  { cat "$build_dir.configure.log"; exit 1; }
echo "build: compiling into $build_dir/ with $jobs jobs (ccache: $(command -v ccache >/dev/null && echo on || echo off))"
cmake --build "$build_dir" -j "$jobs"
