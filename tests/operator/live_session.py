"""What the live-system operator tests share: terminal 1 running the real-time system in a named
network namespace, consoles joined to it on ptys and typed at like people, and a fail() that
stops them all and shows the last lines of every log."""
import atexit
import csv
import os
import pty
import re
import select
import signal
import subprocess
import sys
import time

from user_shell import interrupt, user_env

PROMPT = "bolter> "
# JointState/plant.csv flags (idl/bolter.idl JointFlags): bit 2 valve held, bit 6 e-stop.
VALVE_HELD, EMERGENCY_STOP = 4, 64


class LiveSession:
    def __init__(self, name, build, netns):
        self.name, self.build, self.netns = name, build, netns
        self.env = user_env(build)
        self.running = []  # terminal 1 (a Popen) and the consoles (pids)
        self.logs = []
        self.terminal1 = None
        self.launch_log = None
        # Whatever ends the test (a failed check, an exception in the script), nothing of the
        # run outlives it.
        atexit.register(self.stop_all)

    def stop_all(self):
        for proc in self.running:
            try:
                if isinstance(proc, subprocess.Popen):
                    interrupt(proc)
                else:
                    os.kill(proc, signal.SIGKILL)
                    os.waitpid(proc, 0)
            except (ProcessLookupError, ChildProcessError):
                pass
        self.running = []

    def fail(self, msg):
        self.stop_all()
        for path in self.logs:
            try:
                with open(path) as f:
                    sys.stderr.write(f"--- {path} (last lines)\n" + "".join(f.readlines()[-30:]))
            except OSError:
                pass
        sys.exit(f"{self.name}: FAIL: {msg}")

    def start_system(self, src, work, timeout=60):
        """Terminal 1: `bolter-launch deploy/deployments/local-realtime.yaml --netns NETNS` in
        its own session and process group, as a terminal gives it. --run-dir keeps the plant's
        recording (work/run/plant.csv), --runs-dir keeps the bag out of the source tree."""
        self.launch_log = os.path.join(work, "terminal1.log")
        self.logs.append(self.launch_log)
        self.terminal1 = subprocess.Popen(
            [os.path.join(self.build, "bin", "bolter-launch"),
             os.path.join(src, "deploy/deployments/local-realtime.yaml"), "--netns", self.netns,
             "--run-dir", os.path.join(work, "run"), "--runs-dir", os.path.join(work, "runs")],
            stdout=open(self.launch_log, "w"), stderr=subprocess.STDOUT, env=self.env,
            start_new_session=True, cwd=work)
        self.running.append(self.terminal1)
        deadline = time.monotonic() + timeout
        while "live system: running until Ctrl-C" not in self.launch_text():
            if self.terminal1.poll() is not None or time.monotonic() > deadline:
                self.fail("terminal 1's system never became live")
            time.sleep(0.1)

    def launch_text(self):
        with open(self.launch_log) as f:
            return f.read()

    def console(self, args, log):
        """`bolter-launch attach NETNS -- bolter-console ARGS` on a pty, at its first prompt,
        with the services it commands up."""
        con = Console(self, [os.path.join(self.build, "bin", "bolter-launch"), "attach",
                             self.netns, "--", "bolter-console", *args], log)
        if not con.read_until(re.escape(PROMPT), 30):
            self.fail(f"{log}: no prompt")
        con.type("wait-services plant_emulator planner shaper joint_controller.1 timeout 20")
        return con

    def ctrl_c(self, timeout=30):
        """Ctrl-C in terminal 1; its exit code."""
        os.killpg(self.terminal1.pid, signal.SIGINT)
        try:
            rc = self.terminal1.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            self.fail(f"terminal 1 did not stop within {timeout} s of Ctrl-C")
        self.running.remove(self.terminal1)
        return rc


class Console:
    """bolter-console on a pty, typed at like a person."""

    def __init__(self, session, argv, log):
        self.session = session
        self.log = open(log, "w")
        session.logs.append(log)
        self.out = ""
        self.pid, self.fd = pty.fork()
        if self.pid == 0:
            os.execvpe(argv[0], argv, session.env)
        session.running.append(self.pid)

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
            self.session.fail(f"{self.log.name}: no prompt after '{line}'")
        return self.out[start:]

    def expect(self, line, pattern, timeout=30.0):
        """Types a command; fails unless what it printed matches `pattern`."""
        out = self.type(line, timeout)
        if not re.search(pattern, out):
            self.session.fail(f"{self.log.name}: '{line}' printed {out!r}, expected /{pattern}/")
        return out

    def close(self):
        """`quit`; the console's exit code (a failure unless 0)."""
        os.write(self.fd, b"quit\n")
        _, status = os.waitpid(self.pid, 0)
        self.session.running.remove(self.pid)
        rc = os.waitstatus_to_exitcode(status)
        if rc != 0:
            self.session.fail(f"{self.log.name}: the console exited {rc}")


def read_plant(path):
    """The plant emulator's recording: one dict of floats per tick."""
    with open(path) as f:
        return [{k: float(v) for k, v in r.items()} for r in csv.DictReader(f)]
