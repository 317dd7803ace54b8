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
300 ticks had coasted the motion out.

Usage: two_console_authority.py BUILD_DIR SOURCE_DIR   (root; ctest runs it isolated)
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
from user_shell import interrupt, user_env  # noqa: E402

import yaml  # noqa: E402

NETNS = "bolter-authority"
PROMPT = "bolter> "
# JointState/plant.csv flags (idl/bolter.idl): 4 valve held, 64 emergency stop.
VALVE_HELD, EMERGENCY_STOP = 4, 64
RUNNING = []
LOGS = []


def fail(msg):
    for proc in RUNNING:
        try:
            if isinstance(proc, subprocess.Popen):
                interrupt(proc)
            else:
                os.kill(proc, signal.SIGKILL)
                os.waitpid(proc, 0)
        except (ProcessLookupError, ChildProcessError):
            pass
    for path in LOGS:
        try:
            with open(path) as f:
                sys.stderr.write(f"--- {path} (last lines)\n" + "".join(f.readlines()[-30:]))
        except OSError:
            pass
    sys.exit(f"two_console_authority: FAIL: {msg}")


class Console:
    """bolter-console on a pty."""

    def __init__(self, argv, log, env):
        self.log = open(log, "w")
        LOGS.append(log)
        self.out = ""
        self.pid, self.fd = pty.fork()
        if self.pid == 0:
            os.execvpe(argv[0], argv, env)
        RUNNING.append(self.pid)

    def read_until(self, pattern, timeout, since=0):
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
        start = len(self.out)
        os.write(self.fd, (line + "\n").encode())
        if not self.read_until(r"(?s)" + re.escape(line) + r".*" + re.escape(PROMPT), timeout,
                               since=start):
            fail(f"{self.log.name}: no prompt after '{line}'")
        return self.out[start:]

    def expect(self, line, pattern, timeout=30.0):
        out = self.type(line, timeout)
        if not re.search(pattern, out):
            fail(f"{self.log.name}: '{line}' printed {out!r}, expected /{pattern}/")
        return out

    def close(self):
        os.write(self.fd, b"quit\n")
        _, status = os.waitpid(self.pid, 0)
        RUNNING.remove(self.pid)
        return os.waitstatus_to_exitcode(status)


def main():
    build, src = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    netns_lab.private_mounts()
    work = tempfile.mkdtemp(prefix="bolter-authority-")
    launch_log = os.path.join(work, "terminal1.log")
    LOGS.append(launch_log)
    params = yaml.safe_load(open(os.path.join(src, "deploy/params/joints.yaml")))
    drill, home = params["poses"]["drill"], params["poses"]["home"]
    env = user_env(build)

    t1 = subprocess.Popen(
        [os.path.join(build, "bin", "bolter-launch"),
         os.path.join(src, "deploy/deployments/local-realtime.yaml"), "--netns", NETNS,
         "--run-dir", os.path.join(work, "run"), "--runs-dir", os.path.join(work, "runs")],
        stdout=open(launch_log, "w"), stderr=subprocess.STDOUT, env=env,
        start_new_session=True, cwd=work)
    RUNNING.append(t1)
    deadline = time.monotonic() + 60
    while "live system: running until Ctrl-C" not in open(launch_log).read():
        if t1.poll() is not None or time.monotonic() > deadline:
            fail("terminal 1's system never became live")
        time.sleep(0.1)

    attach = [os.path.join(build, "bin", "bolter-launch"), "attach", NETNS, "--",
              "bolter-console"]
    a = Console(attach + ["--source", "console-a"], os.path.join(work, "console-a.log"), env)
    b = Console(attach + ["--source", "console-b"], os.path.join(work, "console-b.log"), env)
    for con in (a, b):
        if not con.read_until(re.escape(PROMPT), 30):
            fail(f"{con.log.name}: no prompt")
        con.type("wait-services plant_emulator planner shaper joint_controller.1 timeout 20")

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
    for con in (a, b):
        rc = con.close()
        if rc != 0:
            fail(f"{con.log.name}: the console exited {rc}")

    os.killpg(t1.pid, signal.SIGINT)
    try:
        rc = t1.wait(timeout=30)
    except subprocess.TimeoutExpired:
        fail("terminal 1 did not stop within 30 s of Ctrl-C")
    RUNNING.remove(t1)
    if rc != 130:
        fail(f"terminal 1 exited {rc} after Ctrl-C (want 130)")
    with open(os.path.join(work, "run", "plant.csv")) as f:
        rows = [{k: float(v) for k, v in r.items()} for r in csv.DictReader(f)]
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
