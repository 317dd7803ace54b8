#!/usr/bin/env bash
# per_joint_timeout.sh BUILD_DIR SOURCE_DIR: the plant emulator applies each joint's own
# command_timeout_ticks (ctest label "faults"; runs in its own network namespace).
#   Parameters: deploy/params/joints.yaml with command_timeout_ticks 25 for every joint and
#   2000 (2 s) for joint 1 alone.
#   t = 1.0 s   SIGSTOP joint controllers 1 and 2 (both stop commanding)
#   t = 1.5 s   SIGCONT them
#   t = 2.5 s   the plant stops by itself (--duration 2.5)
# Expected: joint 2 is held (JOINT_COMMAND_TIMEOUT) during the stall, after its 25 ticks;
# joint 1 never: the stall lasts 0.5 s, at most 500 plant ticks (the plant never ticks faster
# than 1 kHz), far fewer than its 2000. A plant that used one joint's value for all six holds
# both joints or neither.
set -euo pipefail
build=$1; src=$2
work=$(mktemp -d /tmp/bolter-timeout-XXXXXX)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -CONT "$p" 2>/dev/null || true; kill -TERM "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT
fail() { echo "per_joint_timeout: FAIL: $*" >&2; tail -n 5 "$work"/*.log >&2 || true; exit 1; }

kTimeout=25
kLongTimeout=2000
params=$work/joints.yaml
sed -e "s/command_timeout_ticks: 3 /command_timeout_ticks: $kTimeout /" \
    -e "s/^  1: {name: boom_lift}/  1: {name: boom_lift, timeouts: {command_timeout_ticks: $kLongTimeout}}/" \
    "$src/deploy/params/joints.yaml" >"$params"
grep -q "command_timeout_ticks: $kTimeout " "$params" || fail "cannot set command_timeout_ticks in $params"
grep -q "timeouts: {command_timeout_ticks: $kLongTimeout}" "$params" || fail "cannot set joint 1's timeout in $params"
"$build/services/plant_emulator/bolter-plant-emulator" --params "$params" --mode realtime \
  --duration 2.5 --record "$work/plant.csv" --no-observe-references --expect-readers 0 \
  >"$work/plant.log" 2>&1 &
plant=$!; pids+=("$plant")
declare -A ctl
for j in 1 2 3 4 5 6; do
  "$build/services/joint_controller/bolter-joint-controller" --params "$params" --joint $j \
    --mode realtime --reference hold >"$work/c$j.log" 2>&1 &
  ctl[$j]=$!; pids+=("$!")
done
for _ in $(seq 1 400); do grep -q '^READY' "$work/plant.log" && break; sleep 0.05; done
grep -q '^READY' "$work/plant.log" || fail "the plant never became ready"
sleep 1.0; kill -STOP "${ctl[1]}" "${ctl[2]}"
sleep 0.5; kill -CONT "${ctl[1]}" "${ctl[2]}"
wait "$plant" || fail "the plant exited with $?"
for j in 1 2 3 4 5 6; do
  kill -TERM "${ctl[$j]}"
  wait "${ctl[$j]}" || fail "joint controller $j exited with $? after SIGTERM"
done

# Flags (idl/bolter.idl): JOINT_COMMAND_TIMEOUT = 8, joint j's flags in column 2 + 6 j.
awk -F, -v flag=8 '
  NR == 1 { next }
  { n++; for (j = 1; j <= 2; j++) if (int($(2 + 6 * j) / flag) % 2) flagged[j]++ }
  END {
    printf "ticks %d; timeout-flagged ticks: joint 1 %d, joint 2 %d\n", n, flagged[1], flagged[2]
    if (flagged[2] == 0) { print "FAIL joint 2 (timeout 25 ticks) was not held during the 0.5 s stall"; bad = 1 }
    if (flagged[1] > 0) { print "FAIL joint 1 (timeout 2000 ticks) was held: the plant did not use its own timeout"; bad = 1 }
    exit bad
  }' "$work/plant.csv" || fail "the plant did not apply each joint's own timeout (see above)"
echo "per_joint_timeout: ok"
