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
import csv
import os
import pty
import re
import select
import signal
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "multihost"))
import netns_lab  # noqa: E402  (private mount namespace: tmpfs /run/netns and /dev/shm)
from user_shell import interrupt, started_pids, user_env  # noqa: E402

import yaml  # noqa: E402

NETNS = "bolter"
PROMPT = "bolter> "
# Flags of JointState/plant.csv (idl/bolter.idl JointFlags): bit 2 valve held, bit 6 e-stop.
VALVE_HELD, EMERGENCY_STOP = 4, 64


RUNNING = []  # terminal 1 (a Popen) and terminal 2 (a pid), stopped by fail()


def stop_running():
    for proc in RUNNING:
        try:
            if isinstance(proc, subprocess.Popen):
                interrupt(proc)
            else:
                os.kill(proc, signal.SIGKILL)
                os.waitpid(proc, 0)
        except (ProcessLookupError, ChildProcessError):
            pass


def fail(msg, *logs):
    stop_running()
    for path in logs:
        try:
            with open(path) as f:
                sys.stderr.write(f"--- {path} (last lines)\n" + "".join(f.readlines()[-25:]))
        except OSError:
            pass
    sys.exit(f"two_terminal_session: FAIL: {msg}")


class Console:
    """bolter-console on a pty, typed at like a person."""

    def __init__(self, argv, log):
        self.log = open(log, "w")
        self.out = ""
        self.pid, self.fd = pty.fork()
        if self.pid == 0:
            os.execvpe(argv[0], argv, user_env(BUILD))
        RUNNING.append(self.pid)

    def read_until(self, pattern, timeout, since=0):
        """Until `pattern` matches what the console printed from offset `since` on."""
        deadline = time.monotonic() + timeout
        while not re.search(pattern, self.out[since:]):
            left = deadline - time.monotonic()
            if left <= 0:
                return False
            r, _, _ = select.select([self.fd], [], [], min(left, 0.2))
            if r:
                try:
                    data = os.read(self.fd, 4096).decode(errors="replace")
                except OSError:
                    return bool(re.search(pattern, self.out[since:]))
                self.out += data
                self.log.write(data)
                self.log.flush()
        return True

    def type(self, line, timeout=30.0):
        """Types a command and waits for the next prompt; returns what it printed."""
        start = len(self.out)
        os.write(self.fd, (line + "\n").encode())
        if not self.read_until(r"(?s)" + re.escape(line) + r".*" + re.escape(PROMPT), timeout,
                               since=start):
            fail(f"the console did not come back to its prompt after '{line}'", self.log.name)
        return self.out[start:]

    def close(self):
        os.write(self.fd, b"quit\n")
        _, status = os.waitpid(self.pid, 0)
        return os.waitstatus_to_exitcode(status)


