#!/usr/bin/env bash
# What the second boom costs: the whole loop of one boom (full-cyclone.yaml: plant emulator, six
# controllers, shaper, planner; 6 joints) beside both booms' (full-cyclone-two-booms.yaml: two
# plants, twelve controllers, two shapers, one planner for both; 12 joints), lockstep and in
# real time at 1 kHz, every process on Cyclone DDS. CPU per tick of all processes from tick 0 to
# the end (the launcher's "CPU from tick 0" line), median over the runs, and the two booms'
# cost as a multiple of one boom's (target: <= 2.1, linear in the joints). The control row
# runs two one-boom systems at once (two launchers, each in its own namespace): what two loops
# of six joints cost on this machine when they share its cores, with nothing shared between
# them. A run's fixed costs after tick 0 (discovery still under way, the shutdown) are spread
# over its ticks: the lockstep runs default to 30 s so that they stay small. Prints the table
# and writes it to BOOMS-RESULTS.md beside this script (a run regenerates it).
#
#   tools/launcher/bench/booms-bench.sh [-b BUILD] [-n REPEATS] [-t SECONDS] [-r RT_SECONDS]
#                                       [-o RESULTS_FILE]
#     -n  runs per row, default 3;  -t  simulated seconds per lockstep run, default 30
#     -r  wall-clock seconds per real-time run, default 30 (0: lockstep only)
# Rows run interleaved (one, two, the control, one, ...). Run it as root: every run gets its own network
# namespace (bolter-launch).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../../.." && pwd)
# shellcheck source=../../bench/results.sh
. "$root/tools/bench/results.sh"
command_line=$(bench_command "$root" "$here/booms-bench.sh" "$@")
build="$root/build"; repeats=3; seconds=30; rt_seconds=30; results="$here/BOOMS-RESULTS.md"
while getopts "b:n:t:r:o:h" o; do
  case $o in
    b) build=$OPTARG ;; n) repeats=$OPTARG ;; t) seconds=$OPTARG ;; r) rt_seconds=$OPTARG ;;
    o) results=$OPTARG ;;
    *) sed -n 2,19p "$0"; exit 2 ;;
  esac
done
launch="$build/tools/launcher/bolter-launch"
[ -x "$launch" ] || { echo "booms-bench: $launch not built (cmake --build $build)" >&2; exit 2; }
out=$(mktemp -d /tmp/bolter-booms-bench-XXXXXX)
trap 'rm -rf "$out"' EXIT
# The real-time variants: the same files in mode realtime, their relative paths made absolute.
for f in full-cyclone full-cyclone-two-booms; do
  sed -e 's/^mode: lockstep/mode: realtime/' -e "s|\.\./\.\./\.\./|$root/|" "$here/$f.yaml" \
    >"$out/rt-$f.yaml"
done

run() {  # ROW RUN
  local row=$1 r=$2
  case $row in
    rt-*) "$launch" "$out/$row.yaml" --duration "$rt_seconds" --quiet ;;
    # Each in a fresh namespace of its own: a launcher already inside one (ctest's) stays there,
    # and two systems on one domain would read each other's samples.
    pair) "$root/tools/bolter-isolated" "$launch" "$here/full-cyclone.yaml" --duration "$seconds" \
        --quiet >"$out/$row.$r.b.log" 2>&1 &
      "$root/tools/bolter-isolated" "$launch" "$here/full-cyclone.yaml" --duration "$seconds" --quiet
      local first=$?
      wait $! || echo "booms-bench: $row run $r (second system) failed (see $out)" >&2
      [ "$first" = 0 ] ;;
    *) "$launch" "$here/$row.yaml" --duration "$seconds" --quiet ;;
  esac >"$out/$row.$r.log" 2>&1 || echo "booms-bench: $row run $r failed (see $out)" >&2
}
rows=(full-cyclone full-cyclone-two-booms pair)
[ "$rt_seconds" = 0 ] || rows+=(rt-full-cyclone rt-full-cyclone-two-booms)
for r in $(seq 1 "$repeats"); do
  for row in "${rows[@]}"; do run "$row" "$r"; done
done

# us of CPU per tick of one run, from tick 0 to the end (empty when the run failed); of a pair
# run, both systems' CPU over one system's ticks.
per_tick() {
  local logs=("$1") log cpu ticks
  case $1 in */pair.*) logs+=("${1%.log}.b.log") ;; esac
  for log in "${logs[@]}"; do grep -q "bolter-launch: OK" "$log" || return 0; done
  cpu=$(cat "${logs[@]}" | grep -o 'CPU from tick 0 to the end: [0-9.]* s' | awk '{s += $8} END {print s}')
  ticks=$(grep -o 'run ended at tick [0-9]*' "$1" | awk '{print $5}')
  [ -n "$cpu" ] && [ -n "$ticks" ] && awk -v c="$cpu" -v t="$ticks" 'BEGIN{printf "%.1f\n", 1e6 * c / t}'
}
# "-" when no run of the row succeeded.
median() { { grep . || true; } | sort -g | awk '{a[NR]=$1} END {if (NR == 0) {print "-"; exit} m = (NR % 2) ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2; printf "%.1f", m}'; }
declare -A cpu_of
for row in "${rows[@]}"; do
  cpu_of[$row]=$(for r in $(seq 1 "$repeats"); do per_tick "$out/$row.$r.log"; done | median)
done
table() {
  printf "CPU per tick from tick 0, %d runs per row (medians); lockstep %s s simulated per run, real time %s s at 1 kHz\n\n" \
    "$repeats" "$seconds" "$rt_seconds"
  printf "| %-10s | %-28s | %-30s | %-24s | %-34s |\n" mode "one boom, 6 joints (us/tick)" \
    "two booms, 12 joints (us/tick)" "two / one (<= 2.1)" "control: two one-boom systems at once"
  printf "|%s|%s|%s|%s|%s|\n" ------------ ------------------------------ -------------------------------- \
    -------------------------- ------------------------------------
  for mode in lockstep realtime; do
    local one=full-cyclone two=full-cyclone-two-booms
    [ "$mode" = realtime ] && { one=rt-$one; two=rt-$two; }
    [ -n "${cpu_of[$one]:-}" ] || continue
    local a=${cpu_of[$one]} b=${cpu_of[$two]} verdict="-"
    if [ "$a" != "-" ] && [ "$b" != "-" ]; then
      verdict=$(awk -v a="$a" -v b="$b" 'BEGIN{r = b / a; printf "%.2f %s", r, (r <= 2.1 ? "PASS" : "MISS")}')
    fi
    local control="-"
    if [ "$mode" = lockstep ] && [ "${cpu_of[pair]:-"-"}" != "-" ] && [ "$a" != "-" ]; then
      control=$(awk -v a="$a" -v p="${cpu_of[pair]}" 'BEGIN{printf "%.1f (%.2f x one)", p, p / a}')
    fi
    printf "| %-10s | %-28s | %-30s | %-24s | %-34s |\n" "$mode" "$a" "$b" "$verdict" "$control"
  done
}
header=$(bench_header "What the second boom costs: CPU per tick for 12 joints against 6" "$command_line")
printf '%s\n\n%s\n' "$header" "$(table)" | tee "$results"
