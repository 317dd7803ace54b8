#!/usr/bin/env python3
"""Both booms drill their halves of the roof side by side in one lockstep run, recorded, and the
replay checked.

bolter-launch runs deploy/scenarios/two-booms-roof.txt (deploy/plans/roof-3x3.yaml on the right
boom, roof-3x3-left.yaml, its mirror image, on the left; each hole confirmed as soon as asked) on
tests/system/deployments/two-booms-bolting.yaml (one planner for both booms, --clearance 0.5).
Checked:
  * each boom reached every one of its plan's 9 holes with the bit within 2 mm and 0.2 deg of the
    plan (the planner's "bit error" of each hole, measured from the joint states through the
    forward kinematics once settled), and drilled it (approach and retract completed);
  * the booms never came closer than the planner's clearance (0.5 m) over the recorded run:
    bolter-bag clearance, from both booms' recorded joint states at every tick. Its least
    distance is bounded above independently: at the plans' last holes (y = -0.5 and +0.5 m,
    square to the roof) the two bits, the ends of the feed links, stand 1.0 m apart within
    2 mm each, so the least distance between the links is at most 1.004 m;
  * bolter-bag check replays the recorded goals of both booms into a fresh lockstep system
    built from what the recording holds (deployment, parameters, geometry): EQUAL.
The run's wall time is printed (CI cost).
Usage: two_booms_bolting_test.py BUILD_DIR SOURCE_DIR
"""
import os
import re
import subprocess
import sys
import tempfile

from run_checks import Checks, launch, replay_check

BUILD, SOURCE = sys.argv[1], sys.argv[2]
BAG = os.path.join(BUILD, "tools/bag/bolter-bag")
DEPLOYMENT = "tests/system/deployments/two-booms-bolting.yaml"
SCENARIO = "deploy/scenarios/two-booms-roof.txt"
ARMS = ("right", "left")
HOLES = 9  # each plan: 3 rows x 3 holes
MAX_MM, MAX_DEG = 2.0, 0.2  # the requirement's positioning tolerance at the bit
CLEARANCE_M = 0.5  # the deployment's planner --clearance
LAST_HOLES_APART_M = 1.0  # the plans' last holes: across -0.5 and +0.5 m, vertical
HOLE_LINE = re.compile(r"plan (right|left) hole (\d+) \((row \d hole \d)\): "
                       r"bit error ([0-9.]+) mm ([0-9.]+) deg")

CHECKS = Checks("two booms bolting")
check = CHECKS.check


with tempfile.TemporaryDirectory(prefix="two-booms-bolting-") as tmp:
    run_dir = os.path.join(tmp, "run")
    run = launch(BUILD, SOURCE, [DEPLOYMENT, "--scenario", SCENARIO, "--run-dir", run_dir],
                 "lockstep run of both plans", tail=8000)
    check(run.returncode == 0, f"bolter-launch exits 0 (got {run.returncode})")

    holes = {(m.group(1), int(m.group(2))): (m.group(3), float(m.group(4)), float(m.group(5)))
             for m in HOLE_LINE.finditer(run.stdout)}
    for arm in ARMS:
        got = sorted(n for a, n in holes if a == arm)
        check(got == list(range(1, HOLES + 1)), f"{arm} boom: all {HOLES} holes reported: {got}")
    for (arm, n), (label, mm, deg) in sorted(holes.items()):
        check(mm <= MAX_MM and deg <= MAX_DEG,
              f"{arm} hole {n} ({label}): bit error {mm} mm <= {MAX_MM}, {deg} deg <= {MAX_DEG}")
    for plan in ("roof-3x3.yaml", "roof-3x3-left.yaml"):
        check(f"plan deploy/plans/{plan}: {HOLES} holes drilled" in run.stdout,
              f"{plan} ran to its end")
    for arm in ARMS:
        approaches = len(re.findall(rf"goal \d+ \({arm}\) 'hole \d/9 [^']*: approach 0\.9'",
                                    run.stdout))
        retracts = len(re.findall(rf"goal \d+ \({arm}\) 'hole \d/9 [^']*: retract 0\.9'",
                                  run.stdout))
        check(approaches == HOLES and retracts == HOLES,
              f"{arm} boom: each hole approached and retracted by standoff + depth "
              f"({approaches} approaches, {retracts} retracts)")
    check(re.search(r"': rejected", run.stdout) is None,
          "the planner rejected no goal of either plan")

    bag = os.path.join(run_dir, "run.bag")
    check(os.path.exists(bag), "the run is recorded")
    if os.path.exists(bag):
        cl = subprocess.run([BAG, "--no-progress", "clearance", bag, "--at-least", str(CLEARANCE_M)],
                            cwd=SOURCE, capture_output=True, text=True, timeout=600)
        print(cl.stdout + cl.stderr[-2000:])
        m = re.search(r"least distance between their links ([0-9.]+) m", cl.stdout)
        check(cl.returncode == 0 and m is not None,
              f"bolter-bag clearance: never closer than {CLEARANCE_M} m (exit {cl.returncode})")
        if m:
            least = float(m.group(1))
            check(CLEARANCE_M <= least <= LAST_HOLES_APART_M + 2 * MAX_MM / 1000,
                  f"the least distance {least} m is within [{CLEARANCE_M}, "
                  f"{LAST_HOLES_APART_M + 2 * MAX_MM / 1000}] m")
        # The recorded deployment, parameter file and geometry: the recording alone is the test.
        replay_check(CHECKS, BUILD, SOURCE, bag)

CHECKS.finish()
