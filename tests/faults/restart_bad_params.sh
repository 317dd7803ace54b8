#!/usr/bin/env bash
# restart_bad_params.sh BUILD_DIR SOURCE_DIR: a joint controller killed mid-motion is restarted
# by its policy, but its parameter file became malformed meanwhile (ctest label "faults", in its
# own network namespace).
#   The whole system in real time (deploy/deployments/local-realtime.yaml, the controllers with
#   restart: on-failure) moves every joint in 1 s. About 2 s in, the arm at rest, line L of the
#   parameter file (the default gain kp) becomes "kp: 0.15.5" and joint controller 3 gets
#   SIGKILL.
# Expected: every restart refuses to start, exit 2 with "<file>:L: ... kp = 0.15.5: must be a
# number" (the file and the line the test broke); the launcher restarts it as often as the
# policy allows (3 times, at once; each refusal first publishes its FAULT status, which takes up
# to about 0.8 s: the run lasts 6 s), then ends the run as failed naming the process. Meanwhile
# the plant holds joint 3 (JOINT_VALVE_HELD + JOINT_COMMAND_TIMEOUT on every tick from the
# timeout after the kill to the end of its recording) and joint 3 stays where it was (< 1 mm),
# while the other five joints are still driven (no timeout flag in that span). The command
# timeout is 25 ticks here (as in controller_restart.sh), so that a loaded machine's stalls of
# a few ticks hold no joint.
set -euo pipefail
build=$1; src=$2
work=$(mktemp -d /tmp/bolter-badparams-XXXXXX)
launcher=""
cleanup() {
  [ -z "$launcher" ] || kill -INT "$launcher" 2>/dev/null || true
  wait 2>/dev/null || true
  if [ -n "${BOLTER_KEEP_TEST_DIR:-}" ]; then echo "kept $work" >&2; else rm -rf "$work"; fi
}
trap cleanup EXIT
fail() { echo "restart_bad_params: FAIL: $*" >&2; tail -n 40 "$work/launch.log" >&2 || true; exit 1; }

kTimeout=25
sed "s/command_timeout_ticks: 3 /command_timeout_ticks: $kTimeout /" "$src/deploy/params/joints.yaml" >"$work/joints.yaml"
grep -q "command_timeout_ticks: $kTimeout " "$work/joints.yaml" || fail "cannot set command_timeout_ticks"
line=$(grep -n '^      kp: 0.155 ' "$work/joints.yaml" | head -n 1 | cut -d: -f1)
[ -n "$line" ] || fail "deploy/params/joints.yaml has no default 'kp: 0.155' line to break"
sed -e "s|^params: .*|params: $work/joints.yaml|" -e "s|^transport_profile: \(.*\)|transport_profile: $src/deploy/deployments/\1|" -e "s|^geometry: \([^ ]*\).*|geometry: $src/deploy/deployments/\1|" \
    -e 's|^    args: \[--joint, "{joint}", --mode, "{mode}"\]|&\n    restart: on-failure|' \
    "$src/deploy/deployments/local-realtime.yaml" >"$work/deployment.yaml"
grep -q "restart: on-failure" "$work/deployment.yaml" || fail "cannot add the restart policy"

printf '0.0 move 0.20 0.45 0.20 0.45 0.45 0.20 duration 1\n6.0 end\n' >"$work/move.txt"
"$build/tools/launcher/bolter-launch" "$work/deployment.yaml" --scenario "$work/move.txt" \
  --run-dir "$work/run" --no-record >"$work/launch.log" 2>&1 &
launcher=$!
for _ in $(seq 1 400); do grep -q 'processes ready' "$work/launch.log" && break; sleep 0.05; done
grep -q 'processes ready' "$work/launch.log" || fail "the system never became ready"
sleep 2
victim=$(sed -n 's/.*started .*joint_controller\.3=\([0-9]*\).*/\1/p' "$work/launch.log" | head -n 1)
[ -n "$victim" ] || fail "no process of joint controller 3 found"
sed -i "${line}s/kp: 0.155 /kp: 0.15.5 /" "$work/joints.yaml"
kill -KILL "$victim"
rc=0; wait "$launcher" || rc=$?
launcher=""

[ "$rc" -eq 1 ] || fail "the launcher exited $rc, expected 1 (the run failed)"
restarts=$(grep -c "restarted 'joint_controller.3'" "$work/launch.log" || true)
[ "$restarts" -eq 3 ] || fail "joint controller 3 was restarted $restarts times, expected the policy's 3"
refusals=$(grep -c "joint_controller.3.*error: $work/joints.yaml:$line: .*kp = 0.15.5: must be a number" "$work/launch.log" || true)
[ "$refusals" -eq 3 ] || fail "$refusals of 3 restarts named the file and line $line"
grep -q "process 'joint_controller.3' .*ended unexpectedly: exit 2" "$work/launch.log" ||
  fail "the launcher did not report joint controller 3's exit 2"
tail -n 1 "$work/launch.log" | grep -q "bolter-launch: FAILED" || fail "the run did not end as FAILED"
echo "restart_bad_params: 3 restarts refused, each naming joints.yaml:$line; the run FAILED"
[ -f "$work/run/plant.csv" ] || fail "no plant recording"

# Columns: tick,t_s, then per joint q v u r sp f (joint j: q at 3 + 6 (j - 1), f at 8 + 6 (j - 1)).
awk -F, -v held_flag=4 -v timeout_flag=8 '
  function abs(x) { return x < 0 ? -x : x }
  NR == 1 { next }
  {
    n++; q[n] = $15
    held[n] = (int($20 / held_flag) % 2) && (int($20 / timeout_flag) % 2)
    other = 0
    for (j = 1; j <= 6; j++) if (j != 3 && int($(8 + 6 * (j - 1)) / timeout_flag) % 2) other = 1
    other_timeout[n] = other
  }
  END {
    # The hold of the kill: the held ticks that last to the end of the recording (the run
    # fails while joint 3 is held; it never drives it again).
    if (!held[n]) { print "FAIL joint 3 was not held at the end of the run"; exit 1 }
    for (k0 = n; k0 > 1 && held[k0 - 1]; k0--) {}
    others = 0
    for (k = k0; k <= n; k++) others += other_timeout[k]
    if (n - k0 + 1 < 50) { printf "FAIL the hold lasted only %d ticks\n", n - k0 + 1; exit 1 }
    lo = q[k0]; hi = lo
    for (k = k0; k <= n; k++) { if (q[k] < lo) lo = q[k]; if (q[k] > hi) hi = q[k] }
    printf "joint 3 held from tick %d to the end (%d ticks), moved %.3f mm meanwhile; other joints timed out on %d of those ticks\n", k0, n - k0 + 1, 1e3 * (hi - lo), others
    if (hi - lo > 1e-3) { print "FAIL joint 3 moved while held"; bad = 1 }
    if (others > 0) { print "FAIL another joint timed out"; bad = 1 }
    exit bad
  }' "$work/run/plant.csv" || fail "joint 3 was not held (see above)"
echo "restart_bad_params: ok"
