#!/bin/sh
# booms-bench-smoke-test.sh BUILD_DIR: runs tools/launcher/bench/booms-bench.sh briefly (one
# run per row, lockstep and real time) and checks that both rows come out measured with the
# ratio and its verdict, on stdout and in the results file (-o, with its header). No timing is
# asserted.
set -eu
root=$(CDPATH= cd -- "$(dirname -- "$0")/../.." && pwd)
out=$(mktemp)
results=$(mktemp)
trap 'rm -f "$out" "$results"' EXIT
"$root/tools/launcher/bench/booms-bench.sh" -b "$1" -n 1 -t 1 -r 2 -o "$results" >"$out" 2>&1
cat "$out"
fail() { echo "booms bench smoke: $*" >&2; exit 1; }
for mode in lockstep realtime; do
  grep -Eq "^\| $mode +\| [0-9.]+ +\| [0-9.]+ +\| [0-9.]+ (PASS|MISS) " "$out" ||
    fail "$mode row without both figures and the ratio"
done
grep -q '^# What the second boom costs' "$results" || fail "results file without its header"
grep -Eq '^\| realtime ' "$results" || fail "results file without the table"
