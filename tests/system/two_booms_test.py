#!/usr/bin/env python3
"""The machine's two booms in one lockstep run: the shipped deploy/deployments/two-booms.yaml
with deploy/scenarios/two-booms.txt (a plant, six controllers, a shaper and a planner per boom,
each on its arm's topics bolter/ARM/..., and one recorder), recorded, and its replay checked.

Expected positions come from the files, not the code: the named poses of the parameter file
(deploy/params/joints.yaml) and the scenario's own move targets. Checked, per boom, from the
recording's joint states (bolter/right/joint_state, bolter/left/joint_state):
  * every tick of the run recorded for each of the six joints;
  * each boom at the target of its own goals once they settled (2 mm, the scenario leaving each 5 s), and never at the other's:
    the right boom's drill_swing (joint 5: 0.55 m in both its poses) never leaves 0.55 m
    while the left boom's goes to the scenario's 0.80 m; a goal without an arm reaches both;
  * the one planner of both booms rejects the goal that would swing the left boom into the
    right one (closer than the deployment's 0.5 m clearance), with the reason;
  * bolter-bag check replays both booms' goals into a fresh lockstep system: EQUAL;
  * live, bolter-console --arm left moves the left boom to its drill pose and the right one
    stays at home; each boom's services report under their arm's name.
Usage: two_booms_test.py BUILD_DIR SOURCE_DIR
"""
import csv
import os
import subprocess
import sys
import tempfile
import time

import yaml
from run_checks import Checks

BUILD, SOURCE = sys.argv[1], sys.argv[2]
LAUNCH = os.path.join(BUILD, "tools/launcher/bolter-launch")
BAG = os.path.join(BUILD, "tools/bag/bolter-bag")
DEPLOYMENT = "deploy/deployments/two-booms.yaml"
SCENARIO = "deploy/scenarios/two-booms.txt"
TS = 0.001  # joints.yaml's sample time
TOL_M = 2e-3  # the positioning tolerance the machine is held to (at the bit, for its holes)

CHECKS = Checks("two booms")
check = CHECKS.check


with open(os.path.join(SOURCE, "deploy/params/joints.yaml")) as f:
    poses = yaml.safe_load(f)["poses"]
# The scenario's lines: (time, arm or None, the targets its goal moves to).
goals = []
with open(os.path.join(SOURCE, SCENARIO)) as f:
    for line in f:
        words = line.split("#")[0].split()
        if not words or words[1] == "end":
            if words:
                end_s = float(words[0])
            continue
        if words[-1] == "expect-reject":  # refused: the boom holds where it was
            continue
        arm = words[1][:-1] if words[1].endswith(":") else None
        cmd = words[2:] if arm else words[1:]
        target = poses[cmd[1]] if cmd[0] == "pose" else [float(x) for x in cmd[1:7]]
        goals.append((float(words[0]), arm, target))
print("scenario goals:", goals)

