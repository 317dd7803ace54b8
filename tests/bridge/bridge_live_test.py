#!/usr/bin/env python3
"""The shipped deploy/deployments/local-bridge.yaml in real time (plant, controllers, shaper,
planner, recorder and bolter-bridge) with npm's Foxglove WebSocket client connected to the
bridge (tests/js/bridge_live.mjs):

  - every bolter/joint_state sample the client decoded (Foxglove's OMG IDL deserializer, from the
    schema the bridge advertised) equals, field by field, the plant's sample of the same
    (joint, tick) in the recorder's bag, decoded here from the bag's bytes with struct after the
    IDL's XCDR1 layout (not bolter's code, not Foxglove's);
  - each joint's samples reach the client at most 50 times a second (consecutive receive time
    stamps of one joint at least 1/50 s apart: the per-instance rate limit) and every joint
    reaches it;
  - a GOAL_NAMED_POSE published by the client (clientPublish on bolter/goal) is ACCEPTED by the
    planner: bolter/goal_status for its goal id, heard through the bridge and in the bag.

With DEPLOYMENT and ARM (deploy/deployments/two-booms-bridge.yaml, a bridge with --arms), the
same for that boom's copies of the topics (bolter/ARM/joint_state, bolter/ARM/goal, ...), and
the bridge advertises every boom's copy of every per-arm topic and the machine's topics once.
With SHOT_DIR too, the web HMI of that boom in Chromium (tests/js/hmi_boom.mjs, ?arm=ARM): its
boom buttons name both booms with ARM the page's; it takes command of ARM and its "drill"
completes; 2000 ticks later every joint position it shows is the bag's bolter/ARM/joint_state
sample of that (joint, tick), within 2 mm of joints.yaml's drill pose, and not the other boom's
(at home); the bit it shows is the bag's bolter/ARM/tool_state of its tick, on the boom's side
of the machine (y > 0 for the left boom: its swing pivot is at y = +1.0 m, the feed straight
ahead in the drill pose). Screenshot SHOT_DIR/hmi-ARM.png.

  bridge_live_test.py BOLTER_LAUNCH SOURCE_DIR WORK_DIR [DEPLOYMENT ARM [SHOT_DIR]]
"""
import json
import shutil
import signal
import sqlite3
import struct
import subprocess
import sys
import threading
import time
from pathlib import Path

import yaml

from node_run import run_node  # tests/bridge
from verdict import Verdict  # tests/bridge

launch, source, work = sys.argv[1], Path(sys.argv[2]), Path(sys.argv[3])
DEPLOYMENT, ARM = (sys.argv[4], sys.argv[5]) if len(sys.argv) > 5 else (
    "deploy/deployments/local-bridge.yaml", "")
ARMS = ("right", "left") if ARM else ()  # two-booms-bridge.yaml's arms
SHOTS = Path(sys.argv[6]) if len(sys.argv) > 6 else None
POSE_TOL = 2e-3  # m, 2 s after the drill pose's goal completed (hmi_browser_test.py derives it)
PREFIX = f"bolter/{ARM}/" if ARM else "bolter/"  # the boom's copies of the per-arm topics
shutil.rmtree(work, ignore_errors=True)
work.mkdir(parents=True)
SAMPLES = 300
GOAL_ID = 7_000_001
RATE_HZ = 50.0  # the bridge's default --rate-hz


VERDICT = Verdict("bridge_live")
check, finish = VERDICT.check, VERDICT.finish


js = source / "tests/js"
if not (js / "node_modules/@foxglove/ws-protocol").is_dir():
    sys.exit(f"{js}/node_modules is missing: tools/setup-deps.sh runs npm ci there")

