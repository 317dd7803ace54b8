#!/usr/bin/env bash
# Soak benchmark (issue 5): the whole system in real time at 1 kHz for a long run, recorded in
# full, moving back and forth between two poses every 2 s. Prints a table (not a timed test):
#   per process: RSS after the warm-up and at the end, and the growth (target < 1 MiB);
#   the loop: plant ticks, ticks with all six commands on time, late/missing commands;
#   the recording: samples, and samples lost (holes in any writer's sequence numbers; target 0).
#
#   tools/launcher/bench/soak.sh [-b BUILD_DIR] [-d SECONDS (600)] [-w WARMUP_S (30)] [-k]
#
# Mixed vendors as in recorder.zero_loss_realtime: plant and controllers 1-3 on Cyclone,
# controllers 4-6, shaper and planner on Fast DDS, the recorder on Cyclone. Runs in a private
# network namespace (the launcher isolates itself). -k keeps the run directory.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../../.." && pwd)
build=$root/build seconds=600 warmup=30 keep=0
while getopts "b:d:w:kh" o; do
  case $o in
    b) build=$(cd "$OPTARG" && pwd) ;;
    d) seconds=$OPTARG ;;
    w) warmup=$OPTARG ;;
    k) keep=1 ;;
    *) sed -n '2,12p' "$0"; exit 2 ;;
  esac
done
awk -v d="$seconds" -v w="$warmup" 'BEGIN { exit !(d + 0 > 0 && w + 0 >= 0 && w + 10 < d + 0) }' ||
  { echo "soak: need SECONDS > WARMUP_S + 10 > 10 (got -d $seconds -w $warmup)" >&2; exit 2; }
launch=$build/tools/launcher/bolter-launch bag=$build/tools/bag/bolter-bag
for t in "$launch" "$bag" "$build/services/recorder/bolter-recorder"; do
  [ -x "$t" ] || { echo "soak: $t not built (cmake --build $build)" >&2; exit 2; }
done
run=$(mktemp -d /tmp/bolter-soak-XXXXXX)
launcher=""
cleanup() {
  [ -z "$launcher" ] || kill -INT "$launcher" 2>/dev/null || true
  wait 2>/dev/null || true
  if [ $keep = 1 ]; then echo "soak: kept $run" >&2; else rm -rf "$run"; fi
}
trap cleanup EXIT

cat >"$run/deployment.yaml" <<EOF
name: soak
domain: 0
mode: realtime
vendor: cyclone
params: $root/deploy/params/joints.yaml
ready_timeout_s: 30
shutdown_timeout_s: 10
processes:
  - name: plant_emulator
    service: bolter-plant-emulator
    args: [--mode, "{mode}", --ticks, "{ticks}", --breakpoints, "{breakpoints}"]
  - name: joint_controller.{joint}
    service: bolter-joint-controller
    joints: [1, 2, 3]
    args: [--joint, "{joint}", --mode, "{mode}"]
  - name: joint_controller.{joint}
    service: bolter-joint-controller
    joints: [4, 5, 6]
    vendor: fast
    args: [--joint, "{joint}", --mode, "{mode}"]
  - name: shaper
    service: bolter-shaper
    vendor: fast
  - name: planner
    service: bolter-planner
    vendor: fast
    args: [--quiet]
  - name: recorder
    service: $build/services/recorder/bolter-recorder
    args: [--out, "$run/soak.bag", --deployment, "$run/deployment.yaml",
           --expect, bolter/joint_state=1, --expect, bolter/valve_command=6,
           --ready-delay-ms, "1500",
           --dds-config, "$root/services/recorder/dds/cyclonedds-recorder.xml"]
EOF
awk -v s="$seconds" 'BEGIN {
  for (i = 0; 2 * i < s - 1; i++)
    printf "%.1f move %s\n", 2 * i, (i % 2 == 0) ? "0.20 0.45 0.20 0.45 0.45 0.20" : "0.25 0.40 0.25 0.40 0.40 0.25"
  printf "%.1f end\n", s }' >"$run/scenario.txt"

