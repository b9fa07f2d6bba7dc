#!/usr/bin/env bash
# The README's main-job command: installs what is missing, builds, and runs the main job.
# Today the largest slice of the chain that runs end to end is the measurement core on the virtual rig's
# geometry: the paper's 40 accuracy-test poses (Table 3) projected through the virtual-rig cameras with
# centroid noise, matched, triangulated, solved and checked (`rsms accuracy --mode centroids`).
# When `rsms run` (the whole chain on DDS) lands, this script runs it instead.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh build
mkdir -p build/main-job
exec build/bin/rsms accuracy --mode centroids --pattern C --json build/main-job/accuracy-pattern-C.json "$@"
