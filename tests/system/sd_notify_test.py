#!/usr/bin/env python3
"""sd_notify_test.py PLANNER SHAPER RECORDER PARAMS

Three real services, each given its own notification socket and watchdog interval as systemd
gives a Type=notify unit with WatchdogSec=4 (NOTIFY_SOCKET, WATCHDOG_USEC): the planner and the
recorder (their own READY code) and the shaper (the services' shared wait_until_ready). Each must
send READY=1 once it printed READY (matched with its peers), then keep sending WATCHDOG=1, no
more often than a quarter of the interval, and stop cleanly on SIGTERM. Runs inside
bolter-isolated (ctest)."""
import os
import selectors
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time

planner, shaper, recorder, params = sys.argv[1:5]
WATCHDOG_S = 4.0
OBSERVE_S = 4.5  # after READY=1: at least two kicks at one per second


def fail(msg):
    print("FAIL:", msg, file=sys.stderr)
    sys.exit(1)


work = tempfile.mkdtemp(prefix="bolter-sd-notify-")
commands = {
    "planner": [planner, "--params", params, "--self-clock", "--initial-pose", "home"],
    "shaper": [shaper, "--params", params, "--topics", "keyed", "--expect-readers", "0"],
    "recorder": [recorder, "--out", os.path.join(work, "r.bag")],
}
sel = selectors.DefaultSelector()
procs, events = {}, {name: [] for name in commands}
for name, cmd in commands.items():
    path = os.path.join(work, name + ".sock")
    s = socket.socket(socket.AF_UNIX, socket.SOCK_DGRAM)
    s.bind(path)
    s.setblocking(False)
    sel.register(s, selectors.EVENT_READ, name)
    env = dict(os.environ, NOTIFY_SOCKET=path, WATCHDOG_USEC=str(int(WATCHDOG_S * 1e6)))
    env.pop("WATCHDOG_PID", None)
    procs[name] = subprocess.Popen(cmd, env=env, stdout=open(os.path.join(work, name + ".out"), "w"),
                                   stderr=subprocess.STDOUT)

t_start = time.monotonic()
try:
    deadline = t_start + 40
    while time.monotonic() < deadline:
        for key, _ in sel.select(timeout=0.2):
            while True:
                try:
                    data = key.fileobj.recv(256)
                except BlockingIOError:
                    break
                events[key.data].append((time.monotonic(), data.decode()))
        ready = {n: next((t for t, m in e if m == "READY=1"), None) for n, e in events.items()}
        if all(t is not None and time.monotonic() - t > OBSERVE_S for t in ready.values()):
            break
        for n, p in procs.items():
            if p.poll() is not None:
                fail(f"{n} exited early ({p.returncode}): {open(os.path.join(work, n + '.out')).read()}")
    for n, e in events.items():
        out = open(os.path.join(work, n + ".out")).read()
        msgs = [m for _, m in e]
        if "READY=1" not in msgs:
            fail(f"{n} sent no READY=1 (got {msgs}); output:\n{out}")
        if "READY" not in out:
            fail(f"{n} sent READY=1 without printing READY:\n{out}")
        if msgs.count("READY=1") != 1:
            fail(f"{n} sent READY=1 {msgs.count('READY=1')} times")
        t_ready = next(t for t, m in e if m == "READY=1")
        kicks = [t for t, m in e if m == "WATCHDOG=1"]
        after = [t for t in kicks if t > t_ready]
        if len(after) < 2:
            fail(f"{n}: {len(after)} WATCHDOG=1 in the {OBSERVE_S} s after READY=1 (all: {msgs})")
        gaps = [b - a for a, b in zip(kicks, kicks[1:])]
        # Rate-limited to one per WATCHDOG_S / 4 = 1 s, not one per loop pass (1 ms to 1 s):
        # counted over the whole span, which the receive-time jitter of this script barely moves.
        span = kicks[-1] - kicks[0]
        if len(kicks) > span / (WATCHDOG_S / 4) + 2:
            fail(f"{n}: {len(kicks)} WATCHDOG=1 in {span:.2f} s, more than one per {WATCHDOG_S / 4} s")
        # At most the kick interval plus one loop period (the shaper's is 1 s): 2 s, well before
        # systemd's kill at WATCHDOG_S; the bound leaves room for a loaded machine.
        if max(gaps) > 0.75 * WATCHDOG_S:
            fail(f"{n}: {max(gaps):.3f} s without WATCHDOG=1 (systemd kills at {WATCHDOG_S} s)")
        print(f"ok: {n}: READY=1 after {t_ready - t_start:.2f} s, then {len(after)} WATCHDOG=1 "
              f"({min(gaps):.2f}..{max(gaps):.2f} s apart)")
finally:
    for p in procs.values():
        if p.poll() is None:
            p.send_signal(signal.SIGTERM)
    for n, p in procs.items():
        try:
            rc = p.wait(timeout=15)
        except subprocess.TimeoutExpired:
            p.kill()
            fail(f"{n} did not stop on SIGTERM")
        if rc != 0:
            fail(f"{n} exited {rc} after SIGTERM")
shutil.rmtree(work, ignore_errors=True)  # kept when a check failed: the services' output is there
print("PASS")
