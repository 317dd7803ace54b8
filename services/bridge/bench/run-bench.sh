#!/usr/bin/env bash
# What bolter-bridge costs the loop (bridge_bench.py): the whole loop at 1 kHz with no bridge,
# and with the bridge and 0, 1 and 4 Foxglove clients subscribed to every channel or to the joint
# states only; printed and written to RESULTS.md beside this script (a run regenerates it).
#
#   services/bridge/bench/run-bench.sh [-b BUILD] [-t SECONDS] [-n REPEATS] [-o RESULTS_FILE] [-r ROWS]
#                                      [-c idle|normal]
#     -t  seconds per run, default 20;  -n  runs per row, default 3;  -r  rows by number (e.g. 3,5)
#     -c  the clients' scheduling: normal (default) or idle (SCHED_IDLE; bridge_bench.py)
# Run it as root (the runs get a private network namespace through tools/bolter-isolated).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../../.." && pwd)
# shellcheck source=../../../tools/bench/results.sh
. "$root/tools/bench/results.sh"
command_line=$(bench_command "$root" "$here/run-bench.sh" "$@")
build="$root/build"; seconds=20; repeats=3; results="$here/RESULTS.md"; rows=all; clients=normal
while getopts "b:t:n:o:r:c:h" o; do
  case $o in
    b) build=$OPTARG ;; t) seconds=$OPTARG ;; n) repeats=$OPTARG ;; o) results=$OPTARG ;;
    r) rows=$OPTARG ;; c) clients=$OPTARG ;;
    *) sed -n 2,10p "$0"; exit 2 ;;
  esac
done
[ -x "$build/bin/bolter-bridge" ] || { echo "run-bench: $build/bin/bolter-bridge not built (cmake --build $build --target bolter-bin-links)" >&2; exit 2; }
[ -d "$root/tests/js/node_modules/@foxglove/ws-protocol" ] || { echo "run-bench: tests/js/node_modules missing (tools/setup-deps.sh)" >&2; exit 2; }
header=$(bench_header "bolter-bridge: what it costs the loop" "$command_line")
table=$("$root/tools/bolter-isolated" python3 "$here/bridge_bench.py" "$build" "$root" "$seconds" "$repeats" "$rows" "$clients")
printf '%s\n\n%s\n' "$header" "$table" | tee "$results"
