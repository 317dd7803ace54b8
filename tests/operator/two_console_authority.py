#!/usr/bin/env python3
"""Command authority with two real consoles against the running real-time system.

Terminal 1 starts the system (`bolter-launch deploy/deployments/local-realtime.yaml --netns
bolter-authority`); consoles A and B join it (`bolter-launch attach ... -- bolter-console
--source console-a|console-b`) on ptys, typed at like people:

  A  pose drill                accepted: nobody held authority, A is granted it with its goal
  B  authority status          shows A holding it
  B  pose home                 rejected, the reason naming A
  B  authority request         refused, naming A
  A  wait-done                 then B asks again until the planner's tick is past A's grant
  B  authority request ...     + the timeout (5 s: 5000 ticks): A's console keeps its hold
  B  pose home                 alive, so B is still refused and rejected
  A  authority release
  B  authority request         granted
  B  pose home; wait-done      B moves the arm
  A  pose drill                rejected, the reason naming B
  B  authority release; A authority request (granted); A pose drill (accepted)
  B  estop on                  B has no authority, yet the stop is obeyed; estop off
  A  wait-done                 A's goal ended "stopped" by the emergency stop

Asserted from the plant emulator's recording (plant.csv: what the joints did): the joints came
within 10 mm of the drill pose, then within 20 mm of the home pose (B's move), and then never
within 10 mm of the drill pose again (A's refused goal did not move the arm, its accepted one
was cut by the stop); A's last move was under way (joint 1 extending) when every valve was held
by the emergency stop, and while it was held no joint moved more than 0.5 mm once the first
0.8 s had coasted the motion out.

Usage: two_console_authority.py BUILD_DIR SOURCE_DIR   (root; ctest runs it isolated)
"""
import os
import re
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "multihost"))
import netns_lab  # noqa: E402  (private mount namespace: tmpfs /run/netns and /dev/shm)
from live_session import EMERGENCY_STOP, VALVE_HELD, LiveSession, read_plant  # noqa: E402

import yaml  # noqa: E402

SESSION = None


def fail(msg):
    SESSION.fail(msg)


def main():
    global SESSION
    build, src = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    netns_lab.private_mounts()
    work = tempfile.mkdtemp(prefix="bolter-authority-")
    params = yaml.safe_load(open(os.path.join(src, "deploy/params/joints.yaml")))
    drill, home = params["poses"]["drill"], params["poses"]["home"]
    SESSION = LiveSession("two_console_authority", build, "bolter-authority")
    SESSION.start_system(src, work)
    a = SESSION.console(["--source", "console-a"], os.path.join(work, "console-a.log"))
    b = SESSION.console(["--source", "console-b"], os.path.join(work, "console-b.log"))

    no_authority = r"rejected: station 'console-b' has no command authority; 'console-a' holds it"
    a.expect("pose drill", r"goal \d+ accepted: pose drill")
    b.expect("authority status", r"command authority: 'console-a' holds it since tick \d+")
    b.expect("pose home", no_authority)
    b.expect("authority request", r"authority request refused: .*'console-a' holds it")
    out = b.expect("authority status", r"since tick (\d+) .* = (\d+) ticks")
    since, timeout = map(int, re.search(r"since tick (\d+) .* = (\d+) ticks", out).groups())
    a.type("wait-done 60", timeout=70)
    # A's keep-alives hold authority past the planner's timeout (planner.authority_timeout_s,
    # in plant ticks): B asks again until the planner's tick of its refusal is 10 % past it.
    deadline, last = time.monotonic() + 90, since
    while last < since + timeout * 11 // 10:
        if time.monotonic() > deadline:
            fail(f"the planner's tick did not pass {since} + {timeout} ticks in 90 s (at {last})")
        b.expect("authority request", r"authority request refused: .*'console-a' holds it")
        out = b.expect("authority status", r"'console-a' holds it .*last decision at tick \d+")
        last = int(re.search(r"last decision at tick (\d+)", out).group(1))
        b.type("wait 1")
    b.expect("pose home", no_authority)
    a.expect("authority release", r"command authority released by 'console-a'")
    b.expect("authority request", r"command authority granted to 'console-b'")
    b.expect("pose home", r"goal \d+ accepted: pose home")
    b.expect("wait-done 60", r"completed", timeout=70)
    b.type("wait 2")  # the loop's lag behind the reference settles at home
    a.expect("pose drill",
             r"rejected: station 'console-a' has no command authority; 'console-b' holds it")
    b.expect("authority release", r"released")
    a.expect("authority request", r"command authority granted to 'console-a'")
    a.expect("pose drill", r"goal \d+ accepted: pose drill")
    a.type("wait 2")  # the move under way (about 60 % of it at 1 kHz)
    b.expect("estop on", r"emergency stop engaged")
    b.type("wait 5")
    a.expect("wait-done 10", r"stopped")
    b.expect("estop off", r"emergency stop released")
    b.type("wait 0.5")
    a.close()
    b.close()
    rc = SESSION.ctrl_c()
    if rc != 130:
        fail(f"terminal 1 exited {rc} after Ctrl-C (want 130)")
    rows = read_plant(os.path.join(work, "run", "plant.csv"))
    check_motion(rows, drill, home)
    subprocess.run(["rm", "-rf", work])
    print("two_console_authority: OK (A moved, B refused naming A, A kept its hold past the "
          "timeout, B moved after A released, A refused naming B, B's e-stop stopped A's move)")


