#!/usr/bin/env bash
# controller_restart.sh BUILD_DIR SOURCE_DIR: a joint controller killed with SIGKILL during a
# motion is restarted by the launcher's supervisor (restart: always) and takes over bumplessly
# (ctest label "faults", in its own network namespace).
#   The whole system in real time (deploy/deployments/local-realtime.yaml, every controller
#   with restart: always) moves every joint in 1 s; about 0.5 s in, mid-motion, joint
#   controller 3 gets SIGKILL.
# Expected: the plant holds joint 3's valve once its commands stop for command_timeout_ticks;
# the launcher reports the crash and restarts the controller (the run goes on); the new process
# rejoins (the hold ends) and takes over bumplessly; joint 3 still reaches its goal; every
# process is running at the end.
#
# Bumpless, quantified (services/joint_controller/README.md, "Restart"): the restarted
# controller answers hold while the plant reports its valve timed out, then activates its law
# on the first state without that flag once it has a reference, with the held valve's command 0
# as its output; the transfer bias b = -(law output) then decays by exp(-Ts / bumpless_decay_s) a
# tick (1 ms / 50 ms: 2 % of b). A cold start would instead jump at once to the law's output,
# at least its proportional part a = Kp |e| (e: joint 3's tracking error at the takeover, a few
# cm after ~0.2 s held mid-motion; Kp 0.155 per m in deploy/params/joints.yaml). So:
#   the first command the plant applies from the restarted law  <= kFirstShare a
#     (0 if it is the law's first output; when the plant missed that one, the law's own change
#     since: the error ramps mid-motion and the fractional derivative of a ramp grows as
#     sqrt(t), steepest at the start: measured up to 12.6 % of a for the second output. A jump
#     of the restart's is >= a: one of 3.6 a was seen when the law started on the tick-0 rule's
#     fallback before its first reference, fixed in controller_core.cpp)
#   every step in the next 300 ms between applied (not held) ticks  <= kStepShare a + s
#     (2 % of b a tick, plus the law's own change while tracking: s = the largest step of an
#     undisturbed controller in the same window. On a loaded machine all six laws jump together
#     when late states arrive at once: measured 3.4e-4 for every joint at the same tick, 42 % of
#     a small a, which is no bump of the restart's)
set -euo pipefail
build=$1; src=$2
work=$(mktemp -d /tmp/bolter-restart-XXXXXX)
launcher=""
cleanup() {
  [ -z "$launcher" ] || kill -INT "$launcher" 2>/dev/null || true
  wait 2>/dev/null || true
  if [ -n "${BOLTER_KEEP_TEST_DIR:-}" ]; then echo "kept $work" >&2; else rm -rf "$work"; fi
}
trap cleanup EXIT
fail() { echo "controller_restart: FAIL: $*" >&2; tail -n 30 "$work/launch.log" >&2 || true; exit 1; }

kTimeout=25       # command_timeout_ticks (as in controller_faults.sh: no holds from load stalls)
kKp=0.155         # deploy/params/joints.yaml, checked below
kFirstShare=0.25
kStepShare=0.15
kSettleTicks=300
kMinError=0.005   # m: below this error at the takeover the test could not tell a jump from none

sed "s/command_timeout_ticks: 3 /command_timeout_ticks: $kTimeout /" "$src/deploy/params/joints.yaml" >"$work/joints.yaml"
grep -q "command_timeout_ticks: $kTimeout " "$work/joints.yaml" || fail "cannot set command_timeout_ticks"
grep -q "kp: $kKp " "$work/joints.yaml" || fail "deploy/params/joints.yaml no longer has kp $kKp: update kKp"
# The shipped real-time deployment, with its parameter file replaced and the controllers
# restarted by the supervisor.
sed -e "s|^params: .*|params: $work/joints.yaml|" -e "s|^transport_profile: \(.*\)|transport_profile: $src/deploy/deployments/\1|" -e "s|^geometry: \([^ ]*\).*|geometry: $src/deploy/deployments/\1|" \
    -e 's|^    args: \[--joint, "{joint}", --mode, "{mode}"\]|&\n    restart: always|' \
    "$src/deploy/deployments/local-realtime.yaml" >"$work/deployment.yaml"
grep -q "restart: always" "$work/deployment.yaml" || fail "cannot add the restart policy"

printf '0.0 move 0.20 0.45 0.20 0.45 0.45 0.20 duration 1\n3.0 end\n' >"$work/move.txt"
"$build/tools/launcher/bolter-launch" "$work/deployment.yaml" --scenario "$work/move.txt" \
  --run-dir "$work/run" --no-record >"$work/launch.log" 2>&1 &
