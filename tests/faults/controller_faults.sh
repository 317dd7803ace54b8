#!/usr/bin/env bash
# controller_faults.sh BUILD_DIR SOURCE_DIR: fault injection on a real-time run of the plant
# emulator and six joint controllers (ctest label "faults"; runs in its own network namespace):
#   t = 1.0 s   SIGSTOP joint controller 3 (a stalled process, past every deadline)
#   t = 1.5 s   SIGCONT it
#   t = 2.5 s   SIGKILL joint controller 5 (a crashed process)
#   t = 4.0 s   the plant stops by itself (--duration 4), the others get SIGTERM
# Expected (services/plant_emulator/README.md, safe state): the plant holds joint 3's valve once
# its commands stop for command_timeout_ticks, for the rest of the stall, and lets it go when
# they return; it holds joint 5 from its kill to the end; a held valve keeps its joint still;
# every other process runs on and exits cleanly. The parameter file is deploy/params/joints.yaml
# with command_timeout_ticks 25 instead of 3: the same behaviour, but scheduler stalls of a few
# ms on a loaded 2-core machine (ctest -j2) do not hold the healthy joints.
set -euo pipefail
build=$1; src=$2
work=$(mktemp -d /tmp/bolter-faults-XXXXXX)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -CONT "$p" 2>/dev/null || true; kill -TERM "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT
fail() { echo "controller_faults: FAIL: $*" >&2; tail -n 5 "$work"/*.log >&2 || true; exit 1; }

kTimeout=25
params=$work/joints.yaml
sed "s/command_timeout_ticks: 3 /command_timeout_ticks: $kTimeout /" "$src/deploy/params/joints.yaml" >"$params"
grep -q "command_timeout_ticks: $kTimeout " "$params" || fail "cannot set command_timeout_ticks in $params"
"$build/services/plant_emulator/bolter-plant-emulator" --params "$params" --mode realtime \
  --duration 4 --record "$work/plant.csv" --no-observe-references --expect-readers 0 \
  >"$work/plant.log" 2>&1 &
plant=$!; pids+=("$plant")
declare -A ctl
for j in 1 2 3 4 5 6; do
  "$build/services/joint_controller/bolter-joint-controller" --params "$params" --joint $j \
    --mode realtime --reference hold >"$work/c$j.log" 2>&1 &
  ctl[$j]=$!; pids+=("$!")
done
for _ in $(seq 1 200); do grep -q '^READY' "$work/plant.log" && break; sleep 0.05; done
grep -q '^READY' "$work/plant.log" || fail "the plant never became ready"
sleep 1.0; kill -STOP "${ctl[3]}"
sleep 0.5; kill -CONT "${ctl[3]}"
sleep 1.0; kill -KILL "${ctl[5]}"
wait "$plant" || fail "the plant exited with $?"
for j in 1 2 3 4 6; do
  kill -TERM "${ctl[$j]}"
  wait "${ctl[$j]}" || fail "joint controller $j exited with $? after SIGTERM"
done
wait "${ctl[5]}" 2>/dev/null || true
grep -q '^SUMMARY plant_emulator mode=realtime' "$work/plant.log" || fail "no plant summary"

# Flags (idl/bolter.idl): JOINT_VALVE_HELD = 4, JOINT_COMMAND_TIMEOUT = 8. Column of joint j's
# flags: tick,t_s, then q v u r sp f per joint -> 2 + 6 j. Position: 2 + 6 (j - 1) + 1.
awk -F, -v held=8 -v timeout_ticks=$kTimeout '
  NR == 1 { next }
  function timeout(j) { return int($(2 + 6 * j) / held) % 2 }
  {
    n++
    for (j = 1; j <= 6; j++) {
      t = timeout(j)
      if (t) flagged[j]++
      if (t && !prev[j]) { blocks[j]++; start[j, blocks[j]] = n }
      if (t) end[j, blocks[j]] = n
      prev[j] = t
    }
    q5[n] = $(2 + 6 * 4 + 1)
  }
  END {
    printf "ticks %d; timeout-flagged ticks per joint:", n
    for (j = 1; j <= 6; j++) printf " %d", flagged[j]
    printf "\n"
    for (j = 1; j <= 6; j++) {
      longest[j] = 0
      for (b = 1; b <= blocks[j]; b++) {
        len = end[j, b] - start[j, b] + 1
        if (len > longest[j]) { longest[j] = len; lend[j] = end[j, b] }
      }
    }
    # Joint 3: one long block for the 0.5 s stall (500 ticks less the timeout when the plant
    # keeps its pace; fewer when a loaded machine makes it skip late ticks), then released.
    stall = 500 - timeout_ticks
    if (longest[3] < stall / 3 || longest[3] > stall + 100) { print "FAIL joint 3 held for " longest[3] " ticks, not ~" stall; bad = 1 }
    else if (n - lend[3] < 300) { print "FAIL joint 3 not released after the stall"; bad = 1 }
    # Joint 5: held from its kill (t = 2.5 s) to the end, i.e. the last ~1.5 s.
    if (!prev[5]) { print "FAIL joint 5 not held at the end"; bad = 1 }
    else if (n - start[5, blocks[5]] + 1 < 500) { print "FAIL joint 5 held only for the last " (n - start[5, blocks[5]] + 1) " ticks"; bad = 1 }
    # A held valve keeps the joint still: joint 5 moves < 1 um over its last 500 ticks.
    d = q5[n] - q5[n - 500]; if (d < 0) d = -d
    if (d > 1e-6) { print "FAIL joint 5 moved " d " m while held"; bad = 1 }
    # The others: never held for long (a fraction of the stall), and not at the end.
    for (j = 1; j <= 6; j++) if (j != 3 && j != 5 && (prev[j] || longest[j] > longest[3] / 2)) { print "FAIL joint " j " held (" longest[j] " ticks at most, at the end: " prev[j] ")"; bad = 1 }
    exit bad
  }' "$work/plant.csv" || fail "the plant did not hold as expected (see above)"
echo "controller_faults: ok"