def near(rows, pose, tol, start=0):
    """The first index from `start` with every joint within `tol` m of `pose`. The tolerances
    leave room for the loop's lag behind its reference on a loaded host (the move is 0.8 m)."""
    return next((i for i in range(start, len(rows))
                 if all(abs(rows[i][f"q{j}"] - pose[j - 1]) < tol for j in range(1, 7))), None)


COAST_TICKS = 800  # 0.8 s at Ts = 1 ms (check_motion derives it)


def check_motion(rows, drill, home):
    d = near(rows, drill, 0.01)
    if d is None:
        fail("the joints never came within 10 mm of the drill pose (console A's first goal)")
    h = near(rows, home, 0.02, d)
    if h is None:
        fail("the joints never came within 20 mm of the home pose after the drill pose "
             "(console B's goal)")
    if near(rows, drill, 0.01, h) is not None:
        fail("the joints reached the drill pose again after home: a refused goal moved the arm "
             "or the emergency stop did not cut console A's last move")
    held = [all(int(r[f"f{j}"]) & VALVE_HELD and int(r[f"f{j}"]) & EMERGENCY_STOP and
                r[f"u{j}"] == 0 for j in range(1, 7)) for r in rows]
    e0 = next((i for i in range(h, len(rows)) if held[i]), None)
    if e0 is None:
        fail("no tick after the home pose had every valve held by the emergency stop")
    e1 = next((i for i in range(e0, len(rows)) if not held[i]), len(rows))
    # A's move (home -> drill: joint 1 extends, 0.10 -> 0.80 m; B's move to home retracted it)
    # was under way: joint 1 extending faster than 10 mm/s in the 200 ticks before the stop.
    speed = max(rows[i]["v1"] for i in range(max(h, e0 - 200), e0))
    if speed < 0.01:
        fail(f"console A's last move was not under way before the stop (joint 1 at most "
             f"{speed:.4f} m/s)")
    if e1 - e0 < COAST_TICKS + 400:
        fail(f"the emergency stop held every valve for only {e1 - e0} ticks (5 s typed)")
    # The first COAST_TICKS coast the motion out. With the valve centred, eq. 1's velocity obeys
    # v'' + 2 zeta wh v' + wh^2 v = 0 (paper plant: wh = 20.9 rad/s, zeta = 0.418), so |v(t)| <=
    # v0 e^(-zeta wh t) / sqrt(1 - zeta^2), and the way still to go after t is at most
    # v0 e^(-zeta wh t) / (zeta wh sqrt(1 - zeta^2)). A stop at the limit speed v0 = 0.25 m/s:
    # 2.3 mm left after 0.3 s, 0.03 mm after 0.8 s; twice that bounds the motion measured from
    # the row at 0.8 s on (0.06 mm), well under the 0.5 mm allowed.
    ref = rows[e0 + COAST_TICKS]
    worst = max(abs(r[f"q{j}"] - ref[f"q{j}"]) for r in rows[e0 + COAST_TICKS:e1]
                for j in range(1, 7))
    if worst > 5e-4:
        fail(f"a joint moved {worst * 1e3:.2f} mm while the emergency stop held")


if __name__ == "__main__":
    main()