launcher=$!
for _ in $(seq 1 400); do grep -q 'processes ready' "$work/launch.log" && break; sleep 0.05; done
grep -q 'processes ready' "$work/launch.log" || fail "the system never became ready"
sleep 0.5
victim=$(sed -n 's/.*started .*joint_controller\.3=\([0-9]*\).*/\1/p' "$work/launch.log" | head -n 1)
[ -n "$victim" ] || fail "no process of joint controller 3 found"
kill -KILL "$victim"
rc=0; wait "$launcher" || rc=$?
launcher=""
grep -q "restarted 'joint_controller.3'" "$work/launch.log" || fail "the launcher did not restart joint controller 3"
grep -q "stopped 9 processes" "$work/launch.log" || fail "not every process was running at the end (exit $rc)"
[ -f "$work/run/plant.csv" ] || fail "no plant recording"

# Columns: tick,t_s, then per joint q v u r sp f; joint 3: q 15, u 17, r 18, f 20.
awk -F, -v timeout_flag=8 -v kp=$kKp -v first_share=$kFirstShare -v step_share=$kStepShare \
    -v settle=$kSettleTicks -v min_error=$kMinError '
  function abs(x) { return x < 0 ? -x : x }
  NR == 1 { next }
  {
    n++; t = int($20 / timeout_flag) % 2; u[n] = $17; q[n] = $15; h[n] = int($20 / 4) % 2
    for (j = 1; j <= 6; j++) { uj[j, n] = $(2 + 6 * (j - 1) + 3); hj[j, n] = int($(2 + 6 * (j - 1) + 6) / 4) % 2 }
    if ($18 !~ /nan/) { last_q = $15; last_r = $18 }  # r: the reference the plant observed
    r[n] = last_r
    # The takeover follows the longest block of timed-out ticks, the one of the kill: it lasts
    # the restart (process start, discovery, first states: 60-241 ticks measured). A load stall of
    # the restarted (or any) controller past command_timeout_ticks makes a short block too (one
    # of 26 ticks seen at tick 2030, after the move): its controller keeps its law, no takeover.
    if (t && !prev) { blocks++; cur = n }
    if (!t && prev && n - cur > longest) { longest = n - cur; start = cur; resume = n }
    prev = t
  }
  END {
    printf "ticks %d; joint 3 held blocks %d, the longest %d ticks from tick %d, resumed at %d\n", n, blocks, longest, start, resume
    if (blocks < 1) { print "FAIL joint 3 was never held after its controller was killed"; exit 1 }
    if (prev || resume <= start) { print "FAIL joint 3 still held at the end: the restarted controller did not take over"; exit 1 }
    if (r[resume] == "") { print "FAIL the plant observed no reference for joint 3"; exit 1 }
    e = abs(r[resume] - q[resume]); a = kp * e
    # The takeover: the first tick the plant applies the restarted law (the controller may
    # answer hold first, JOINT_VALVE_HELD, while it waits for the plant); its command is the
    # step from the held valve (0).
    for (k1 = resume; k1 <= n && h[k1]; k1++) {}
    if (k1 > n) { print "FAIL the restarted controller never drove the valve"; exit 1 }
    first = u[k1]
    # Then steps between ticks whose valve was applied: a later hold by the controller itself for
    # a late reference (JOINT_VALVE_HELD without the timeout) centres the valve and the law
    # output returns after it, a documented step that a loaded machine causes at any time.
    worst = 0; own_holds = 0
    for (k = k1 + 1; k <= k1 + settle && k <= n; k++) {
      if (h[k] || h[k - 1]) { own_holds += h[k]; continue }
      if (abs(u[k] - u[k - 1]) > worst) worst = abs(u[k] - u[k - 1])
    }
    # The undisturbed controllers (joints 1, 2, 4, 5, 6: the same move, the same parameters):
    # their largest step in the same window.
    others = 0
    for (j = 1; j <= 6; j++) {
      if (j == 3) continue
      for (k = k1 + 1; k <= k1 + settle && k <= n; k++) {
        if (hj[j, k] || hj[j, k - 1]) continue
        if (abs(uj[j, k] - uj[j, k - 1]) > others) others = abs(uj[j, k] - uj[j, k - 1])
      }
    }
    printf "takeover at tick %d (resumed %d): error %.4f m, a cold start would command >= %.5f; first command %.2e (%.1f %% of it), largest step %.2e (%.1f %%; undisturbed controllers %.2e) in %d ticks after (%d of them held for late references)\n", k1, resume, e, a, first, 100 * abs(first) / a, worst, 100 * worst / a, others, settle, own_holds
    if (e < min_error) { print "FAIL the error at the takeover is too small to tell"; exit 1 }
    if (abs(first) > first_share * a) { print "FAIL the first command after the takeover jumped"; bad = 1 }
    if (worst > step_share * a + others) { print "FAIL a command step after the takeover exceeds the bound"; bad = 1 }
    # The restarted controller drives joint 3 to its goal: within 2 mm at the end (2 % of its
    # 0.1 m move; the undisturbed joints end within ~0.2 mm).
    printf "joint 3 final error %.2e m\n", last_q - last_r
    if (abs(last_q - last_r) > 2e-3) { print "FAIL joint 3 did not reach its reference after the takeover"; bad = 1 }
    exit bad
  }' "$work/run/plant.csv" || fail "the takeover was not bumpless (see above)"
echo "controller_restart: ok"