system = subprocess.Popen(
    [launch, source / DEPLOYMENT, "--duration", "60" if SHOTS else "25", "--runs-dir",
     work / "runs", "--run-dir", work / "run", "--quiet"], cwd=source, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
lines, ready = [], threading.Event()


def pump():
    for line in system.stdout:
        lines.append(line)
        if line.startswith("READY bridge") or " READY bridge" in line:
            ready.set()


threading.Thread(target=pump, daemon=True).start()
# The bridge prints READY as soon as it listens; the system is running when every process has.
deadline = time.monotonic() + 60
while not ready.is_set() and time.monotonic() < deadline and system.poll() is None:
    time.sleep(0.1)
if not check(ready.is_set(), f"no READY from the bridge: {''.join(lines)[-3000:]}"):
    system.kill()
    finish()
time.sleep(2)  # the plant's first ticks

client = subprocess.run(["node", js / "bridge_live.mjs", "ws://127.0.0.1:8765", str(SAMPLES),
                         str(GOAL_ID)] + ([ARM] if ARM else []), capture_output=True, text=True,
                        timeout=60)
out = json.loads(client.stdout) if client.stdout.strip() else {}
check(client.returncode == 0, f"the client failed ({client.returncode}): {client.stderr[-2000:]}")
hmi = {}
if SHOTS:
    t0 = time.monotonic()
    rc_page, stdout, stderr = run_node([js / "hmi_boom.mjs", "http://127.0.0.1:8765", ARM, SHOTS],
                                       timeout=150)
    check(rc_page == 0, f"the HMI page failed ({rc_page}): {stderr[-2000:]}")
    hmi = json.loads(stdout) if rc_page == 0 and stdout.strip() else {}
    print(f"the HMI page took {time.monotonic() - t0:.1f} s")
    # Seen what it needed: the run ends now, as on Ctrl-C (exit 130, everything stopped, the
    # recording closed), not at the end of its duration.
    system.send_signal(signal.SIGINT)
try:
    rc = system.wait(timeout=180)
except subprocess.TimeoutExpired:  # the output below says which process did not stop
    system.kill()
    rc = "still running after 180 s"

check(rc == (130 if SHOTS else 0), f"the system run failed ({rc}): {''.join(lines)[-3000:]}")
if VERDICT.failures:
    finish()

# What the bridge offers: every catalogue topic as a CDR channel with its OMG IDL schema, and
# client publish.
check("clientPublish" in out["serverInfo"]["capabilities"], f"serverInfo {out['serverInfo']}")
topics = [c["topic"] for c in out["channels"]]
check(len(set(topics)) == len(topics), f"a topic advertised twice: {sorted(topics)}")
per_arm = ("joint_state", "goal", "goal_status", "valve_command", "tool_state")
for prefix in [f"bolter/{a}/" for a in ARMS] or ["bolter/"]:
    check({prefix + t for t in per_arm} <= set(topics), f"{prefix}*: advertised {sorted(topics)}")
check({"bolter/heartbeat", "bolter/emergency_stop"} <= set(topics), f"advertised {sorted(topics)}")
if ARMS:  # the per-arm topics only under their arms' names
    check(not {"bolter/" + t for t in per_arm} & set(topics), f"plain per-arm names: {topics}")
check(all(c["encoding"] == "cdr" and c["schemaEncoding"] == "omgidl" for c in out["channels"]),
      "a channel is not cdr/omgidl")

# The plant's joint states in the bag. XCDR1 little endian, after the 4-byte encapsulation:
# uint8 joint @0, pad to 8; SampleHeader {uint64 seq, int64 stamp_ns, uint64 tick} @8..32;
# 5 doubles position, velocity, pressure_a, pressure_b, spool_position @32..72; uint32
# status_flags @72 (idl/bolter.idl, struct JointState).
db = sqlite3.connect(f"file:{work / 'runs/latest/run.bag'}?mode=ro", uri=True)
bag = {}
for (data,) in db.execute("SELECT data FROM samples JOIN topics ON topics.id = samples.topic_id "
                          "WHERE topics.name = ?", (PREFIX + "joint_state",)):
    data = bytes(data)
    assert data[:2] == b"\x00\x01", "little-endian XCDR1"
    joint, = struct.unpack_from("<B", data, 4)
    seq, stamp, tick = struct.unpack_from("<QqQ", data, 4 + 8)
    pos, vel, pa, pb, spool = struct.unpack_from("<5d", data, 4 + 32)
    flags, = struct.unpack_from("<I", data, 4 + 72)
    bag[(joint, tick)] = {"joint": joint, "header": {"seq": seq, "stamp_ns": stamp, "tick": tick},
                          "position": pos, "velocity": vel, "pressure_a": pa, "pressure_b": pb,
                          "spool_position": spool, "status_flags": flags}
check(len(bag) > 6 * 10000, f"too few joint states in the bag: {len(bag)}")

decoded = out["jointStates"]
check(len(decoded) == SAMPLES, f"{len(decoded)} joint states decoded, {SAMPLES} wanted")
mismatches = 0
for m in decoded:
    # JSON carries the 64-bit integers as strings (bigint), the doubles as shortest round-trip
    # decimals: the same doubles.
    got = {"joint": m["joint"], "header": {k: int(v) for k, v in m["header"].items()},
           "position": m["position"], "velocity": m["velocity"], "pressure_a": m["pressure_a"],
           "pressure_b": m["pressure_b"], "spool_position": m["spool_position"],
           "status_flags": m["status_flags"]}
    want = bag.get((got["joint"], got["header"]["tick"]))
    if want != got:
        mismatches += 1
        if mismatches <= 3:
            print(f"  bridge {got}\n  bag    {want}")
check(mismatches == 0, f"{mismatches} of {len(decoded)} decoded joint states differ from the bag")

# Rate: the limit admits each instance's samples at RATE_HZ in the long run with half a period
# of tolerance for a late one (common/foxglove session.hpp, the generic cell rate algorithm), so
# any n + 1 receive stamps of one joint span at least n T - T/2 (T = 1/RATE_HZ). Every joint
# present.
by_joint = {}
for m, t in zip(decoded, out["receiveNs"]):
    by_joint.setdefault(m["joint"], []).append(int(t))
check(sorted(by_joint) == [1, 2, 3, 4, 5, 6], f"joints heard: {sorted(by_joint)}")
T = 1e9 / RATE_HZ
worst = min(((ts[j] - ts[i]) - ((j - i) * T - T / 2), j - i)
            for ts in by_joint.values() for i in range(len(ts)) for j in range(i + 1, len(ts)))
check(worst[0] >= 0, f"{worst[1] + 1} samples of one joint {worst[1] * T - T / 2 + worst[0]:.0f} "
      f"ns apart, less than {worst[1]} x 1/{RATE_HZ} s - half a period")
# From the joint states' view topic (bolter/joint_state/view): the plant writes there the ticks
# that are multiples of 1 / (view_rate_hz x sample time), 20 at the shipped 50 Hz and 1 kHz, and
# the bridge reads it because its limit (RATE_HZ) is not above the views' rate.
profile = yaml.safe_load((source / "deploy/profiles/default.yaml").read_text())
sample_time = yaml.safe_load((source / "deploy/params/joints.yaml").read_text())["defaults"][
    "sample_time_s"]
period = round(1 / (profile["view_rate_hz"] * sample_time))
off_view = [m["header"]["tick"] for m in decoded if int(m["header"]["tick"]) % period]
check(RATE_HZ <= profile["view_rate_hz"] and not off_view,
      f"joint states of ticks that are not multiples of {period}: {off_view[:5]}")

# The goal: ACCEPTED through the bridge, and the planner's status in the bag says the same.
statuses = [s for s in out["goalStatuses"] if int(s["goal_id"]) == GOAL_ID]
check(statuses and statuses[0]["state"] == 0,  # GOAL_ACCEPTED: first member of enum GoalState
      f"goal {GOAL_ID}: statuses {statuses}")
bag_states = []
for (data,) in db.execute("SELECT data FROM samples JOIN topics ON topics.id = samples.topic_id "
                          "WHERE topics.name = ?", (PREFIX + "goal_status",)):
    data = bytes(data)
    # SampleHeader @0..24, uint64 goal_id @24, enum (uint32) state @32.
    goal_id, state = struct.unpack_from("<QI", data, 4 + 24)
    if goal_id == GOAL_ID:
        bag_states.append(state)
check(bag_states[:1] == [0], f"goal {GOAL_ID} in the bag: states {bag_states}")
gaps = [b - a for ts in by_joint.values() for a, b in zip(ts, ts[1:])]
print(f"{len(decoded)} joint states equal to the bag's, joints {sorted(by_joint)}, ticks multiples "
      f"of {period}, median gap {sorted(gaps)[len(gaps) // 2] / 1e6:.1f} ms; goal statuses "
      f"{[s['state'] for s in statuses]}")

if SHOTS and hmi:
    other = next(a for a in ARMS if a != ARM)
    check(hmi["arm"] == ARM and hmi["booms"] == list(ARMS) and hmi["active"] == [ARM],
          f"boom buttons {hmi['booms']}, active {hmi['active']}, page's arm {hmi['arm']}")
    check(hmi["authority"] == f"hmi-{ARM}", f"{ARM}'s holder {hmi['authority']}")
    check(hmi["goal"]["state"] == "completed", f"the HMI's drill: {hmi['goal']}")

    def states(topic):
        out = {}
        for (data,) in db.execute("SELECT data FROM samples JOIN topics ON topics.id = "
                                  "samples.topic_id WHERE topics.name = ?", (topic,)):
            data = bytes(data)
            joint, = struct.unpack_from("<B", data, 4)
            tick, = struct.unpack_from("<Q", data, 4 + 24)
            pos, = struct.unpack_from("<d", data, 4 + 32)
            out[(joint, tick)] = pos
        return out
    own, others = states(PREFIX + "joint_state"), states(f"bolter/{other}/joint_state")
    with open(source / "deploy/params/joints.yaml") as f:
        drill = yaml.safe_load(f)["poses"]["drill"]
    differs = 0
    for j in range(1, 7):
        shown = hmi["panels"][str(j)]["position"]
        key = (j, int(shown["tick"]))
        check(own.get(key) == float(shown["value"]),
              f"joint {j} at tick {key[1]}: HMI {shown['value']}, bag {own.get(key)}")
        check(abs(float(shown["value"]) - drill[j - 1]) < POSE_TOL,
              f"joint {j}: {shown['value']} m, drill pose {drill[j - 1]} m")
        differs += key in others and others[key] != own.get(key)
    check(differs > 0, f"the {ARM} boom's panels show the {other} boom's positions")
    tools = {}
    for (data,) in db.execute("SELECT data FROM samples JOIN topics ON topics.id = "
                              "samples.topic_id WHERE topics.name = ?", (PREFIX + "tool_state",)):
        data = bytes(data)
        # SampleHeader {seq, stamp_ns, tick} @0..24, position double[3] @24, direction @48.
        tick, = struct.unpack_from("<Q", data, 4 + 16)
        tools[tick] = list(struct.unpack_from("<6d", data, 4 + 24))
    shown_tool = json.loads(hmi["tool"]["value"])
    check(tools.get(int(hmi["tool"]["tick"])) == shown_tool,
          f"bit shown {shown_tool} at tick {hmi['tool']['tick']}, bag "
          f"{tools.get(int(hmi['tool']['tick']))}")
    check((shown_tool[1] > 0) == (ARM == "left"), f"the {ARM} boom's bit at y = {shown_tool[1]}")
    print(f"HMI of the {ARM} boom: drill completed, bit at {[round(v, 4) for v in shown_tool]}")
finish()
