#!/usr/bin/env bash
# Lockstep benchmark of the distributed loop, printed as a table (issue 7's benchmark rows):
#   shape-*  the floors' shape: plant emulator + six controller processes (lockstep-floors.md)
#   full-*   the whole loop: + shaper + planner (9 processes)
# For each row: lockstep ticks/s (median and range over the repeats), time from launch until
# every process printed READY (all its endpoints matched), and CPU per tick of all processes
# (user + system from wait4, start-up included).
#
#   tools/launcher/bench/run-bench.sh [-b BUILD_DIR] [-n REPEATS] [-t SECONDS] [ROW...]
# Rows run interleaved (row1 row2 ... row1 row2 ...) so that load drifts hit all rows alike.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../../.." && pwd)
build="$root/build"; repeats=3; seconds=5
while getopts "b:n:t:h" o; do
  case $o in
    b) build=$OPTARG ;; n) repeats=$OPTARG ;; t) seconds=$OPTARG ;;
    *) sed -n 2,10p "$0"; exit 2 ;;
  esac
done
shift $((OPTIND - 1))
rows=("$@")
[ ${#rows[@]} -gt 0 ] || rows=(shape-cyclone shape-cyclone-reliable shape-fast shape-mixed full-cyclone full-fast full-mixed)
launch="$build/tools/launcher/bolter-launch"
[ -x "$launch" ] || { echo "run-bench: $launch not built (cmake --build $build)" >&2; exit 2; }
out=$(mktemp -d /tmp/bolter-bench-XXXXXX)
trap 'rm -rf "$out"' EXIT

for r in $(seq 1 "$repeats"); do
  for row in "${rows[@]}"; do
    log="$out/$row.$r.log"
    "$launch" "$here/$row.yaml" --duration "$seconds" --quiet >"$log" 2>&1 || echo "run-bench: $row run $r failed (see below)" >&2
  done
done

median() { sort -g | awk '{a[NR]=$1} END {if (NR == 0) {print "-"; exit} m = (NR % 2) ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2; printf "%.0f", m}'; }
range() { sort -g | awk 'NR==1{lo=$1} {hi=$1} END {if (NR) printf "%.0f-%.0f", lo, hi; else print "-"}'; }
median3() { sort -g | awk '{a[NR]=$1} END {if (NR == 0) {print "-"; exit} m = (NR % 2) ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2; printf "%.3f", m}'; }

printf "\nlockstep, %s s simulated (%d ticks) per run, %d runs per row, %s, load %s\n" "$seconds" \
  "$(awk -v s="$seconds" 'BEGIN{printf "%d", s*1000}')" "$repeats" "$(nproc) CPUs" "$(cut -d' ' -f1-3 /proc/loadavg)"
printf "| %-22s | %5s | %-24s | %-16s | %-12s | %s |\n" "row" "procs" "ticks/s median (min-max)" "ready s median" "CPU us/tick" "failed runs"
printf "|%s|%s|%s|%s|%s|%s|\n" "------------------------" "-------" "--------------------------" "------------------" "--------------" "-------------"
for row in "${rows[@]}"; do
  rates=(); readys=(); cpus=(); failed=0; procs="-"
  for r in $(seq 1 "$repeats"); do
    log="$out/$row.$r.log"
    if ! grep -q "bolter-launch: OK" "$log"; then failed=$((failed + 1)); continue; fi
    rate=$(grep -o 'ticks_per_s=[0-9.]*' "$log" | head -1 | cut -d= -f2)
    ticks=$(grep -o ' ticks=[0-9]*' "$log" | head -1 | cut -d= -f2)
    ready=$(grep -o 'ready [0-9.]* s after launch' "$log" | awk '{print $2}')
    cpu=$(grep -o 'CPU (user+sys) of all processes: [0-9.]* s' "$log" | awk '{print $6}')
    procs=$(grep -o 'all [0-9]* processes ready' "$log" | awk '{print $2}')
    rates+=("$rate"); readys+=("$ready")
    cpus+=("$(awk -v c="$cpu" -v t="$ticks" 'BEGIN{printf "%.0f", 1e6 * c / t}')")
  done
  printf "| %-22s | %5s | %-24s | %-16s | %-12s | %s |\n" "$row" "$procs" \
    "$(printf '%s\n' "${rates[@]:-}" | grep . | median) ($(printf '%s\n' "${rates[@]:-}" | grep . | range))" \
    "$(printf '%s\n' "${readys[@]:-}" | grep . | median3)" \
    "$(printf '%s\n' "${cpus[@]:-}" | grep . | median)" "$failed"
done
for f in "$out"/*.log; do
  grep -q "bolter-launch: OK" "$f" || { echo "--- $(basename "$f")"; tail -5 "$f"; }
done
