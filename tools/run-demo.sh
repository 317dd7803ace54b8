#!/usr/bin/env bash
# The README's first command: set-up on a fresh Debian 12 machine (as root), build, then run the
# whole system on this host in a private network namespace, moving all six joints through the
# demo scenario. Prints the time until every participant matched, each goal's status, per-joint
# metrics (overshoot, settling time, final error), and writes the plot build/demo.png.
#
#   tools/run-demo.sh                                   # deploy/deployments/local.yaml (Cyclone)
#   BOLTER_DEPLOYMENT=deploy/deployments/mixed.yaml tools/run-demo.sh   # half Fast, half Cyclone
#   tools/run-demo.sh --quiet                           # extra arguments go to bolter-launch
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"

tools/setup-deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
# Only what the demo runs (the full build with tests is tools/run-tests.sh).
cmake --build build -j "$(nproc)" --target bolter-launch bolter-plant-emulator \
  bolter-joint-controller bolter-shaper bolter-planner

exec build/tools/launcher/bolter-launch "${BOLTER_DEPLOYMENT:-deploy/deployments/local.yaml}" \
  --scenario deploy/scenarios/demo.txt --plot build/demo.png "$@"
