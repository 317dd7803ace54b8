#!/usr/bin/env python3
"""A bolting plan executed in a lockstep run, recorded, and its replay checked.

bolter-launch runs deploy/scenarios/roof-3x3.txt (the example plan deploy/plans/roof-3x3.yaml,
each hole confirmed as soon as asked) on tests/system/deployments/bolting.yaml. Checked:
  * every one of the plan's 9 holes reached, with the bit within 2 mm and 0.2 deg of the plan
    (the planner's "bit error" of each hole, measured from the joint states through the
    forward kinematics once settled), as the launcher reports and as the recording holds it
    (bolter/goal_status, exported);
  * every hole drilled: approach and retract completed;
  * bolter-bag check replays the recorded goals into a fresh lockstep system: EQUAL.
The run's wall time is printed (CI cost).
Usage: bolting_plan_test.py BUILD_DIR SOURCE_DIR
"""
import csv
import os
import re
import subprocess
import sys
import tempfile

from run_checks import Checks, launch, replay_check

BUILD, SOURCE = sys.argv[1], sys.argv[2]
BAG = os.path.join(BUILD, "tools/bag/bolter-bag")
DEPLOYMENT = "tests/system/deployments/bolting.yaml"
HOLES = 9  # deploy/plans/roof-3x3.yaml: 3 rows x 3 holes
MAX_MM, MAX_DEG = 2.0, 0.2  # the requirement's positioning tolerance at the bit
HOLE_LINE = re.compile(r"plan hole (\d+) \((row \d hole \d)\): bit error ([0-9.]+) mm ([0-9.]+) deg")

CHECKS = Checks("bolting plan")
check = CHECKS.check


with tempfile.TemporaryDirectory(prefix="bolting-") as tmp:
    run_dir = os.path.join(tmp, "run")
    run = launch(BUILD, SOURCE, [DEPLOYMENT, "--scenario", "deploy/scenarios/roof-3x3.txt",
                                 "--run-dir", run_dir], "lockstep run of the plan")
    check(run.returncode == 0, f"bolter-launch exits 0 (got {run.returncode})")

    holes = {int(m.group(1)): (m.group(2), float(m.group(3)), float(m.group(4)))
             for m in HOLE_LINE.finditer(run.stdout)}
    check(sorted(holes) == list(range(1, HOLES + 1)), f"all {HOLES} holes reported: {sorted(holes)}")
    for n, (label, mm, deg) in sorted(holes.items()):
        check(mm <= MAX_MM and deg <= MAX_DEG,
              f"hole {n} ({label}): bit error {mm} mm <= {MAX_MM}, {deg} deg <= {MAX_DEG}")
    check(f"{HOLES} holes drilled" in run.stdout, "the plan ran to its end")
    check(run.stdout.count("approach 0.9") >= HOLES and run.stdout.count("retract 0.9") >= HOLES,
          "each hole approached and retracted by standoff + depth (0.9 m)")

    bag = os.path.join(run_dir, "bolting.bag")
    check(os.path.exists(bag), "the run is recorded")
    if os.path.exists(bag):
        # The recording holds each hole's error: the completed statuses of the drill-at goals.
        csv_path = os.path.join(tmp, "status.csv")
        exp = subprocess.run([BAG, "export", bag, "--topic", "bolter/goal_status", "--out", csv_path],
                             cwd=SOURCE, capture_output=True, text=True, timeout=120)
        check(exp.returncode == 0, f"bolter-bag export exits 0: {exp.stderr.strip()[-300:]}")
        recorded = set()
        if exp.returncode == 0:
            with open(csv_path, newline="") as f:
                for row in csv.DictReader(f):
                    m = re.search(r"bit error ([0-9.]+) mm ([0-9.]+) deg", row.get("reason", ""))
                    if m and float(m.group(1)) <= MAX_MM and float(m.group(2)) <= MAX_DEG:
                        recorded.add(row["reason"])
        # 9 positioning goals plus 18 feed moves report a bit error; the positioning ones are
        # the plan's holes (the feed's are along the hole).
        check(len(recorded) >= HOLES, f"the recording holds the bit error of every hole ({len(recorded)} statuses)")
        replay_check(CHECKS, BUILD, SOURCE, bag, "--deployment", DEPLOYMENT)

CHECKS.finish()
