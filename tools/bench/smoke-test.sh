#!/bin/sh
# smoke-test.sh TOOL: runs bolter-bench-rtt with a tiny count on two rows (one project transport
# row and the raw-API row it is compared with) and checks that it exits 0 and prints the table
# with both rows measured and the comparison column filled. No timing is asserted.
set -eu
tool=$1
out=$(mktemp)
json=$(mktemp)
trap 'rm -f "$out" "$json"' EXIT
rows='raw/cyclone-cyclone/control,transport/cyclone-cyclone/control'
"$tool" --round-trips 200 --warmup 20 --rows "$rows" --json "$json" >"$out"
cat "$out"
fail() { echo "bench smoke: $*" >&2; exit 1; }
grep -q '^setup .*median .*p99 .*max' "$out" || fail "no table header"
grep -q '^raw/cyclone-cyclone/control  *200 ' "$out" || fail "raw row missing or not 200 round trips"
grep -Eq '^transport/cyclone-cyclone/control  *200 .*%  (PASS|MISS)$' "$out" ||
  fail "transport row missing, not 200 round trips, or without its overhead verdict"
grep -q FAILED "$out" && fail "a row failed"
grep -q '"rows"' "$json" || fail "--json wrote no rows"
echo "bench smoke: ok"
