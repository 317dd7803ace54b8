#!/usr/bin/env python3
"""The README's bolting plan from the console, run as an operator runs it.

Terminal 1 starts the real-time system (`bolter-launch deploy/deployments/local-realtime.yaml
--netns bolter-plan`, whose planner runs with the boom's geometry); terminal 2 joins it with
`bolter-launch attach bolter-plan -- bolter-console` on a pty and types the `bolter>` lines of the
README's console-plan block as written, then `confirm` at each further hole the console asks for,
until the plan's nine holes are drilled.

Asserted:
  - from the console: the plan checked ("9 holes, boom right, every hole inside the workspace"),
    each of the nine holes positioned with the bit within 2 mm and 0.2 deg of the plan (the
    planner's bit error, from the plant's joint states through the forward kinematics once
    settled), and "9 holes drilled";
  - from the plant emulator's own recording (plant.csv: what the joints did; its first 120000
    ticks): the drill feed (joint 6) ran out by the plan's standoff + depth, 0.9 m, and came
    back once for every approach the console saw end inside the recording (it is above its
    retracted position + 0.85 m in that many separate stretches).
Labelled "timing" (the session runs at 1 kHz on the wall clock, about 150 s).

Usage: console_bolting_plan.py BUILD_DIR SOURCE_DIR   (root; ctest runs it isolated)
"""
import os
import re
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "multihost"))
import netns_lab  # noqa: E402  (private mount namespace: tmpfs /run/netns and /dev/shm)
from live_session import PROMPT, LiveSession, read_plant  # noqa: E402

NETNS = "bolter-plan"
HOLES = 9  # deploy/plans/roof-3x3.yaml
MAX_MM, MAX_DEG = 2.0, 0.2
FEED_TRAVEL_M = 0.9  # the plan's standoff_m + depth_m
HOLE = re.compile(r"hole (\d+) \((row \d hole \d)\): bit error ([0-9.]+) mm ([0-9.]+) deg")


def readme_console_lines(src):
    readme = open(os.path.join(src, "README.md")).read()
    m = re.search(r"<!-- console-plan:begin -->\s*```\n(.*?)```\s*<!-- console-plan:end -->",
                  readme, re.S)
    if not m:
        sys.exit("console_bolting_plan: FAIL: README.md has no console-plan block")
    return [l[len(PROMPT):].strip() for l in m.group(1).splitlines() if l.startswith(PROMPT)]


def main():
    build, src = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    netns_lab.private_mounts()
    work = tempfile.mkdtemp(prefix="bolter-plan-session-")
    session = LiveSession("console_bolting_plan", build, NETNS)
    session.start_system(src, work)
    os.chdir(src)  # the README's plan path is the checkout's
    con = session.console([], os.path.join(work, "terminal2.log"))
    typed = readme_console_lines(src)
    if not typed or not any(l.startswith("plan ") for l in typed):
        session.fail(f"the README's console-plan block types no plan: {typed}")
    out = ""
    for line in typed:
        out += con.type(line, timeout=90)
    for _ in range(HOLES + 1):  # "and so on": confirm whatever hole the console positioned
        if f"{HOLES} holes drilled" in out:
            break
        out += con.type("confirm", timeout=90)
    con.close()
    if f"{HOLES} holes, boom right, every hole inside the workspace" not in out:
        session.fail("the plan was not checked and accepted")
    if f"{HOLES} holes drilled" not in out:
        session.fail(f"the plan did not run to its end: {out[-2000:]}")
    holes = {int(m.group(1)): (m.group(2), float(m.group(3)), float(m.group(4)))
             for m in HOLE.finditer(out)}
    if sorted(holes) != list(range(1, HOLES + 1)):
        session.fail(f"holes reported: {sorted(holes)}")
    for n, (label, mm, deg) in sorted(holes.items()):
        if mm > MAX_MM or deg > MAX_DEG:
            session.fail(f"hole {n} ({label}): bit error {mm} mm {deg} deg")
    session.ctrl_c()

    # The emulator's recording holds the run's first 120000 ticks (its --record-max-ticks): the
    # approaches that ended inside it are the ones to find there.
    rows = read_plant(os.path.join(work, "run", "plant.csv"))
    last = int(rows[-1]["tick"])
    approaches = set(re.findall(r"goal (\d+) accepted: hole \d+/\d+ [^:]*: approach ", out))
    ends = [int(t) for g, t in re.findall(r"goal (\d+) completed at tick (\d+)", out)
            if g in approaches]
    want = sum(1 for t in ends if t <= last)
    if len(approaches) != HOLES or want < HOLES - 3:
        session.fail(f"{len(approaches)} approaches, {want} ended by the recording's tick {last}")
    feed = [r["q6"] for r in rows]
    out_at = min(feed) + FEED_TRAVEL_M - 0.05
    runs, above = 0, False
    for q in feed:
        if q > out_at and not above:
            runs += 1
        above = q > out_at
    if runs != want:
        session.fail(f"the feed ran out {runs} times (above {out_at:.3f} m) in the recording's "
                     f"{last + 1} ticks; {want} approaches ended in them")
    subprocess.run(["rm", "-rf", work])
    worst = max(mm for _, mm, _ in holes.values())
    print(f"console_bolting_plan: OK ({HOLES} holes, worst bit error {worst} mm, the feed out "
          f"and back {runs} times in the recorded {last + 1} ticks)")


if __name__ == "__main__":
    main()
