#!/bin/sh
# load-bench.sh [-b BUILD] [-o RESULTS_FILE]: runs the load-robustness grid (`bolter-analyze
# bench-load` of BUILD, default <repo>/build: common/simulation's load_robustness.hpp) and writes
# LOAD-RESULTS.md beside this script (or RESULTS_FILE): a header with the command line and the
# machine, then the setup, the summary, the verdict on the paper's load claim and every case.
# The figures are a deterministic simulation, not timings: a run on the same build regenerates
# the same tables.
set -eu
here=$(CDPATH= cd -- "$(dirname -- "$0")" && pwd)
root=$(CDPATH= cd -- "$here/../.." && pwd)
# shellcheck source=results.sh
. "$here/results.sh"
command_line=$(bench_command "$root" "$here/load-bench.sh" "$@")
build=$root/build results=$here/LOAD-RESULTS.md
while getopts "b:o:h" o; do
  case $o in
    b) build=$OPTARG ;; o) results=$OPTARG ;;
    *) sed -n 2,7p "$0"; exit 2 ;;
  esac
done
exe=$build/tools/analyze/bolter-analyze
[ -x "$exe" ] || { echo "load-bench: $exe not built (cmake --build $build --target bolter-analyze)" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$exe" bench-load --out "$work/body.md" >"$work/log" 2>&1 ||
  { cat "$work/log" >&2; echo "load-bench: bench-load failed" >&2; exit 1; }
{
  printf '# Load robustness: PD, FO-PD^μ, FO-PI^λD^μ over payload, plant gain and a constant load\n\n'
  printf 'Written by the command below, which regenerates this whole file (a deterministic\n'
  printf 'simulation: the figures do not depend on the machine beyond floating-point rounding).\n\n'
  printf -- '- command: `%s`\n' "$command_line"
  printf -- '- machine: %s CPUs (`nproc`), %s\n\n' "$(nproc)" "$(uname -m)"
  cat "$work/body.md"
} >"$results"
echo "load-bench: wrote $results" >&2
