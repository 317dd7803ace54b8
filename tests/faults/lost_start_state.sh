#!/usr/bin/env bash
# lost_start_state.sh BUILD_DIR SOURCE_DIR: a joint state of tick 0 lost at start-up, in
# lockstep (ctest label "faults", in its own network namespace).
#   The two-boom lockstep machine (tools/launcher/bench/full-cyclone-two-booms.yaml: one planner
#   for both booms) runs 1000 ticks while every reader of the left boom's keyed joint states
#   (the planner's; the launcher's) loses a fifth of them: BOLTER_FAULT_DROP, whose drops follow
#   a fixed sequence per topic, with the third of tick 0's six states among them. The planner
#   starts on a complete tick of six states, so it has not answered tick 0 without it.
# Expected: the left plant re-sends tick 0 until tick 1's references are seen (services/README.md,
#   duplicates and losses): resends >= 1, no lockstep timeout, and the left shaper shaped all
#   1000 ticks of every joint (it shapes from the planner's first setpoint on).
set -euo pipefail
build=$1; src=$2
work=$(mktemp -d /tmp/bolter-lost-start-XXXXXX)
trap 'rm -rf "$work"' EXIT
fail() {
  echo "lost_start_state: FAIL: $*" >&2
  grep -E "SUMMARY|warning|FAULT" "$work/launch.log" >&2 || tail -n 40 "$work/launch.log" >&2
  exit 1
}
cd "$src"
BOLTER_FAULT_DROP=bolter/left/joint_state=0.2 "$build/tools/launcher/bolter-launch" \
  tools/launcher/bench/full-cyclone-two-booms.yaml --duration 1 --quiet >"$work/launch.log" 2>&1 ||
  fail "the run failed"
plant=$(grep "\[left.plant_emulator\] SUMMARY plant_emulator" "$work/launch.log") ||
  fail "no summary of the left plant"
resends=$(sed -n 's/.* resends=\([0-9]*\).*/\1/p' <<<"$plant")
timeouts=$(sed -n 's/.* lockstep_timeouts=\([0-9]*\).*/\1/p' <<<"$plant")
[ "$resends" -ge 1 ] || fail "the left plant re-sent nothing: no state of tick 0 was lost (the drop sequence differs here)"
[ "$timeouts" = 0 ] || fail "the left plant advanced $timeouts time(s) on its lockstep timeout"
shaper=$(grep "\[left.shaper\] SUMMARY shaper" "$work/launch.log") || fail "no summary of the left shaper"
for j in 1 2 3 4 5 6; do
  grep -q "j$j: 1000 shaped" <<<"$shaper" || fail "the left shaper did not shape all 1000 ticks of joint $j"
done
echo "lost_start_state: OK (left plant: resends=$resends lockstep_timeouts=0; left shaper: 1000 ticks shaped per joint)"
