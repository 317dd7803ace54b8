#!/usr/bin/env python3
"""bolter-bag check and play on MCAP recordings, with real processes over DDS:

- one lockstep run recorded into a bag and straight into MCAP at once (deployments/
  record-both.yaml); `check` replays the MCAP recording (its recorded deployment and parameter
  files are its bolter.file.* metadata records) and must find it EQUAL;
- the same MCAP with one joint_state sample's position moved by 1 mm (edited here with struct
  and zlib, CRCs recomputed) must diverge (exit 1) at that sample's joint and tick;
- `play` of the golden recording's MCAP export and of the bag itself, each into a recorder
  on the same machine: both must deliver the golden bag's samples (the data bytes per topic,
  as Python's sqlite3 reads them from the bag).

  mcap_replay_test.py BOLTER_BAG BOLTER_LAUNCH BOLTER_RECORDER SOURCE_DIR WORK_DIR
"""
import shutil
import signal
import struct
import subprocess
import sys
import time
from pathlib import Path

from mcap_bytes import fix_crcs, messages
from mcap_common import Bag, Checks, run

bag_tool, launch, recorder, source, work = sys.argv[1:4] + [Path(sys.argv[4]), Path(sys.argv[5])]
shutil.rmtree(work, ignore_errors=True)
work.mkdir(parents=True)
check = Checks()
TOPICS = ["bolter/goal", "bolter/goal_status", "bolter/joint_state", "bolter/valve_command"]

# ------------------------------------------------------------------ check
r = run(launch, source / "tests/mcap/deployments/record-both.yaml",
        "--scenario", source / "tests/recorder/scenarios/golden.txt", "--run-dir", work / "run",
        "--quiet", cwd=source)
if not check(r.returncode == 0, f"the run failed ({r.returncode}): {r.stdout[-2000:]} {r.stderr[-2000:]}"):
    check.exit("mcap replay")
mcap = work / "run" / "run.mcap"
r = run(bag_tool, "--no-progress", "check", mcap, "--work-dir", work / "check-equal")
check(r.returncode == 0 and "EQUAL" in r.stdout,
      f"check of the recorder's MCAP: exit {r.returncode}\n{r.stdout[-3000:]}\n{r.stderr[-3000:]}")

plain = work / "plain.mcap"  # uncompressed, so that a sample can be edited in place
r = run(bag_tool, "--no-progress", "export", mcap, "--format", "mcap", "--compression", "none",
        "--out", plain)
check(r.returncode == 0, f"export of the MCAP: {r.stderr}")
data = bytearray(plain.read_bytes())
states = [m for m in messages(data) if m[0] == "bolter/joint_state"]
check(len(states) > 300, f"too few joint states: {len(states)}")
_topic, at, length, _chunk = states[len(states) // 2]
# JointState in XCDR1 (idl/bolter.idl): 4-byte encapsulation (00 01: little endian), then
# joint u8 at 0, header {seq u64 at 8, stamp_ns i64 at 16, tick u64 at 24}, position f64 at 32.
check(data[at:at + 2] == b"\x00\x01" and length >= 4 + 40, "a little-endian XCDR1 joint state")
joint, tick = data[at + 4], struct.unpack_from("<Q", data, at + 4 + 24)[0]
position = struct.unpack_from("<d", data, at + 4 + 32)[0]
struct.pack_into("<d", data, at + 4 + 32, position + 1e-3)
fix_crcs(data)
altered = work / "altered.mcap"
altered.write_bytes(data)
r = run(bag_tool, "--no-progress", "check", altered, "--work-dir", work / "check-altered")
check(r.returncode == 1, f"check of the altered MCAP: exit {r.returncode}, not 1\n{r.stdout[-3000:]}")
check(f"FIRST DIVERGENCE: bolter/joint_state" in r.stdout and
      f"tick {tick} field position" in r.stdout and f"[{joint}]" in r.stdout,
      f"the divergence is not joint {joint}'s position at tick {tick}:\n{r.stdout[-3000:]}")

# ------------------------------------------------------------------ play
golden = source / "tests/recorder/golden/cyclone.bag"
golden_mcap = work / "golden.mcap"
r = run(bag_tool, "--no-progress", "export", golden, "--format", "mcap", "--out", golden_mcap)
check(r.returncode == 0, f"export of the golden bag: {r.stderr}")
gold = Bag(golden)


def per_topic(b):
    out = {}
    for topic, _guid, _src, _rcv, _seq, payload in b.samples:
        if topic in TOPICS:
            out.setdefault(topic, []).append(payload)
    return {k: sorted(v) for k, v in out.items()}


def played(recording, name):
    """The samples a recorder on this machine records while bolter-bag plays `recording`."""
    out = work / f"{name}.bag"
    log = open(work / f"{name}-recorder.log", "w")
    rec = subprocess.Popen([recorder, "--out", str(out), "--dds-vendor", "cyclone", "--topics",
                            ",".join(TOPICS), "--reliable-control", "--expect",
                            "bolter/joint_state=1", "--expect", "bolter/valve_command=1"],
                           stdout=log, stderr=subprocess.STDOUT, text=True)
    time.sleep(1.0)  # the recorder's reader exists before the player looks for it
    p = run(bag_tool, "--no-progress", "play", recording, "--reliable", "--dds-vendor", "cyclone",
            "--wait-ms", "2500")
    check(p.returncode == 0, f"play {recording.name}: {p.stdout[-2000:]} {p.stderr[-2000:]}")
    rec.send_signal(signal.SIGTERM)
    check(rec.wait(timeout=30) == 0, f"the recorder of {name} failed: {(work / f'{name}-recorder.log').read_text()[-2000:]}")
    return per_topic(Bag(out))


want = per_topic(gold)
check(sum(len(v) for v in want.values()) > 1000, "too short a golden recording")
from_mcap = played(golden_mcap, "played-mcap")
from_bag = played(golden, "played-bag")
for topic in TOPICS:
    check(from_mcap.get(topic) == want.get(topic),
          f"play of the MCAP: {topic}: {len(from_mcap.get(topic, []))} samples, the bag holds "
          f"{len(want.get(topic, []))} (or other bytes)")
check(from_mcap == from_bag, "play of the MCAP and of the bag delivered different samples")
print(f"check EQUAL, the edit at joint {joint} tick {tick} found; play: "
      f"{sum(len(v) for v in from_mcap.values())} samples")
check.exit("mcap replay")
