#!/usr/bin/env python3
"""The README's two-terminal session, run as an operator runs it.

Terminal 1 starts the real-time system in a named network namespace
(`bolter-launch deploy/deployments/local-realtime.yaml --netns bolter`); terminal 2 joins it
with `bolter-launch attach bolter -- bolter-console` and types, at the console's prompt on a real
terminal (a pty): status, pose drill, jog boom_lift 0.05 for 2, stop, estop on, estop off. Then
Ctrl-C in terminal 1 (SIGINT to its process group, as a terminal sends it).

Asserted from the plant emulator's own recording (plant.csv: what the joints did, not what the
console says):
  - the joints reached the drill pose of the parameter file (within 2 mm for 50 ticks);
  - boom_lift's jog of 2 s was cut short by `stop`: it moved, covered well under the full
    jog's 0.05 m/s x 2 s = 0.1 m, the planner then held one setpoint, and the joint ended within
    2 mm of it without running past it;
  - while the emergency stop was on, every valve was held (spool 0, JOINT_VALVE_HELD and
    JOINT_EMERGENCY_STOP) and no joint moved, although a jog was typed meanwhile;
  - Ctrl-C stopped everything (exit 130) and left nothing behind: no process of the run, no
    network namespace, no /dev/shm file.

Usage: two_terminal_session.py BUILD_DIR SOURCE_DIR   (root; ctest runs it isolated)
"""
import os
import re
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "multihost"))
import netns_lab  # noqa: E402  (private mount namespace: tmpfs /run/netns and /dev/shm)
from live_session import EMERGENCY_STOP, VALVE_HELD, LiveSession, read_plant  # noqa: E402
from user_shell import started_pids  # noqa: E402

import yaml  # noqa: E402

NETNS = "bolter"
SESSION = None


def fail(msg):
    SESSION.fail(msg)


def main():
    global SESSION
    build, src = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    netns_lab.private_mounts()
    work = tempfile.mkdtemp(prefix="bolter-session-")
    params = yaml.safe_load(open(os.path.join(src, "deploy/params/joints.yaml")))
    drill = params["poses"]["drill"]
    names = {int(k): v["name"] for k, v in params["joints"].items()}
    lift = next(j for j, n in names.items() if n == "boom_lift")

    SESSION = LiveSession("two_terminal_session", build, NETNS)
    SESSION.start_system(src, work)
    launch_log = SESSION.launch_log
    if f"bolter-launch attach {NETNS} -- bolter-console" not in SESSION.launch_text():
        fail("the launcher did not say how to join it")
    # Terminal 2.
    console_log = os.path.join(work, "terminal2.log")
    con = SESSION.console([], console_log)
    out = con.type("status")
    if "boom_lift" not in out:
        fail("status shows no joint names")
    out = con.type("pose drill")
    if not re.search(r"goal \d+ accepted: pose drill", out):
        fail("pose drill was not accepted")
    con.type("wait-done 60", timeout=70)
    con.type("wait 3")              # the loop's own lag behind the shaped reference settles
    out = con.type("jog boom_lift 0.05 for 2")
    if "accepted" not in out:
        fail("the jog was not accepted")
    con.type("wait 0.5")
    out = con.type("stop")
    if "accepted" not in out:
        fail("stop was not accepted")
    con.type("wait 1.5")
    out = con.type("estop on")
    if "emergency stop engaged" not in out:
        fail("the emergency stop was not engaged")
    con.type("wait 0.3")
    con.type("jog boom_lift 0.05 1")  # typed while stopped: must not move the joint
    con.type("wait 1.0")
    out = con.type("estop off")
    if "emergency stop released" not in out:
        fail("the emergency stop was not released")
    con.type("wait 0.5")
    con.close()

    # Ctrl-C in terminal 1.
    rc = SESSION.ctrl_c()
    log = open(launch_log).read()
    if rc != 130 or "everything stopped cleanly" not in log:
        fail(f"terminal 1 exited {rc} after Ctrl-C (want 130, stopped cleanly)")
    if f"network namespace '{NETNS}' deleted" not in log:
        fail("the namespace was not deleted")
    pids = started_pids(log)
    alive = [p for p in pids if os.path.exists(f"/proc/{p}")]
    if alive:
        fail(f"processes of the run still alive: {alive}")
    if os.listdir("/run/netns"):
        fail(f"namespaces left: {os.listdir('/run/netns')}")
    if os.listdir("/dev/shm"):
        fail(f"/dev/shm files left: {os.listdir('/dev/shm')}")

    check_motion(read_plant(os.path.join(work, "run", "plant.csv")), drill, lift)
    subprocess.run(["rm", "-rf", work])
    print(f"two_terminal_session: OK ({len(pids)} processes, namespace '{NETNS}' joined, "
          "pose reached, jog stopped, e-stop held, nothing left behind)")


