#!/usr/bin/env bash
# The README's first command: set-up on a fresh Debian 12 machine (as root), build, then run the
# whole system on this host in a private network namespace: the machine's two booms
# (deploy/deployments/two-booms.yaml), each moving its six joints through its own goals of
# deploy/scenarios/two-booms.txt, one of them refused for the clearance between the booms.
# Prints the time until every participant matched, each goal's status, per-joint metrics of each
# boom (overshoot, settling time, final error), writes the plots build/demo-right.png and
# build/demo-left.png, and keeps the run's recording in runs/<deployment>-<UTC time>/run.bag
# (runs/latest).
#
#   tools/run-demo.sh                                   # both booms, every process on Cyclone
#   BOLTER_DEPLOYMENT=deploy/deployments/local.yaml tools/run-demo.sh    # one boom (demo.txt)
#   BOLTER_DEPLOYMENT=deploy/deployments/mixed.yaml tools/run-demo.sh    # one, half Fast DDS
#   tools/run-demo.sh --quiet                           # extra arguments go to bolter-launch
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"

tools/setup-deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
# Only the programs (linked into build/bin), not the tests (tools/run-tests.sh builds those).
cmake --build build -j "$(nproc)" --target bolter-bin-links

deployment=${BOLTER_DEPLOYMENT:-deploy/deployments/two-booms.yaml}
scenario=deploy/scenarios/demo.txt
[ "$deployment" = deploy/deployments/two-booms.yaml ] && scenario=deploy/scenarios/two-booms.txt
exec build/tools/launcher/bolter-launch "$deployment" --scenario "$scenario" --plot build/demo.png "$@"
