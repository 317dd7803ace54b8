#!/bin/sh
# console_parameter_change.sh LAUNCH CONSOLE DEPLOYMENT
#
# bolter-console's set / tune / shaper against the whole system running in real time
# (bolter-launch DEPLOYMENT, no recorder), inside the private network namespace ctest's
# bolter_add_dds_test provides: each command waits for the answer of the joint's controller or
# of the shaper and exits 0 (accepted), 1 (refused, with the reason) or 2 (malformed, nothing
# sent).
set -u
launch=$1
console=$2
deployment=$3
work=$(mktemp -d)
launch_pid=

fail() {
  echo "FAIL: $*"
  for f in "$work"/out "$work"/err "$work"/launch.log; do
    [ -f "$f" ] && { echo "----- $(basename "$f")"; grep -v "^\[planner\]" "$f" | tail -60; }
  done
  [ -n "$launch_pid" ] && kill -TERM "$launch_pid" 2>/dev/null && wait "$launch_pid"
  rm -rf "$work"
  exit 1
}

"$launch" "$deployment" --no-netns --no-record --duration 120 --runs-dir "$work" \
  >"$work/launch.log" 2>&1 &
launch_pid=$!

# run_console ARGS...: output in $work/out and $work/err, exit code in $rc. Attached as a user
# joins a --no-netns system: with the same loopback DDS configuration.
run_console() {
  "$launch" attach --no-netns -- "$console" --dds-vendor cyclone --timeout 20 "$@" \
    >"$work/out" 2>"$work/err"
  rc=$?
}

run_console wait-services joint_controller.1 joint_controller.3 shaper timeout 60
[ "$rc" -eq 0 ] || fail "the system did not come up (wait-services: $rc)"

# Staged for a far tick (at=): the answer is the validated change (CHANGE_PENDING), whatever the
# real-time loop's pace on a loaded machine; the controllers' and the shaper's own tests check
# the take-over at the tick.
at=at=1000000000
run_console set 3 kp=0.12 $at
[ "$rc" -eq 0 ] || fail "set 3 kp=0.12: exit $rc"
grep -q "^set 3 kp=0.12 $at: accepted, takes effect at tick 1000000000" "$work/out" ||
  fail "set: no acceptance"

# The paper's printed gains: unstable on eq. 1, refused with the reason.
run_console set 3 kp=32 kd=0.189 mu=0.308
[ "$rc" -eq 1 ] || fail "the unstable set: exit $rc (expected 1)"
grep -q "refused: .*unstable closed loop" "$work/out" || fail "the refusal names no instability"

run_console tune 3 wcg=12 pm=70 $at
[ "$rc" -eq 0 ] || fail "tune 3 wcg=12 pm=70: exit $rc"
grep -q "^tune 3 wcg=12 pm=70 $at: accepted, takes effect at tick" "$work/out" ||
  fail "tune: no acceptance"

# An infeasible spec: refused by the controller's tuner, naming it.
run_console tune 3 wcg=1 pm=30
[ "$rc" -eq 1 ] || fail "the infeasible tune: exit $rc (expected 1)"
grep -q "refused: tuning (wcg 1 rad/s, phase margin 30 deg) is infeasible" "$work/out" ||
  fail "the refusal names no infeasible spec"

run_console shaper 3 zv omega=15 zeta=0.1 $at
[ "$rc" -eq 0 ] || fail "shaper 3 zv omega=15 zeta=0.1: exit $rc"
grep -q "^shaper 3 zv omega=15 zeta=0.1 $at: accepted, takes effect at tick" "$work/out" ||
  fail "shaper: no acceptance"

run_console shaper 3 zvd auto $at
[ "$rc" -eq 0 ] || fail "shaper 3 zvd auto: exit $rc"

run_console set 3 kp=nan
[ "$rc" -eq 2 ] || fail "set 3 kp=nan: exit $rc (expected 2)"
grep -q "'nan' is not a" "$work/err" || fail "no error naming the NaN"

run_console set 3 gain=1
[ "$rc" -eq 2 ] || fail "set 3 gain=1: exit $rc (expected 2)"
grep -q "unknown key 'gain'" "$work/err" || fail "no error naming the unknown key"

kill -TERM "$launch_pid"
wait "$launch_pid"
launch_pid=
echo "PASS"
rm -rf "$work"
