#!/usr/bin/env bash
# service_faults.sh BUILD_DIR SOURCE_DIR FAULT VICTIM: a fault of one service of the whole
# real-time system during a motion (ctest label "faults", in its own network namespace).
# FAULT: kill (SIGKILL), stall (SIGSTOP for kStallS, then SIGCONT), or flood (bolter-intruder
# writes out-of-range valve commands as fast as it can for kFloodS: VICTIM plant_emulator, their
# reader), or drop (every process loses kDropShare of the valve commands and joint states it
# receives, BOLTER_FAULT_DROP: common/transport fault_injection.hpp; VICTIM all).
# VICTIM: planner, shaper,
# plant_emulator or recorder (joint controllers: controller_faults.sh, controller_restart.sh).
#   The shipped real-time deployment (deploy/deployments/local-realtime.yaml) plus a recorder of
#   every topic, run by bolter-launch --keep-going (a crash is reported, the run goes on);
#   a 3 s move of every joint; 1.5 s in (and once an operator console has heard every service's
#   heartbeat), the fault; the console prints the status >= 4 s later; the plant ends the run
#   at kEndS.
# Expected:
#   every other process runs to the end and stops cleanly on SIGTERM; the launcher reports the
#   one crash (kill) or none (stall); the console shows VICTIM LOST (kill) and everyone's health;
#   the recording stays intact: a complete bag with no missed samples (seq numbers contiguous per
#     writer), or, for a killed recorder, a readable bag that holds, per writer of the control
#     streams, exactly what a second recorder running to the end holds up to its last commit
#     (bag_checks.py recorder-prefix);
#   kill planner, shaper: the references stop, every controller holds (command 0) within
#     kHoldWithinTicks of the last reference the plant saw and says so; the joints stop
#     part-way and stay still (< 1 um over the last second);
#   kill plant_emulator: nothing moves any more: no joint state after the kill, and every valve
#     command answers a recorded state, each state once (bag_checks.py killed-plant);
#   kill recorder, stall anything: the motion completes (every joint within 2 mm of its goal);
#   stall plant_emulator: besides, the plant resumes where it stopped: consecutive ticks and no
#     position jump across the stall, the controllers answer it (bag_checks.py stalled-plant);
#   stall shaper: besides, every valve centred for most of the stall;
#   flood: besides, the plant rejected the flood (JOINT_COMMAND_INVALID: valve centred that tick);
#   drop: besides, the plant missed at least kDropShare of its commands (dropped commands and
#     commands never sent for dropped states), and the recorder (which polls) lost nothing.
set -euo pipefail
build=$1; src=$2; fault=$3; victim=$4
work=$(mktemp -d /tmp/bolter-fault-XXXXXX)
launcher=""; console=""
cleanup() {
  for p in $console $launcher; do kill -INT "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
  if [ -n "${BOLTER_KEEP_TEST_DIR:-}" ]; then echo "kept $work" >&2; else rm -rf "$work"; fi
}
trap cleanup EXIT
fail() {
  echo "service_faults[$fault $victim]: FAIL: $*" >&2
  tail -n 40 "$work/launch.log" >&2 || true
  cat "$work/console.log" >&2 2>/dev/null || true
  exit 1
}
case $fault/$victim in
  drop/all | kill/* | stall/* | flood/plant_emulator) ;;
  *) fail "unknown fault/victim '$fault/$victim'" ;;
esac
case $victim in all | planner | shaper | plant_emulator | recorder) ;; *) fail "unknown victim '$victim'" ;; esac
case $fault in kill | stall | flood | drop) ;; *) fail "unknown fault '$fault' (kill | stall | flood | drop)" ;; esac

kTimeout=25          # command_timeout_ticks (as controller_faults.sh: no holds from load stalls)
kEndS=7.0            # s of scenario time: the plant's last tick
kKillAfter=1.5       # s after the move starts (a 3 s move: mid-motion; at 1.0 s a loaded
                     # plant had ticked only ~600 times, 1.9 mm into the move)
kStallS=0.5          # s a stalled process stays stopped (500 deadlines of 1 ms)
kFloodS=1.0          # s of flood
kDropShare=0.2       # of each valve command and joint state stream, at every reader
kStatusAfter=5.5     # s after the console heard everyone: >= 4 s after the fault, and
                     # heartbeats of 1 s are LOST after 3 periods
kHoldWithinTicks=100 # controllers hold after input_timeout_ticks (3) of stale references; the
                     # rest is scheduling on 2 loaded cores (measured 3-13)
kGoal="0.20 0.45 0.20 0.45 0.45 0.20"

sed "s/command_timeout_ticks: 3 /command_timeout_ticks: $kTimeout /" "$src/deploy/params/joints.yaml" >"$work/joints.yaml"
grep -q "command_timeout_ticks: $kTimeout " "$work/joints.yaml" || fail "cannot set command_timeout_ticks"
{
  # The shipped file without its own recorder (the last entry): this one records more topics.
  sed -e "s|^params: .*|params: $work/joints.yaml|" -e "s|^transport_profile: \(.*\)|transport_profile: $src/deploy/deployments/\1|" -e "s|^geometry: \([^ ]*\).*|geometry: $src/deploy/deployments/\1|" -e '/^  - name: recorder$/,$d' \
    "$src/deploy/deployments/local-realtime.yaml"
  cat <<EOF
  - name: recorder
    service: $build/services/recorder/bolter-recorder
    args: [--out, "{run_dir}/run.bag", --expect, bolter/joint_state=1,
           --expect, bolter/valve_command=6, --expect, bolter/setpoint=1,
           --dds-config, "$src/services/recorder/dds/cyclonedds-recorder.xml"]
EOF
  # A killed recorder's bag is compared with one that runs to the end.
  if [ "$fault $victim" = "kill recorder" ]; then cat <<EOF
  - name: recorder_full
    service: $build/services/recorder/bolter-recorder
    args: [--out, "{run_dir}/full.bag", --name, recorder_full, --expect, bolter/joint_state=1,
           --expect, bolter/valve_command=6, --topics, "bolter/joint_state,bolter/valve_command",
           --dds-config, "$src/services/recorder/dds/cyclonedds-recorder.xml"]
EOF
  fi
} >"$work/deployment.yaml"
kProcesses=10; if [ "$fault $victim" = "kill recorder" ]; then kProcesses=11; fi
printf '0.0 move %s duration 3\n%s end\n' "$kGoal" "$kEndS" >"$work/move.txt"
# The console first hears every service (heartbeats are volatile, one a second: a console that
# joins just before a kill may otherwise never hear the victim), then reports kStatusAfter later.
kServices="planner shaper plant_emulator recorder joint_controller.1 joint_controller.2 joint_controller.3 joint_controller.4 joint_controller.5 joint_controller.6"
printf 'wait-services %s timeout 20\nwait %s\nstatus\n' "$kServices" "$kStatusAfter" >"$work/console.txt"

drop_spec=""
[ "$fault" = drop ] && drop_spec="bolter/valve_command=$kDropShare,bolter/joint_state*=$kDropShare"
BOLTER_FAULT_DROP=$drop_spec "$build/tools/launcher/bolter-launch" "$work/deployment.yaml" --scenario "$work/move.txt" \
  --run-dir "$work/run" --keep-going --stall-timeout 8 >"$work/launch.log" 2>&1 &
launcher=$!
for _ in $(seq 1 400); do grep -q 'processes ready' "$work/launch.log" && break; sleep 0.05; done
grep -q 'processes ready' "$work/launch.log" || fail "the system never became ready"
"$build/tools/console/bolter-console" --params "$work/joints.yaml" --file "$work/console.txt" \
  >"$work/console.log" 2>&1 &
console=$!
# The fault comes kKillAfter into the move, and not before the console has heard everyone
# (then the status comes at least kStatusAfter - kKillAfter after the fault).
sleep "$kKillAfter"
for _ in $(seq 1 400); do grep -q '^services heard' "$work/console.log" && break; sleep 0.05; done
grep -q '^services heard' "$work/console.log" || fail "the console did not hear every service"
pid=$(sed -n "s/.*started .*\b$victim=\([0-9]*\).*/\1/p" "$work/launch.log" | head -n 1)
[ -n "$pid" ] || [ "$victim" = all ] || fail "no process '$victim' found in the launcher's output"
case $fault in
  kill) kill -KILL "$pid"; kill_ns=$(date +%s%N) ;;
  stall) kill -STOP "$pid"; sleep "$kStallS"; kill -CONT "$pid" ;;
  flood)
    "$build/tests/security/bolter-intruder" --seconds "$kFloodS" --period-us 0 --no-goals \
      >"$work/intruder.log" 2>&1 || fail "bolter-intruder failed: $(cat "$work/intruder.log")"
    grep SUMMARY "$work/intruder.log"
    grep -Eq "command_readers=[1-9].* commands=[1-9]" "$work/intruder.log" ||
      fail "the flood reached no reader" ;;
  drop) ;;  # all along