def read_plant(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return [{k: float(v) for k, v in r.items()} for r in rows]


def main():
    global BUILD
    BUILD, src = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    netns_lab.private_mounts()
    work = tempfile.mkdtemp(prefix="bolter-session-")
    launch_log = os.path.join(work, "terminal1.log")
    console_log = os.path.join(work, "terminal2.log")
    params = yaml.safe_load(open(os.path.join(src, "deploy/params/joints.yaml")))
    drill = params["poses"]["drill"]
    names = {int(k): v["name"] for k, v in params["joints"].items()}
    lift = next(j for j, n in names.items() if n == "boom_lift")

    # Terminal 1 (its own session and process group, as a terminal gives it). --run-dir keeps
    # the plant's recording for the assertions, --runs-dir keeps the bag out of the source tree.
    t1 = subprocess.Popen(
        [os.path.join(BUILD, "bin", "bolter-launch"),
         os.path.join(src, "deploy/deployments/local-realtime.yaml"), "--netns", NETNS,
         "--run-dir", os.path.join(work, "run"), "--runs-dir", os.path.join(work, "runs")],
        stdout=open(launch_log, "w"), stderr=subprocess.STDOUT, env=user_env(BUILD),
        start_new_session=True, cwd=work)
    RUNNING.append(t1)
    deadline = time.monotonic() + 60
    while "live system: running until Ctrl-C" not in open(launch_log).read():
        if t1.poll() is not None or time.monotonic() > deadline:
            fail("terminal 1's system never became live", launch_log)
        time.sleep(0.1)
    if f"bolter-launch attach {NETNS} -- bolter-console" not in open(launch_log).read():
        fail("the launcher did not say how to join it", launch_log)

    # Terminal 2.
    con = Console([os.path.join(BUILD, "bin", "bolter-launch"), "attach", NETNS, "--",
                   "bolter-console"], console_log)
    if not con.read_until(re.escape(PROMPT), 30):
        fail("no console prompt", console_log)
    con.type("wait-services plant_emulator planner shaper joint_controller.1 timeout 20")
    out = con.type("status")
    if "boom_lift" not in out:
        fail("status shows no joint names", console_log)
    out = con.type("pose drill")
    if not re.search(r"goal \d+ accepted: pose drill", out):
        fail("pose drill was not accepted", console_log)
    con.type("wait-done 60", timeout=70)
    con.type("wait 3")              # the loop's own lag behind the shaped reference settles
    out = con.type("jog boom_lift 0.05 for 2")
    if "accepted" not in out:
        fail("the jog was not accepted", console_log)
    con.type("wait 0.5")
    out = con.type("stop")
    if "accepted" not in out:
        fail("stop was not accepted", console_log)
    con.type("wait 1.5")
    out = con.type("estop on")
    if "emergency stop engaged" not in out:
        fail("the emergency stop was not engaged", console_log)
    con.type("wait 0.3")
    con.type("jog boom_lift 0.05 1")  # typed while stopped: must not move the joint
    con.type("wait 1.0")
    out = con.type("estop off")
    if "emergency stop released" not in out:
        fail("the emergency stop was not released", console_log)
    con.type("wait 0.5")
    rc = con.close()
    RUNNING.remove(con.pid)
    if rc != 0:
        fail(f"the console exited {rc}", console_log)

    # Ctrl-C in terminal 1.
    os.killpg(t1.pid, signal.SIGINT)
    try:
        rc = t1.wait(timeout=30)
    except subprocess.TimeoutExpired:
        fail("terminal 1 did not stop within 30 s of Ctrl-C", launch_log)
    log = open(launch_log).read()
    if rc != 130 or "everything stopped cleanly" not in log:
        fail(f"terminal 1 exited {rc} after Ctrl-C (want 130, stopped cleanly)", launch_log)
    if f"network namespace '{NETNS}' deleted" not in log:
        fail("the namespace was not deleted", launch_log)
    pids = started_pids(log)
    alive = [p for p in pids if os.path.exists(f"/proc/{p}")]
    if alive:
        fail(f"processes of the run still alive: {alive}", launch_log)
    if os.listdir("/run/netns"):
        fail(f"namespaces left: {os.listdir('/run/netns')}", launch_log)
    if os.listdir("/dev/shm"):
        fail(f"/dev/shm files left: {os.listdir('/dev/shm')}", launch_log)

    check_motion(read_plant(os.path.join(work, "run", "plant.csv")), drill, lift, launch_log)
    subprocess.run(["rm", "-rf", work])
    print(f"two_terminal_session: OK ({len(pids)} processes, namespace '{NETNS}' joined, "
          "pose reached, jog stopped, e-stop held, nothing left behind)")


def check_motion(rows, drill, lift, log):
    q = lambda r, j: r[f"q{j}"]
    v = lambda r, j: r[f"v{j}"]
    flags = lambda r, j: int(r[f"f{j}"])
    # 1. The drill pose reached: some stretch of 50 ticks with every joint within 2 mm of it.
    near = [all(abs(q(r, j) - drill[j - 1]) < 2e-3 for j in range(1, 7)) for r in rows]
    reached = next((i for i in range(len(rows) - 50) if all(near[i:i + 50])), None)
    if reached is None:
        fail("the joints never held the drill pose within 2 mm", log)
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
        fail("no tick had every valve held by the emergency stop", log)
    e0, e1 = max(blocks, key=lambda b: b[1] - b[0])
    # 2. The jog between the pose and the e-stop: boom_lift moved (> 10 mm/s), then came to
    # rest well short of the full jog (0.1 m) and stayed there until the e-stop.
    moving = [i for i in range(reached, e0) if v(rows[i], lift) > 0.01]
    if not moving:
        fail("boom_lift never jogged", log)
    j0 = moving[0]
    travel = q(rows[e0], lift) - q(rows[j0], lift)
    if not 0.002 < travel < 0.07:
        fail(f"boom_lift travelled {travel * 1e3:.1f} mm: the stop should cut the 100 mm jog "
             "to about a quarter of it", log)
    # Stopped: the setpoint the plant follows (sp, from the planner through the shaper) is the
    # same for the last 500 ticks before the e-stop (the planner holds where `stop` brought it),
    # and the joint is within 2 mm of it, never having run more than 1 mm past it (a lagging
    # loop still closes the last millimetre slowly, so its speed is not the test).
    sps = [r[f"sp{lift}"] for r in rows[e0 - 500:e0] if r[f"sp{lift}"] == r[f"sp{lift}"]]
    # (sp is unknown, NaN, at a tick whose reference came late: on a loaded machine most are.)
    if len(sps) < 20 or max(sps) - min(sps) > 1e-9:
        fail(f"boom_lift's setpoint still changed in the 500 ticks before the e-stop "
             f"({len(sps)} known, range {max(sps) - min(sps) if sps else 0:.2e} m)", log)
    held_at = sps[-1]
    past = max(q(r, lift) for r in rows[j0:e0]) - held_at
    if abs(q(rows[e0], lift) - held_at) > 2e-3 or past > 1e-3:
        fail(f"boom_lift at {q(rows[e0], lift):.4f} m, {past * 1e3:.2f} mm past the held "
             f"setpoint {held_at:.4f} m after stop", log)
    # 3. While the e-stop held: no joint moved more than 0.5 mm from where it was 50 ticks in
    # (the first ticks coast the motion out), though a jog was typed.
    if e1 - e0 < 500:
        fail(f"the emergency stop held every valve for only {e1 - e0} ticks", log)
    ref = rows[e0 + 50]
    worst = max(abs(q(r, j) - q(ref, j)) for r in rows[e0 + 50:e1] for j in range(1, 7))
    if worst > 5e-4:
        fail(f"e-stop block of {e1 - e0} ticks, largest motion in it {worst * 1e3:.2f} mm", log)


if __name__ == "__main__":
    main()
