#!/bin/sh
# bench_smoke.sh BENCH: the recorder benchmark on tiny runs. Every row must print a rate, and
# the DDS rows must have every sample recorded and acknowledged (the batched row would wait
# 60 s and say "not all acknowledged" if a batching writer were not flushed before waiting
# for acknowledgements). No rate is asserted (that is the benchmark's job on a quiet machine).
set -eu
out=$("$1" --seconds 0.3 --rows storage,storage-mcap,dds-cyclone,dds-cyclone-batched 2>&1) ||
  { echo "$out"; echo "recorder bench smoke: FAIL: exit non-zero"; exit 1; }
echo "$out"
fail() { echo "recorder bench smoke: FAIL: $*"; exit 1; }
for row in storage storage-mcap dds-cyclone dds-cyclone-batched; do
  echo "$out" | grep -Eq "^\| $row +\| +[0-9]+ \|" || fail "no rate for row $row"
done
for row in dds-cyclone dds-cyclone-batched; do
  echo "$out" | grep -Eq "^\| $row +\| +[0-9]+ \| [0-9]+ published, [0-9]+ recorded \(0 lost\) in [0-9.]+ s \|$" ||
    fail "row $row lost samples or was not acknowledged"
done
# A row that fails is reported as failed, the others still run, and the exit code says so:
# here the recorder is a program that exits at once (never READY).
rc=0
out=$("$1" --seconds 0.3 --rows dds-cyclone,storage --recorder /bin/false 2>&1) || rc=$?
echo "$out"
[ "$rc" -eq 1 ] || fail "a failed row must make the bench exit 1 (got $rc)"
echo "$out" | grep -Eq "^\| dds-cyclone +\| +failed \| the recorder was not READY" ||
  fail "the failed dds-cyclone row is not reported as failed"
echo "$out" | grep -Eq "^\| storage +\| +[0-9]+ \|" || fail "the row after a failed one did not run"
# The script around it writes the table to its results file after a header.
here=$(CDPATH= cd -- "$(dirname -- "$0")" && pwd)
build=$(CDPATH= cd -- "$(dirname -- "$1")/../.." && pwd)
results=$(mktemp)
trap 'rm -f "$results"' EXIT
out=$("$here/../bench/run-bench.sh" -b "$build" -o "$results" --seconds 0.3 --rows storage 2>&1) ||
  { echo "$out"; fail "run-bench.sh exited non-zero"; }
grep -Eq '^- command: `services/recorder/bench/run-bench.sh -b .* --seconds 0.3 --rows storage`$' "$results" ||
  fail "results file without the command line"
grep -Eq "^- machine: $(nproc) CPUs " "$results" || fail "results file without the CPU count"
grep -Eq '^- date: [0-9]{4}-[0-9]{2}-[0-9]{2} [0-9]{2}:[0-9]{2} UTC$' "$results" ||
  fail "results file without the date"
grep -Eq "^\| storage +\| +[0-9]+ \|" "$results" || fail "results file without the storage row"
echo "recorder bench smoke: ok"
