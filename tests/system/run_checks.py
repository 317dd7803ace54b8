"""What the system test scripts share: checks that report every broken expectation (not just the
first), a bolter-launch run from the source tree, and bolter-bag check's verdict on a recording.
"""
import os
import subprocess
import sys
import time


class Checks:
    def __init__(self, name):
        self.name = name
        self.failures = []

    def check(self, cond, what):
        print(("ok   " if cond else "FAIL ") + what)
        if not cond:
            self.failures.append(what)
        return cond

    def finish(self):
        """Exits: 1 when a check failed, else 0."""
        if self.failures:
            print(f"{self.name}: {len(self.failures)} check(s) failed")
            sys.exit(1)
        print(f"{self.name}: all checks passed")
        sys.exit(0)


def launch(build, source, args, what, tail=6000, timeout=1800):
    """bolter-launch ARGS from the source tree; prints the output's tail and the wall time."""
    t0 = time.monotonic()
    run = subprocess.run([os.path.join(build, "tools/launcher/bolter-launch"), *args], cwd=source,
                         capture_output=True, text=True, timeout=timeout)
    print((run.stdout + run.stderr)[-tail:])
    print(f"{what}: {time.monotonic() - t0:.1f} s wall")
    return run


def replay_check(checks, build, source, bag, *args):
    """bolter-bag check BAG ARGS: EQUAL, exit 0; prints its output's tail and the wall time."""
    t0 = time.monotonic()
    run = subprocess.run([os.path.join(build, "tools/bag/bolter-bag"), "--no-progress", "check",
                          bag, *args], cwd=source, capture_output=True, text=True, timeout=1800)
    print(run.stdout[-3000:] + run.stderr[-3000:])
    print(f"replay check: {time.monotonic() - t0:.1f} s wall")
    checks.check(run.returncode == 0 and "EQUAL" in run.stdout,
                 f"bolter-bag check: EQUAL (exit {run.returncode})")
    return run
