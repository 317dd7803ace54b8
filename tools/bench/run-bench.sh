#!/bin/sh
# run-bench.sh [bolter-bench-rtt options]: builds bolter-bench-rtt (Release-like, in
# $BOLTER_BENCH_BUILD_DIR, default <repo>/build-bench) and runs it inside a private network
# namespace (tools/bolter-isolated: only lo, the deploy/dds loopback configs for both vendors).
#
#   tools/bench/run-bench.sh                          # every row, 20 000 round trips each
#   tools/bench/run-bench.sh --rows 'udp,*/cyclone-cyclone/*' --json out.json
#   tools/bench/run-bench.sh --help
set -eu
root=$(CDPATH= cd -- "$(dirname -- "$0")/../.." && pwd)
build=${BOLTER_BENCH_BUILD_DIR:-$root/build-bench}
if [ ! -f "$build/CMakeCache.txt" ]; then
  gen=""
  command -v ninja >/dev/null 2>&1 && gen="-G Ninja"
  # shellcheck disable=SC2086
  cmake -S "$root" -B "$build" $gen -DCMAKE_BUILD_TYPE=RelWithDebInfo -DBOLTER_BUILD_BENCHMARKS=ON >/dev/null
fi
log=$(mktemp)
if ! cmake --build "$build" --target bolter-bench-rtt -j "$(nproc)" >"$log" 2>&1; then
  cat "$log" >&2
  rm -f "$log"
  echo "run-bench: building bolter-bench-rtt in $build failed" >&2
  exit 1
fi
rm -f "$log"
exec "$root/tools/bolter-isolated" "$build/tools/bench/bolter-bench-rtt" "$@"
