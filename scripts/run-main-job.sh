#!/usr/bin/env bash
# The README's main-job command: installs what is missing, builds, and runs the main job, `rsms run`: the whole
# chain on the built-in virtual rig (rotor, trigger generator, simulated cameras on pseudo-terminals,
# acquisition, estimation, harmonics, health), publishing every topic on DDS over loopback.
# It runs for 60 s here (extra arguments go to `rsms run`, e.g. --duration 600); `build/bin/rsms run` alone runs
# until Ctrl-C. Watch it from another terminal with `build/bin/rsms pai`.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh build
mkdir -p build/main-job
exec build/bin/rsms run --duration 60 --json build/main-job/run-summary.json "$@"