esac
rc=0; wait "$console" || rc=$?
console=""
[ $rc = 0 ] || fail "the console exited with $rc"
rc=0; wait "$launcher" || rc=$?
launcher=""

# The launcher: exactly the one crash (exit 1 with --keep-going) or none (exit 0), everyone
# else stopped cleanly.
crashes=$(grep -c "ended unexpectedly" "$work/launch.log" || true)
if [ "$fault" = kill ]; then
  [ $rc = 1 ] || fail "the launcher exited with $rc, not 1 (one crash, --keep-going)"
  grep -q "process '$victim' (pid $pid) ended unexpectedly: killed by SIGKILL" "$work/launch.log" ||
    fail "the launcher did not report the kill"
  [ "$crashes" = 1 ] || fail "$crashes processes ended unexpectedly, not 1"
  grep -q "1 crash(es) during the run, not restarted (--keep-going): $victim" "$work/launch.log" ||
    fail "the launcher's end-of-run report does not name the crash"
else
  [ $rc = 0 ] || fail "the launcher exited with $rc after a $fault (0 expected)"
  [ "$crashes" = 0 ] || fail "$crashes processes ended unexpectedly after a $fault"
fi
grep -q "exited with status\|killed after" "$work/launch.log" && fail "a survivor did not stop cleanly"
grep -q "stopped $kProcesses processes" "$work/launch.log" || fail "the launcher did not stop every process"