with tempfile.TemporaryDirectory(prefix="two-booms-") as tmp:
    run_dir, runs = os.path.join(tmp, "run"), os.path.join(tmp, "runs")
    t0 = time.monotonic()
    launch = subprocess.run([LAUNCH, DEPLOYMENT, "--scenario", SCENARIO, "--run-dir", run_dir,
                             "--runs-dir", runs, "--quiet"],
                            cwd=SOURCE, capture_output=True, text=True, timeout=600)
    print(launch.stdout[-4000:], launch.stderr[-3000:])
    print(f"lockstep run of both booms: {time.monotonic() - t0:.1f} s wall")
    check(launch.returncode == 0, f"bolter-launch exits 0 (got {launch.returncode})")
    # The one planner of both booms refuses the left boom's swing into the right one's path.
    check("rejected (the booms would come" in launch.stdout and "clearance 0.500 m" in launch.stdout,
          "the goal that would bring the booms within the clearance is rejected, with the reason")
    bags = [os.path.join(runs, d, "run.bag") for d in os.listdir(runs) if d != "latest"] \
        if os.path.isdir(runs) else []
    check(len(bags) == 1 and os.path.exists(bags[0]), f"one recording: {bags}")
    if not bags:
        sys.exit(1)
    bag = bags[0]
    ticks = round(end_s / TS)

    position = {}  # (arm, joint) -> list indexed by tick
    for arm in ("right", "left"):
        out = os.path.join(tmp, f"{arm}.csv")
        exp = subprocess.run([BAG, "--no-progress", "export", bag, "--topic",
                              f"bolter/{arm}/joint_state", "--out", out],
                             capture_output=True, text=True, timeout=300)
        check(exp.returncode == 0, f"export of bolter/{arm}/joint_state: {exp.stderr.strip()[-300:]}")
        for j in range(1, 7):
            position[(arm, j)] = [None] * ticks
        with open(out, newline="") as f:
            for row in csv.DictReader(f):
                k, j = int(row["header.tick"]), int(row["joint"])
                if k < ticks:
                    position[(arm, j)][k] = float(row["position"])
        for j in range(1, 7):
            missing = sum(p is None for p in position[(arm, j)])
            check(missing == 0, f"{arm} joint {j}: every one of {ticks} ticks recorded ({missing} missing)")

    def at(arm, t_s):
        return [position[(arm, j)][min(ticks - 1, round(t_s / TS))] or 0.0 for j in range(1, 7)]

    # Each goal's target, just before the next goal of the same arm (or the end): settled there.
    for arm in ("right", "left"):
        own = [(t, target) for (t, a, target) in goals if a in (None, arm)]
        for i, (t, target) in enumerate(own):
            until = own[i + 1][0] if i + 1 < len(own) else end_s
            got = at(arm, until - 0.01)
            err = max(abs(g - w) for g, w in zip(got, target))
            check(err <= TOL_M, f"{arm}: the goal of t={t} s reached by t={until - 0.01:.2f} s "
                                f"(largest error {err * 1e3:.3f} mm; at {got})")
    right5 = max(abs(p - 0.55) for p in position[("right", 5)])
    left5 = max(position[("left", 5)])
    check(right5 <= TOL_M, f"the right boom's joint 5 stays at 0.55 m (largest departure {right5 * 1e3:.3f} mm)")
    check(abs(left5 - 0.80) <= TOL_M, f"the left boom's joint 5 goes to 0.80 m (highest {left5:.4f} m)")

    t1 = time.monotonic()
    replay = subprocess.run([BAG, "--no-progress", "check", bag, "--work-dir", os.path.join(tmp, "check")],
                            cwd=SOURCE, capture_output=True, text=True, timeout=900)
    print(replay.stdout[-2000:], replay.stderr[-2000:])
    print(f"replay check: {time.monotonic() - t1:.1f} s wall")
    check(replay.returncode == 0 and "EQUAL" in replay.stdout,
          f"bolter-bag check replays both booms EQUAL (exit {replay.returncode})")
    check("bolter/left/joint_state" in replay.stdout and "bolter/right/valve_command" in replay.stdout,
          "the replay compares both booms' states and commands")

# Live: the console commands one boom by name (--arm), the other stays where it was.
CONSOLE = os.path.join(BUILD, "tools/console/bolter-console")


def status_positions(text):
    """The position column of the console's status table, joints 1..6."""
    out = {}
    for line in text.splitlines():
        w = line.split()
        if len(w) > 3 and w[0] in "123456" and len(w[0]) == 1:
            out[int(w[0])] = None if w[2] == "-" else float(w[2])  # "-": none heard yet
    return [out.get(j) for j in range(1, 7)]


live = subprocess.Popen([LAUNCH, DEPLOYMENT, "--no-record", "--quiet"], cwd=SOURCE,
                        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
try:
    seen = ""
    deadline = time.monotonic() + 120
    while "live system" not in seen and time.monotonic() < deadline:
        line = live.stdout.readline()
        if not line:
            break
        seen += line
    check("live system" in seen, "the two booms run live")
    with tempfile.NamedTemporaryFile("w", suffix=".txt", delete=False) as f:
        # Completed when the setpoints arrive; the arm follows the shaped reference, which ends
        # ~0.31 s later, within the loop's time constant of 0.14 s: 3 s is more than enough.
        f.write("pose drill\nwait-done\nwait 3\nstatus\n")
        commands = f.name
    left = subprocess.run([CONSOLE, "--arm", "left", "--file", commands],
                          cwd=SOURCE, capture_output=True, text=True, timeout=120)
    os.unlink(commands)
    print(left.stdout[-1500:], left.stderr[-800:])
    check(left.returncode == 0, f"bolter-console --arm left: pose drill completes (exit {left.returncode})")
    got = status_positions(left.stdout)
    check(all(g is not None and abs(g - w) <= TOL_M for g, w in zip(got, poses["drill"])),
          f"the left boom is at its drill pose: {got}")
    # A console that has just joined shows what it has heard: first its boom's plant.
    with tempfile.NamedTemporaryFile("w", suffix=".txt", delete=False) as f:
        f.write("wait-services right.plant_emulator right.planner timeout 20\nwait 0.5\nstatus\n")
        commands = f.name
    right = subprocess.run([CONSOLE, "--arm", "right", "--file", commands], cwd=SOURCE,
                           capture_output=True, text=True, timeout=60)
    os.unlink(commands)
    print(right.stdout[-2500:], right.stderr[-800:])
    got = status_positions(right.stdout)
    check(right.returncode == 0 and all(g is not None and abs(g - w) <= 1e-3
                                        for g, w in zip(got, poses["home"])),
          f"the right boom stayed at home: {got}")
    check("left.planner" in left.stdout and "right.planner" in left.stdout,
          "each boom's services report under their arm's name")
finally:
    live.send_signal(2)
    try:
        live.wait(timeout=30)
    except subprocess.TimeoutExpired:
        live.kill()

CHECKS.finish()
