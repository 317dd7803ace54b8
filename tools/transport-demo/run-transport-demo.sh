#!/bin/sh
# run-transport-demo.sh [BUILD_DIR]
#
# The transport demo: a Fast DDS publisher and a Cyclone DDS subscriber exchange JointState
# for a couple of seconds in a private network namespace (tools/bolter-isolated), and the
# subscriber prints what arrived. Exit status is non-zero if either side failed.
set -eu
root=$(CDPATH= cd -- "$(dirname -- "$0")/../.." && pwd)
build=${1:-$root/build}
demo=$build/tools/transport-demo/bolter-transport-demo
[ -x "$demo" ] || { echo "run-transport-demo: $demo not built" >&2; exit 2; }
if [ "${BOLTER_ISOLATED_NETNS:-}" != 1 ]; then
  exec "$root/tools/bolter-isolated" "$0" "$build"
fi
"$demo" --role sub --dds-vendor cyclone --duration 30 &
sub=$!
trap 'kill $sub 2>/dev/null || true' EXIT INT TERM
"$demo" --role pub --dds-vendor fast --duration 2
sleep 0.2
kill -TERM $sub  # the subscriber stops on SIGTERM (ShutdownSignal) and prints its summary
wait $sub
trap - EXIT INT TERM