# The console: a killed victim LOST, everyone else (and a stalled victim) healthy (a killed
# recorder's twin beats as recorder_full).
if [ "$fault" = kill ]; then
  grep -Eq "^    $victim +LOST" "$work/console.log" || fail "the console does not show $victim LOST"
fi
alive="plant_emulator shaper planner recorder joint_controller.1 joint_controller.6"
[ "$fault $victim" = "kill recorder" ] && alive="$alive recorder_full"
for s in $alive; do
  [ "$s" = "$victim" ] && [ "$fault" = kill ] && continue
  grep -Eq "^    $s +(OK|WARN) " "$work/console.log" || fail "the console does not show $s alive"
done
# Controllers left without references say that they hold, in their health and their status.
if [ "$fault" = kill ] && { [ "$victim" = planner ] || [ "$victim" = shaper ]; }; then
  for j in 1 2 3 4 5 6; do
    grep -Eq "^    joint_controller.$j +WARN .*holding: valve centred" "$work/console.log" ||
      fail "the console does not show joint controller $j holding"
    grep -Eq "^  $j .*HOLD .*holding: valve centred" "$work/console.log" ||
      fail "joint $j's controller status does not say it holds"
  done
fi
echo "console:"; grep -A12 "services:" "$work/console.log"

# The recording.
bag=$work/run/run.bag
info=$("$build/tools/bag/bolter-bag" --no-progress info "$bag") || fail "bolter-bag info failed on the recording"
echo "$info" | sed -n '/^topic /,$p'
checks="python3 $src/tests/faults/bag_checks.py $build/tools/bag/bolter-bag"
if [ "$fault $victim" = "kill recorder" ]; then
  # Everything up to its last commit (every 100 ms by default) is there, readable and the same
  # as in the recorder that ran to the end (itself complete, nothing missed); the last commit
  # within kCommitLagS of the kill (ten commit periods for a starved recorder).
  full=$("$build/tools/bag/bolter-bag" --no-progress info "$work/run/full.bag") ||
    fail "bolter-bag info failed on the second recording"
  echo "$full" | grep -q '^state: *complete' || fail "the second recording is not complete"
  echo "$full" | grep -q '^no missed samples' || fail "the second recording missed samples: $full"
  kCommitLagS=1.0
  $checks recorder-prefix "$bag" "$work/run/full.bag" "$kill_ns" "$kCommitLagS" ||
    fail "the killed recorder's bag is not the second recording up to its last commit"
else
  echo "$info" | grep -q '^state: *complete' || fail "the recording is not complete"
  # Writers that started before the recorder matched them are listed with their first samples
  # "before the recording"; a sample missed in between would be in the missed column.
  missed=$(echo "$info" | awk '/^topic / { t = 1; next } t && NF >= 8 { m += $7 } END { print m + 0 }')
  if [ "$fault" = flood ]; then
    # A flood of ~40 000 samples/s on top of the running system saturates both cores: the
    # recorder may miss samples of the best-effort control streams (measured 0 and 7229 of
    # ~190 000). They are counted, not hidden; the file stays complete and readable.
    echo "recording under the flood: $missed samples missed (counted by bolter-bag info)"
  else
    [ "$missed" = 0 ] || fail "the recording missed $missed samples"
    echo "$info" | grep -q "in [1-9][0-9]* gap(s)" && fail "the recording has gaps"
  fi
fi