"$launch" "$run/deployment.yaml" --scenario "$run/scenario.txt" --run-dir "$run/run" --quiet \
  >"$run/launch.log" 2>&1 &
launcher=$!
for _ in $(seq 1 600); do grep -q 'processes ready' "$run/launch.log" && break; sleep 0.05; done
grep -q 'processes ready' "$run/launch.log" || { tail "$run/launch.log" >&2; echo "soak: the system never became ready" >&2; exit 1; }
# "started name=pid ..." lists every child.
read -ra procs <<<"$(sed -n 's/^bolter-launch: started //p' "$run/launch.log" | head -n 1)"
rss() { awk '/^VmRSS:/ { print $2 }' "/proc/$1/status" 2>/dev/null || echo 0; }  # KiB
sample() {  # sample FILE: name pid rss_kib per line
  for np in "${procs[@]}"; do echo "${np%%=*} ${np##*=} $(rss "${np##*=}")"; done >"$1"
}
sleep "$warmup"; sample "$run/rss.start"
sleep "$(awk -v d="$seconds" -v w="$warmup" 'BEGIN { print d - w - 5 }')"; sample "$run/rss.end"
rc=0; wait "$launcher" || rc=$?
launcher=""
[ $rc = 0 ] || { tail -n 30 "$run/launch.log" >&2; echo "soak: the launcher failed (exit $rc)" >&2; }

echo
echo "soak: $seconds s real time (1 kHz), RSS sampled at ${warmup} s and $((${seconds%.*} - 5)) s, $(nproc) CPUs, load $(cut -d' ' -f1-3 /proc/loadavg)"
echo "| process | RSS after warm-up KiB | RSS at end KiB | growth KiB | < 1024 KiB |"
echo "|---|---|---|---|---|"
join <(sort "$run/rss.start") <(sort "$run/rss.end") | sort -V | awk '{
  g = $5 - $3; printf "| %s | %d | %d | %+d | %s |\n", $1, $3, $5, g, (g < 1024 && $3 > 0 && $5 > 0) ? "PASS" : "MISS" }'
summary=$(grep -o 'SUMMARY plant_emulator mode=realtime.*' "$run/launch.log" | head -n 1 || true)
rt=$(grep -o 'SUMMARY plant_emulator realtime:.*' "$run/launch.log" | head -n 1 || true)
field() { echo "$1" | grep -o " $2=[0-9.]*" | cut -d= -f2; }
echo
echo "| loop | value |"
echo "|---|---|"
echo "| plant ticks | $(field "$summary" ticks) |"
echo "| ticks with all six commands on time | $(field "$rt" on_time_pct) % |"
echo "| late / missing commands | $(field "$summary" late) / $(field "$summary" missing) |"
echo "| command-timeout ticks (valve held) | $(field "$summary" timeout_ticks) |"
echo "| latency p50 / p99 / max us | $(field "$rt" latency_p50_us) / $(field "$rt" latency_p99_us) / $(field "$rt" latency_max_us) |"
info=$("$bag" info "$run/soak.bag" 2>/dev/null || true)
echo
echo "| recording | value |"
echo "|---|---|"
echo "| samples | $(echo "$info" | sed -n 's/^samples: *\([0-9]*\).*/\1/p') |"
echo "| file size MB | $(awk -v b="$(stat -c %s "$run/soak.bag" 2>/dev/null || echo 0)" 'BEGIN { printf "%.1f", b / 1e6 }') |"
# bolter-bag info's topic table: topic type count rate bytes writers missed repeats.
lost=$(echo "$info" | awk '$1 ~ /^bolter\// && NF >= 8 { s += $7; n++ } END { if (n) print s; else print "unknown (bolter-bag info failed)" }')
echo "| samples lost (holes in seq numbers; target 0) | $lost |"
exit $rc
