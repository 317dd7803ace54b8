#!/bin/sh
# console_integration.sh CASE PLANNER CONSOLE PARAMS
#
# Drives bolter-console as an operator would, against a real bolter-planner process
# (self-clocked: no plant needed), and checks exit codes and printed output. Runs inside the
# private network namespace that ctest's bolter_add_dds_test provides.
# PLANNER_VENDOR / CONSOLE_VENDOR (default cyclone) pick each process's DDS vendor.
set -u
case_name=$1
planner=$2
console=$3
params=$4
pv=${PLANNER_VENDOR:-cyclone}
cv=${CONSOLE_VENDOR:-$pv}
work=$(mktemp -d)
planner_pid=

dump() {
  for f in "$work"/*; do
    [ -f "$f" ] || continue
    echo "----- $(basename "$f")"
    cat "$f"
  done
}

fail() {
  echo "FAIL [$case_name]: $*"
  dump
  [ -n "$planner_pid" ] && kill -KILL "$planner_pid" 2>/dev/null
  rm -rf "$work"
  exit 1
}

start_planner() {
  "$planner" --params "$params" --self-clock --initial-pose home --dds-vendor "$pv" \
    >"$work/planner.out" 2>"$work/planner.err" &
  planner_pid=$!
  i=0
  until grep -q '^READY planner' "$work/planner.out" 2>/dev/null; do
    i=$((i + 1))
    [ $i -gt 150 ] && fail "the planner printed no READY within 15 s"
    kill -0 "$planner_pid" 2>/dev/null || fail "the planner exited before READY"
    sleep 0.1
  done
}

# Stops the planner with SIGTERM and checks that it shuts down cleanly.
stop_planner() {
  kill -TERM "$planner_pid"
  wait "$planner_pid"
  prc=$?
  planner_pid=
  [ "$prc" -eq 0 ] || fail "the planner exited with $prc on SIGTERM (expected 0)"
  grep -q 'shutting down (signal 15)' "$work/planner.err" || fail "no shutdown summary"
}

# run_console ARGS...: output in $work/out and $work/err, exit code in $rc.
run_console() {
  "$console" --params "$params" --dds-vendor "$cv" --timeout "${timeout:-10}" "$@" \
    >"$work/out" 2>"$work/err"
  rc=$?
}

expect_rc() { [ "$rc" -eq "$1" ] || fail "console exit code $rc, expected $1"; }
expect_out() { grep -qF -- "$1" "$work/out" || fail "console output lacks: $1"; }
expect_err() { grep -qF -- "$1" "$work/err" || fail "console errors lack: $1"; }
expect_no_out() { ! grep -qF -- "$1" "$work/out" || fail "console output has: $1"; }

scenario() { printf '%s\n' "$@" >"$work/scenario.txt"; }

case "$case_name" in
  accepted_move)
    start_planner
    scenario "# a move and a pose, each waited for" \
      "move 0.30 0.50 0.20 0.60 0.50 0.25" "wait-done 30" "pose home duration 3" "wait-done 30" \
      "status"
    run_console --file "$work/scenario.txt"
    expect_rc 0
    expect_out "goal 1 accepted: move 0.30 0.50 0.20 0.60 0.50 0.25"
    expect_out "goal 1 completed"
    expect_out "goal 2 accepted: pose home duration 3 (planned 3.000 s)"
    expect_out "goal 2 completed"
    # Self-clocked planner: the status shows the setpoints at the pose home (joints.yaml).
    expect_out "boom_lift"
    expect_out "0.10000"
    expect_out "planner"
    grep -q 'goal .* completed' "$work/planner.err" || fail "the planner logged no completion"
    stop_planner
    ;;
  rejected_out_of_limits)
    start_planner
    scenario "move 1.50 0.50 0.50 0.50 0.50 0.50" "pose drill"
    run_console --file "$work/scenario.txt"
    expect_rc 1
    expect_out "goal 1 rejected: joint 1 (boom_lift) target 1.5 m is outside its position limits [0.02, 1.08] m"
    expect_err "stopped at $work/scenario.txt:1"
    expect_no_out "goal 2"  # the script stopped at the rejection
    stop_planner
    ;;
  unknown_pose)
    start_planner
    run_console pose nowhere
    expect_rc 1
    expect_out "goal 1 rejected: unknown pose 'nowhere' (known: home, stow, drill, mid)"
    stop_planner
    ;;
  malformed_command)
    start_planner
    scenario "pose home" "mvoe 0.1 0.2" "move 0.1 0.2 0.3" "wait-done"
    run_console --file "$work/scenario.txt"
    expect_rc 2
    expect_err "scenario.txt:2: unknown command 'mvoe' (commands: move, pose, jog"
    expect_err "scenario.txt:3: move needs six positions (m, joints 1..6), got 3"
    expect_err "2 malformed line(s); nothing was sent"
    run_console jog 3
    expect_rc 2
    expect_err "jog needs JOINT VELOCITY [for SECONDS]"
    run_console jog elbow 0.05
    expect_rc 2
    expect_err "jog: unknown joint 'elbow' (1..6 or boom_lift, boom_swing"
    timeout=abc run_console stop
    expect_rc 2
    expect_err "--timeout"
    sleep 0.5
    ! grep -q 'goal ' "$work/planner.err" || fail "a goal reached the planner"
    stop_planner
    ;;
  one_shot_cli)
    start_planner
    run_console jog boom_extend -0.05 0.4  # a negative velocity is an argument, not an option
    expect_rc 0
    expect_out "goal 1 accepted: jog boom_extend -0.05 0.4"
    run_console --quiet stop
    expect_rc 0
    [ -s "$work/out" ] && fail "--quiet printed: $(cat "$work/out")"
    stop_planner
    ;;
  jog_then_stop)
    start_planner
    scenario "jog 1 0.2" "wait 0.6" "stop" "wait-done 10" "status"
    run_console --watch --file "$work/scenario.txt"
    expect_rc 0
    expect_out "goal 1 accepted: jog 1 0.2"
    expect_out "goal 2 accepted: stop"
    expect_out "goal 2 completed"
    expect_out "[setpoint tick"  # --watch lines
    grep -q 'stopped at tick .*interrupted by goal' "$work/planner.err" ||
      fail "the jog was not reported stopped by the stop"
    stop_planner
    ;;
  emergency_stop)
    start_planner
    scenario "pose drill" "wait 0.3" "estop on" "wait 0.2" "pose home"
    run_console --file "$work/scenario.txt"
    expect_rc 1
    expect_out "emergency stop engaged"
    expect_out "goal 2 rejected: emergency stop engaged"
    grep -q 'stopped at tick .*: emergency stop' "$work/planner.err" ||
      fail "the running goal was not reported stopped by the emergency stop"
    scenario "estop off" "wait 0.2" "pose home" "wait-done 30"
    run_console --file "$work/scenario.txt"
    expect_rc 0
    expect_out "goal 1 completed"
    stop_planner
    ;;
  piped_stdin)
    start_planner
    printf 'pose stow\nwait-done 30\nstatus\n' |
      "$console" --params "$params" --dds-vendor "$cv" >"$work/out" 2>"$work/err"
    rc=$?
    expect_rc 0
    expect_out "goal 1 completed"
    printf 'pose home\nmove 0.5 0.5 0.5 0.5 0.5 1.2\npose mid\n' |
      "$console" --params "$params" --dds-vendor "$cv" >"$work/out" 2>"$work/err"
    rc=$?
    expect_rc 1
    expect_out "goal 2 rejected: joint 6 (drill_feed) target 1.2 m is outside its position limits"
    expect_no_out "goal 3"
    stop_planner
    ;;
  wait_services)
    start_planner
    # The planner's heartbeat (1 s period) is heard; a service that does not run is not.
    scenario "wait-services planner timeout 5" "status"
    run_console --file "$work/scenario.txt"
    expect_rc 0
    expect_out "services heard: planner"
    grep -Eq '^    planner +OK ' "$work/out" || fail "the status after wait-services lacks the planner"
    scenario "wait-services planner shaper timeout 1.5" "pose home"
    run_console --file "$work/scenario.txt"
    expect_rc 3
    expect_err "no heartbeat of shaper within 1.5 s"
    expect_no_out "goal 1"  # the script stopped at the failed wait
    stop_planner
    ;;
  no_planner)
    timeout=1 run_console stop
    expect_rc 3
    expect_err "no planner matched bolter/goal and bolter/goal_status within 1 s"
    ;;
  *)
    fail "unknown case"
    ;;
esac
rm -rf "$work"
echo "PASS [$case_name]"
