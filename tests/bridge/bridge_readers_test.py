#!/usr/bin/env python3
"""bolter-bridge has a DDS reader on a topic only while a client subscribes to its channel,
seen from the other side of DDS: bolter-bridge-probe (its own process, the other vendor) writes
bolter/plant_status and reports how many readers its writer is matched with.

  - once the probe has heard the bridge's heartbeat (so the bridge's participant and endpoints
    are discovered) and 2 s more, its writer has matched no reader: the bridge advertises the
    channel without reading it;
  - a client (tests/js/bridge_steps.mjs) subscribes to bolter/plant_status: the writer matches
    one reader and the client receives a sample;
  - the client unsubscribes: the writer's matched count goes back to 0;
  - it subscribes again (1, and a sample), then disconnects without unsubscribing (0);
  - latched: the probe wrote bolter/authority_state (transient-local) once, at its start. A
    client that subscribes receives it (the bridge's new reader gets it from DDS); a second
    client that subscribes while the first still does receives it too, although the reader
    already exists and nothing new is written: only the bridge's copy of the latest sample
    (ServerChannel::latched) can give it.

A Fast DDS 2.9 writer never sees a Cyclone reader go (it mishandles Cyclone's key-only dispose
messages, common/transport/README.md): with a Cyclone bridge and a Fast writer the deletions
are not observable from the writer and only the creations are checked.

  bridge_readers_test.py BRIDGE_VENDOR PROBE_VENDOR PROBE BUILD_DIR SOURCE_DIR
"""
import queue
import re
import subprocess
import sys
import threading
import time
from pathlib import Path

from verdict import Verdict  # tests/bridge

bridge_vendor, probe_vendor = sys.argv[1], sys.argv[2]
probe_program, build, source = Path(sys.argv[3]), Path(sys.argv[4]), Path(sys.argv[5])
TOPIC = "bolter/plant_status"


VERDICT = Verdict(f"bridge readers ({bridge_vendor} bridge, {probe_vendor} writer)")
check = VERDICT.check


class Lines:
    """A process's stdout lines, read on a thread; expect() waits for a matching one."""

    def __init__(self, name, args, stdin=False):
        self.name, self.all, self.q = name, [], queue.Queue()
        self.proc = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                     stdin=subprocess.PIPE if stdin else None, text=True)
        threading.Thread(target=self._pump, daemon=True).start()

    def _pump(self):
        for line in self.proc.stdout:
            self.all.append(line)
            self.q.put(line.rstrip("\n"))

    def expect(self, pattern, timeout):
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            try:
                line = self.q.get(timeout=max(0.01, end - time.monotonic()))
            except queue.Empty:
                break
            if m := re.search(pattern, line):
                return m
        check(False, f"{self.name}: no line matching '{pattern}' within {timeout} s; its output:\n"
              + "".join(self.all)[-3000:])
        return None

    def send(self, line):
        self.proc.stdin.write(line + "\n")
        self.proc.stdin.flush()


def finish(*procs):
    for p in procs:
        if p.proc.poll() is None:
            p.proc.terminate()
            try:
                p.proc.wait(timeout=20)
            except subprocess.TimeoutExpired:
                p.proc.kill()
                check(False, f"{p.name} did not stop on SIGTERM")
    VERDICT.finish()


probe = Lines("probe", [probe_program, "--dds-vendor", probe_vendor])
bridge = Lines("bridge", [build / "bin/bolter-bridge", "--dds-vendor", bridge_vendor,
                          "--listen", "127.0.0.1:0"])
ready = bridge.expect(r"READY bridge listen=127\.0\.0\.1:(\d+)", 30)
if not ready or not probe.expect(r"^matched 0$", 30):
    finish(probe, bridge)
# The bridge beats bolter/heartbeat every second: once the probe hears it, the bridge's
# participant has been discovered, and with it every endpoint the bridge has (Cyclone takes up
# to ~1 s more to accept a Fast DDS peer's endpoints, hence 2 s of slack). A reader on
# bolter/plant_status would match the probe's writer (both the catalogue's QoS) in that time.
if not probe.expect(r"^heard bridge$", 30):
    finish(probe, bridge)
time.sleep(2.0)
probe_lines = "".join(probe.all)
check("matched 1" not in probe_lines,
      f"the writer matched a reader before any client subscribed:\n{probe_lines}")

client = Lines("client", ["node", source / "tests/js/bridge_steps.mjs",
                          f"ws://127.0.0.1:{ready.group(1)}"], stdin=True)
sees_deletion = not (bridge_vendor == "cyclone" and probe_vendor == "fast")
if client.expect(r"^advertised \d+$", 20):
    for step in ("first subscription", "second subscription"):
        client.send(f"subscribe {TOPIC}")
        if step == "first subscription" or sees_deletion:
            check(probe.expect(r"^matched 1$", 10), f"{step}: the bridge's reader never matched")
        check(client.expect(rf"^message {TOPIC}$", 10), f"{step}: no sample reached the client")
        client.send(f"unsubscribe {TOPIC}" if step == "first subscription" else "close")
        check(client.expect(r"^done ", 10), f"{step}: the client did not end it")
        if sees_deletion:
            check(probe.expect(r"^matched 0$", 10), f"{step} ended: the bridge's reader stayed")

url = f"ws://127.0.0.1:{ready.group(1)}"
first = Lines("first client", ["node", source / "tests/js/bridge_steps.mjs", url], stdin=True)
late = None
if first.expect(r"^advertised \d+$", 20):
    first.send("subscribe bolter/authority_state")
    if check(first.expect(r"^message bolter/authority_state$", 10),
             "the first client never received the authority state the probe wrote"):
        late = Lines("late client", ["node", source / "tests/js/bridge_steps.mjs", url], stdin=True)
        if late.expect(r"^advertised \d+$", 20):
            late.send("subscribe bolter/authority_state")
            check(late.expect(r"^message bolter/authority_state$", 10),
                  "the late client never received the authority state (its reader existed)")
finish(*[p for p in (client, first, late) if p], probe, bridge)