def check_motion(rows, drill, lift):
    q = lambda r, j: r[f"q{j}"]
    v = lambda r, j: r[f"v{j}"]
    flags = lambda r, j: int(r[f"f{j}"])
    # 1. The drill pose reached: some stretch of 50 ticks with every joint within 2 mm of it.
    near = [all(abs(q(r, j) - drill[j - 1]) < 2e-3 for j in range(1, 7)) for r in rows]
    reached = next((i for i in range(len(rows) - 50) if all(near[i:i + 50])), None)
    if reached is None:
        fail("the joints never held the drill pose within 2 mm")
    # The e-stop block: every joint flagged held + emergency stop, spool 0 (the longest run).
    held = [all(flags(r, j) & VALVE_HELD and flags(r, j) & EMERGENCY_STOP and r[f"u{j}"] == 0
                for j in range(1, 7)) for r in rows]
    blocks, start = [], None
    for i, h in enumerate(held + [False]):
        if h and start is None:
            start = i
        if not h and start is not None:
            blocks.append((start, i))
            start = None
    if not blocks:
        fail("no tick had every valve held by the emergency stop")
    e0, e1 = max(blocks, key=lambda b: b[1] - b[0])
    # 2. The jog between the pose and the e-stop: boom_lift moved (> 10 mm/s), then came to
    # rest well short of the full jog (0.1 m) and stayed there until the e-stop.
    moving = [i for i in range(reached, e0) if v(rows[i], lift) > 0.01]
    if not moving:
        fail("boom_lift never jogged")
    j0 = moving[0]
    travel = q(rows[e0], lift) - q(rows[j0], lift)
    if not 0.002 < travel < 0.07:
        fail(f"boom_lift travelled {travel * 1e3:.1f} mm: the stop should cut the 100 mm jog "
             "to about a quarter of it")
    # Stopped: the setpoint the plant follows (sp, from the planner through the shaper) is the
    # same for the last 500 ticks before the e-stop (the planner holds where `stop` brought it),
    # and the joint is within 2 mm of it, never having run more than 1 mm past it (a lagging
    # loop still closes the last millimetre slowly, so its speed is not the test).
    sps = [r[f"sp{lift}"] for r in rows[e0 - 500:e0] if r[f"sp{lift}"] == r[f"sp{lift}"]]
    # (sp is unknown, NaN, at a tick whose reference came late: on a loaded machine most are.)
    if len(sps) < 20 or max(sps) - min(sps) > 1e-9:
        fail(f"boom_lift's setpoint still changed in the 500 ticks before the e-stop "
             f"({len(sps)} known, range {max(sps) - min(sps) if sps else 0:.2e} m)")
    held_at = sps[-1]
    past = max(q(r, lift) for r in rows[j0:e0]) - held_at
    if abs(q(rows[e0], lift) - held_at) > 2e-3 or past > 1e-3:
        fail(f"boom_lift at {q(rows[e0], lift):.4f} m, {past * 1e3:.2f} mm past the held "
             f"setpoint {held_at:.4f} m after stop")
    # 3. While the e-stop held: no joint moved more than 0.5 mm from where it was 50 ticks in
    # (the first ticks coast the motion out), though a jog was typed.
    if e1 - e0 < 500:
        fail(f"the emergency stop held every valve for only {e1 - e0} ticks")
    ref = rows[e0 + 50]
    worst = max(abs(q(r, j) - q(ref, j)) for r in rows[e0 + 50:e1] for j in range(1, 7))
    if worst > 5e-4:
        fail(f"e-stop block of {e1 - e0} ticks, largest motion in it {worst * 1e3:.2f} mm")


if __name__ == "__main__":
    main()