if [ "$fault" = drop ]; then
  grep -q "\[plant_emulator\] .*FAULT INJECTION (BOLTER_FAULT_DROP).* bolter/valve_command" "$work/launch.log" ||
    fail "the plant did not say that it drops samples"
  awk -v share=$kDropShare '/^\[plant_emulator\] SUMMARY / {
      for (i = 1; i <= NF; i++) { split($i, kv, "="); v[kv[1]] = kv[2] }
      printf "plant: %d ticks, %d commands missing (%.1f %% of 6 per tick), %d timeout ticks\n", v["ticks"], v["missing"], 100 * v["missing"] / (6 * v["ticks"]), v["timeout_ticks"]
      found = 1; exit !(v["missing"] >= share * 6 * v["ticks"]) }
    END { if (!found) exit 1 }' "$work/launch.log" || fail "the plant missed fewer commands than the drop"
fi
if [ "$fault" = flood ]; then
  grep -Eq "^\[plant_emulator\] SUMMARY .* invalid=[1-9]" "$work/launch.log" ||
    fail "the plant counted no invalid commands: the flood did not reach it"
  grep -Eo "^\[plant_emulator\] SUMMARY .* invalid=[0-9]+" "$work/launch.log" | grep -Eo "invalid=[0-9]+$" | head -n 1
fi
if [ "$fault $victim" = "kill plant_emulator" ]; then
  # The killed plant writes no CSV: the bag says what happened after the kill.
  $checks killed-plant "$bag" "$kill_ns" || fail "something moved after the plant's kill (see above)"
  echo "service_faults[$fault $victim]: ok"; exit 0
fi
if [ "$fault $victim" = "stall plant_emulator" ]; then
  $checks stalled-plant "$bag" "$kStallS" 0.001 || fail "the plant did not resume where it stopped (see above)"
fi
[ -f "$work/run/plant.csv" ] || fail "no plant recording"
# Columns: tick,t_s, then per joint q v u r sp f: joint j's q = 2+6(j-1)+1, u +3, r +4, f +6.
awk -F, -v fault="$fault" -v victim="$victim" -v goal="$kGoal" -v within=$kHoldWithinTicks \
    -v stall_ticks="$(awk -v s=$kStallS 'BEGIN { print s * 1000 }')" '
  function abs(x) { return x < 0 ? -x : x }
  NR == 1 { next }
  {
    n++; all = 1
    for (j = 1; j <= 6; j++) {
      b = 2 + 6 * (j - 1)
      q[j, n] = $(b + 1)
      if ($(b + 4) !~ /nan/) last_ref = n
      # Centred: the hold itself (JOINT_VALVE_HELD), or a tick its command was late for, when
      # the plant applies the last one (0, from the hold) unflagged.
      if ($(b + 3) != 0) all = 0
    }
    if (all && !prev) held_from = n
    if (all && n - held_from + 1 > longest) longest = n - held_from + 1
    prev = all
  }
  END {
    split(goal, g, " ")
    if (fault == "stall" && victim == "shaper") {
      # The references stop for the stall: every valve centred for most of it (less the
      # controllers input_timeout_ticks; a loaded plant skips late ticks, so not all of them),
      # and until the resumed shaper has worked off the setpoints queued meanwhile (measured:
      # 702-864 ticks for the 500 ms stall; the bound only says that the hold ends).
      printf "longest block with every valve centred: %d ticks (stall %d)\n", longest, stall_ticks
      if (longest < stall_ticks / 3 || longest > 4 * stall_ticks) { print "FAIL the controllers did not hold through the stall"; bad = 1 }
    }
    if (fault != "kill" || victim == "recorder") {
      for (j = 1; j <= 6; j++) {
        e = abs(q[j, n] - g[j]); printf "joint %d final error %.2e m\n", j, e
        if (e > 2e-3) { print "FAIL joint " j " did not reach its goal"; bad = 1 }
      }
      exit bad
    }
    printf "ticks %d; last reference at tick %d; every valve centred from tick %d to the end: %s\n", n, last_ref, held_from, prev ? "yes" : "no"
    if (!prev) { print "FAIL the valves are not all centred at the end"; exit 1 }
    printf "held %d ticks after the last reference (bound %d)\n", held_from - last_ref, within
    if (held_from - last_ref > within) { print "FAIL the controllers held too late"; bad = 1 }
    for (j = 1; j <= 6; j++) {
      still = abs(q[j, n] - q[j, n - 1000]); left = abs(g[j] - q[j, n]); moved = abs(q[j, n] - q[j, 1])
      printf "joint %d: moved %.4f m, %.4f m short of its goal, %.1e m over the last second\n", j, moved, left, still
      if (moved < 0.002 || left < 0.002) { print "FAIL joint " j " was not stopped part-way (the kill came too early or too late)"; bad = 1 }
      if (still > 1e-6) { print "FAIL joint " j " moved while held"; bad = 1 }
    }
    exit bad
  }' "$work/run/plant.csv" || fail "the plant's recording does not show the expected outcome (see above)"
echo "service_faults[$fault $victim]: ok"
