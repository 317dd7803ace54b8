#!/usr/bin/env python3
"""The web HMI in Debian's Chromium (headless, puppeteer-core: tests/js/hmi_browser.mjs)
against the shipped deploy/deployments/local-bridge.yaml in real time, two pages as stations
"hmi-a" and "hmi-b". Compared with the system's own records, read here without bolter's code or
Foxglove's (the recorder's bag with struct after the IDL's XCDR1 layout; the plant emulator's
plant.csv):

  - live: every value A's six joint panels showed (position, reference, setpoint, tracking
    error, controller mode, valve command), with the tick it showed it for, equals the sample of
    the same (joint, tick) in the bag, and the text shown is that value formatted (mm, 0.1 mm);
  - refused: with A in command, B's "drill" is shown REJECTED with the planner's reason, the
    same string as the bag's GoalStatus for that goal, naming A;
  - pose: A's "drill" completes, and 2000 ticks (2 s) later every joint is within POSE_TOL of the
    drill pose of deploy/params/joints.yaml (plant.csv);
  - drill bit: the pose A shows (bolter/tool_state) is the bag's sample of that tick; A's
    "Drill at" 50 mm below it completes reporting the bit's error (the bag's status), and 2000
    ticks later A shows the bit within POSE_TOL of the target;
  - plan: A offers the bridge's plan for its boom (deploy/plans/roof-3x3.yaml, 9 holes); its
    "Position" of hole 1 completes (the bag's statuses) with the planner's "bit error P mm A deg",
    shown as the bag has it (how small P is, is the planner's and the loop's: the lockstep plan
    tests and operator.console_bolting_plan hold it to 2 mm; a Debug+ASan build's starved real-time
    loop settles worse); "Drill" then drills it: approach and retract
    complete, and the feed (joint 6, plant.csv) went in by standoff + depth (0.5 + 0.4 m) and
    out again; hole 1 is shown done and hole 2 is next;
  - jog: holding "1 +" moves joint 1 out (plant.csv, at least 20 mm), letting go stops it (the
    stop goal completes and the setpoint rests);
  - deadman: a page that holds "1 +" and closes without letting go: its renewals continued the
    jog (the planner's "continues jog goal"), and joint 1's setpoint rests by itself within the
    renewed jog's time after the close;
  - estop: B's EMERGENCY STOP (B without authority) holds every valve: from the first tick it
    shows on A, every joint of plant.csv is valve-held by the emergency stop with a zero spool
    command to the end of the run, and A shows it on all six panels;
  - screenshots of both pages, 1280x800 PNG, are kept in SHOT_DIR (BUILD/Testing/hmi).

  hmi_browser_test.py BUILD_DIR SOURCE_DIR WORK_DIR SHOT_DIR
"""
import csv
import json
import os
import re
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

build, source, work, shots = map(Path, sys.argv[1:5])
shutil.rmtree(work, ignore_errors=True)
work.mkdir(parents=True)
shutil.rmtree(shots, ignore_errors=True)
js = source / "tests/js"
# After the motion ends (GOAL_COMPLETED: the setpoint is at the pose) the loop's error decays.
# An integer-order estimate: the dominant closed-loop pole is about the velocity loop gain
# K = kp * Kv = 0.155 * 45.1 = 7.0 1/s (deploy/params/joints.yaml, eq. 1); the largest error, at
# the limit speed 0.25 m/s, is v / K = 36 mm, and 2 s later 36 mm * e^(-14) < 0.01 mm. The
# fractional derivative (mu = 0.5) adds a tail that decays as a power of t rather than
# exponentially, so the estimate is low: 0.74 mm was measured 2 s after completion on a loaded
# host. The tolerance is 2 mm: above that tail, a fifth of the 10 mm the two-console test allows
# for "at the pose", and far below the 800 mm of the move.
POSE_TOL = 0.002
SETTLE_TICKS = 2000


VERDICT = Verdict("hmi_browser")
check, finish = VERDICT.check, VERDICT.finish


chromium = os.environ.get("BOLTER_CHROMIUM", "/usr/bin/chromium")
for need, why in [(Path(chromium), "Debian's chromium (tools/setup-deps.sh installs it)"),
                  (js / "node_modules/puppeteer-core", "tests/js/node_modules (tools/setup-deps.sh)"),
                  (build / "web/index.html", "the web HMI in the build tree (node at configure time)")]:
    if not need.exists():
        sys.exit(f"{need} is missing: {why}")

system = subprocess.Popen(
    [build / "bin/bolter-launch", source / "deploy/deployments/local-bridge.yaml", "--duration",
     "900", "--runs-dir", work / "runs", "--run-dir", work / "run", "--quiet"], cwd=source,
    stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, start_new_session=True)
lines, ready = [], threading.Event()


def pump():
    for line in system.stdout:
        lines.append(line)
        if "READY bridge" in line:
            ready.set()


threading.Thread(target=pump, daemon=True).start()
if not check(ready.wait(120), f"no READY from the bridge: {''.join(lines)[-3000:]}"):
    system.kill()
    finish()
t0 = time.monotonic()
rc_client, stdout, stderr = run_node([js / "hmi_browser.mjs", "http://127.0.0.1:8765", shots],
                                     timeout=900)
browser_s = time.monotonic() - t0
out = json.loads(stdout) if rc_client == 0 and stdout.strip() else {}
check(rc_client == 0, f"the browser run failed ({rc_client}): {stderr[-4000:]}")
os.killpg(system.pid, signal.SIGINT)
try:
    rc = system.wait(timeout=180)
except subprocess.TimeoutExpired:
    system.kill()
    rc = "still running 180 s after SIGINT"
check(rc == 130, f"the system did not stop cleanly on SIGINT ({rc}): {''.join(lines)[-3000:]}")
if VERDICT.failures:
    finish()

# ---------------------------------------------------------------- the records
idl = (source / "idl/bolter.idl").read_text()


def enum_names(name):
    body = re.search(r"enum\s+" + name + r"\s*\{([^}]*)\}", idl).group(1)
    body = re.sub(r"//[^\n]*", "", body)
    return [re.sub(r"^[A-Z]+_", "", n.strip()).lower() for n in body.split(",") if n.strip()]


MODES, GOAL_STATES = enum_names("ControllerMode"), enum_names("GoalState")
db = sqlite3.connect(f"file:{work / 'runs/latest/run.bag'}?mode=ro", uri=True)


def samples(topic):
    for (data,) in db.execute("SELECT data FROM samples JOIN topics ON topics.id = "
                              "samples.topic_id WHERE topics.name = ?", (topic,)):
        data = bytes(data)
        assert data[:2] == b"\x00\x01", "little-endian XCDR1"
        yield data[4:]


def keyed(topic, decode):
    """{(joint, tick): [decoded, ...]}. Every keyed type: uint8 joint @0, SampleHeader @8..32
    {seq, stamp_ns, tick} (idl/bolter.idl)."""
    table = {}
    for d in samples(topic):
        joint, = struct.unpack_from("<B", d, 0)
        tick, = struct.unpack_from("<Q", d, 24)
        table.setdefault((joint, tick), []).append(decode(d))
    return table


def controller_status(d):
    # mode u32 @32; string<32> controller_type: u32 length (with NUL) @36, chars @40; then
    # doubles kp, kd, mu, tracking_error, command aligned to 8; boolean saturated.
    mode, n = struct.unpack_from("<II", d, 32)
    at = (40 + n + 7) // 8 * 8
    kp, kd, mu, err, cmd = struct.unpack_from("<5d", d, at)
    sat, = struct.unpack_from("<?", d, at + 40)
    return {"mode": MODES[mode], "error": err, "saturated": sat}


bag = {
    "position": keyed("bolter/joint_state", lambda d: struct.unpack_from("<d", d, 32)[0]),
    # ShapedReference: setpoint_seq u64 @32, position @40.
    "reference": keyed("bolter/reference", lambda d: struct.unpack_from("<d", d, 40)[0]),
    # JointSetpoint: goal_id u64 @32, position @40.
    "setpoint": keyed("bolter/setpoint", lambda d: struct.unpack_from("<d", d, 40)[0]),
    "status": keyed("bolter/controller_status", controller_status),
    # ValveCommand: state_tick u64 @32, spool_command @40, hold @48.
    "valve": keyed("bolter/valve_command", lambda d: struct.unpack_from("<d?", d, 40)),
}


def mm(x):
    return f"{x * 1000 + 0.0:.1f} mm"  # + 0.0: -0.0 is "0.0" in JavaScript's toFixed


def check_panels(panels, where):
    """Every value shown equals the bag's sample of the same (joint, tick); its text is it."""
    bad = []
    for j, f in panels.items():
        j = int(j)
        for field in ["position", "reference", "setpoint"]:
            shown = f[field]
            got = bag[field].get((j, int(shown["tick"])), [])
            if not any(float(shown["value"]) == v and shown["text"] == mm(v) for v in got):
                bad.append(f"joint {j} {field} {shown} vs bag {got[:2]}")
        err, mode = f["error"], f["mode"]
        got = bag["status"].get((j, int(err["tick"])), [])
        if not any(float(err["value"]) == s["error"] and err["text"] == mm(s["error"]) and
                   mode["text"] == s["mode"] for s in got):
            bad.append(f"joint {j} controller {err} {mode} vs bag {got[:2]}")
        valve = f["valve"]
        got = bag["valve"].get((j, int(valve["tick"])), [])
        if not any(float(valve["value"]) == u and f"{u * 100 + 0.0:.1f} %" in valve["text"] and
                   valve["text"].startswith("hold ") == hold for u, hold in got):
            bad.append(f"joint {j} valve {valve} vs bag {got[:2]}")
    check(not bad, f"{where}: {len(bad)} shown values differ from the bag: {bad[:4]}")


for k, snap in enumerate(out["live"]):
    check_panels(snap, f"live snapshot {k}")
check(len(out["live"]) == 20, f"{len(out['live'])} live snapshots")
ticks = [int(s["1"]["position"]["tick"]) for s in out["live"]]
check(ticks == sorted(ticks) and len(set(ticks)) == 20, f"live ticks not increasing: {ticks}")

# The planner's goal statuses: header @0..24, goal_id u64 @24, state u32 @32, string<256>
# reason: u32 length (with NUL) @36, chars @40.
statuses = {}
for d in samples("bolter/goal_status"):
    goal_id, state, n = struct.unpack_from("<QII", d, 24)
    statuses.setdefault(goal_id, []).append((GOAL_STATES[state], d[40:40 + n - 1].decode()))

r = out["refused"]
want = statuses.get(int(r["id"]), [])
check(r["state"] == "rejected" and want == [("rejected", r["reason"])] and
      "'hmi-b' has no command authority; 'hmi-a' holds it" in r["reason"],
      f"B's refused goal: shown {r}, bag {want}")

# ---------------------------------------------------------------- what the joints did
with open(work / "run/plant.csv") as f:
    rows = {int(row["tick"]): row for row in csv.DictReader(f)}
# The bag is this run's whole record: every joint's state for every tick the plant wrote. The
# joint states are best-effort, so a reader that falls behind may lose some; none were lost on
# loopback, with or without ASan. The run's length in ticks depends on the host's speed (the
# browser's steps are timed in wall-clock seconds), so no tick count is asked for.
plant_ticks = set(rows)
for j in range(1, 7):
    have = {t for (joint, t) in bag["position"] if joint == j}
    lost = len(plant_ticks - have)
    check(have and lost <= len(plant_ticks) // 100,
          f"joint {j}: the bag lacks {lost} of the {len(plant_ticks)} ticks of plant.csv")
drill = yaml.safe_load((source / "deploy/params/joints.yaml").read_text())["poses"]["drill"]
pose = out["pose"]
check(pose["goal"]["state"] == "completed" and
      [s for s, _ in statuses.get(int(pose["goal"]["id"]), [])] == ["accepted", "active", "completed"],
      f"A's drill goal: shown {pose['goal']}, bag {statuses.get(int(pose['goal']['id']))}")
check_panels(pose["panels"], "after the pose")
settled = int(pose["goal"]["tick"]) + SETTLE_TICKS
row = rows.get(settled)
if check(row is not None, f"plant.csv has no tick {settled}"):
    off = [abs(float(row[f"q{j}"]) - drill[j - 1]) for j in range(1, 7)]
    check(max(off) < POSE_TOL, f"{SETTLE_TICKS} ticks after the drill goal completed the joints "
          f"are {[f'{o * 1e3:.2f}' for o in off]} mm off the pose (tolerance {POSE_TOL * 1e3} mm)")
    print(f"drill pose: largest offset {max(off) * 1e3:.3f} mm at tick {settled}")

# The drill bit: ToolState (not keyed) header {seq, stamp_ns, tick @16}, position[3] @24,
# direction[3] @48 (idl/bolter.idl). Each shown pose is the bag's sample of its tick, to the bit
# (JSON carries a double exactly); after "Drill at" the goal completed reporting the bit's
# error, and the bit shown 2000 ticks later is within the positioning tolerance of the target
# (settled, as the pose's joints are above: the error the planner measures at completion,
# kSettleS after the motion, is within it too on an idle host, but a Debug+ASan loop in real
# time lags more).
tools = {}
for d in samples("bolter/tool_state"):
    tick, = struct.unpack_from("<Q", d, 16)
    tools.setdefault(tick, []).append(list(struct.unpack_from("<6d", d, 24)))
drill_at = out["drill"]
for when in ("shown", "after"):
    shown = drill_at[when]
    check(json.loads(shown["value"]) in tools.get(int(shown["tick"]), []),
          f"drill bit {when}: shown {shown} vs bag {tools.get(int(shown['tick']))}")
goal = drill_at["goal"]
m = re.search(r"bit error ([0-9.]+) mm ([0-9.]+) deg", goal["reason"])
check(goal["state"] == "completed" and m is not None and
      [s for s, _ in statuses.get(int(goal["id"]), [])] == ["accepted", "active", "completed"] and
      statuses[int(goal["id"])][-1][1] == goal["reason"],
      f"drill-at from the HMI: shown {goal}, bag {statuses.get(int(goal['id']))}")
after = json.loads(drill_at["after"]["value"])
off = sum((after[i] - drill_at["target"][i]) ** 2 for i in range(3)) ** 0.5
check(off <= POSE_TOL, f"drill-at: the bit shown {off * 1e3:.2f} mm from the target "
      f"{drill_at['target'][:3]} 2000 ticks after the goal ended")
print(f"drill-at from the HMI: {goal['reason']}; 2000 ticks later {off * 1e3:.3f} mm off")

# The plan: roof-3x3.yaml's hole 1 positioned and drilled from the HMI.
p = out["plan"]
check(p["offered"]["file"] == "roof-3x3.yaml (9 holes)" and
      p["offered"]["holes"] == [str(n) for n in range(1, 10)], f"plan offered: {p['offered']}")
ends = {}  # goal id -> (state, reason, tick) of its last status
for d in samples("bolter/goal_status"):
    goal_id, state, n = struct.unpack_from("<QII", d, 24)
    tick, = struct.unpack_from("<Q", d, 16)
    ends[goal_id] = (GOAL_STATES[state], d[40:40 + n - 1].decode(), tick)
starts = {}
for d in samples("bolter/goal_status"):
    goal_id, state = struct.unpack_from("<QI", d, 24)
    if goal_id not in starts:
        starts[goal_id] = struct.unpack_from("<Q", d, 16)[0]
position = ends.get(int(p["ids"].get("position", 0)))
check(position and position[0] == "completed" and p["positioned"]["phase"] == "positioned" and
      p["positioned"]["message"] == position[1],
      f"hole 1 positioned: shown {p['positioned']}, bag {position}")
err = re.search(r"bit error ([0-9.]+) mm ([0-9.]+) deg", position[1] if position else "")
check(err, f"hole 1's positioning reports no bit error: {position}")
for what in ("approach", "retract"):
    e = ends.get(int(p["ids"].get(what, 0)))
    check(e and e[0] == "completed", f"hole 1 {what}: bag {e}")
check(p["drilled"] and "1" in p["drilled"]["done"].split(",") and p["drilled"]["hole"] == "2",
      f"hole 1 drilled, hole 2 next: {p['drilled']}")
if p["ids"].get("approach") and p["ids"].get("retract"):
    t0 = starts[int(p["ids"]["approach"])]
    t1 = ends[int(p["ids"]["retract"])][2]
    feed = [float(rows[t]["q6"]) for t in range(t0, t1 + 1) if t in rows]
    travel = max(feed) - feed[0]
    # Standoff + depth of roof-3x3.yaml: 0.5 + 0.4 m, told apart from either alone; within 5 mm,
    # the loop's lag when the approach completes (1.3 mm measured under Debug+ASan) and more.
    check(abs(travel - 0.9) < 5e-3 and abs(feed[-1] - feed[0]) < 5e-3,
          f"the feed went in {travel:.4f} m and back to {feed[-1] - feed[0]:+.4f} m")
    print(f"plan hole 1 from the HMI: {position[1]}; feed in {travel * 1e3:.1f} mm and back")

jog = out["jog"]
check(jog["goal"]["state"] in ("accepted", "active") and jog["stop"]["state"] == "completed",
      f"jog: goal {jog['goal']}, stop {jog['stop']}")
q0 = float(rows[int(jog["before"]["position"]["tick"])]["q1"])
q1 = float(rows[int(jog["after"]["position"]["tick"])]["q1"])
check(q1 - q0 > 0.02, f"jog 1 +: joint 1 moved {(q1 - q0) * 1e3:.1f} mm, want more than 20")
check(jog["settled"]["setpoint"]["value"] == jog["after"]["setpoint"]["value"],
      f"after the jog's stop the setpoint moved: {jog['settled']['setpoint']} {jog['after']['setpoint']}")

# The deadman: while "1 +" was held the HMI renewed its jog every 0.2 s (a jog of
# JOG_RENEW_S, services/bridge/web/src/hmi.js) and the planner continued it ("continues jog
# goal N"); after the page closed no renewal came, so the last jog ran out. Every goal accepted
# from the press on is one of those renewals (nothing else sends goals in this stage). The last
# one, accepted at tick T, is planned from where the joint is then: continued, it ends within
# D + v / a + a / j of T (a rest-to-rest profile over v D with its jerk-limited ramps); a
# renewal that came late (a loaded host), after the jog had begun to brake, stops it first,
# within v / a_stop + a_stop / j more. joints.yaml's joint 1: a = 1 m/s^2, a_stop = 2 m/s^2
# and, with no jerk limit given, j = 2 a^2 / vmax = 8 m/s^3; v the HMI's 0.05 m/s.
JOG_RENEW_S, JOG_V = 0.5, 0.05
lim = yaml.safe_load((source / "deploy/params/joints.yaml").read_text())["defaults"]["limits"]
a_max, a_stop = lim["acceleration_max_m_s2"], lim["stop_deceleration_m_s2"]
j_max = lim.get("jerk_max_m_s3", 2 * a_max ** 2 / lim["velocity_max_m_s"])
runs_out_s = JOG_RENEW_S + JOG_V / a_max + a_max / j_max + JOG_V / a_stop + a_stop / j_max
dm = out["deadman"]
pressed, closed = int(dm["pressed"]), int(dm["closed"])
# GoalStatus: header {seq, stamp_ns, tick @16}, goal_id @24, state @32, reason @36 (above).
accepted, continued = [], 0
for d in samples("bolter/goal_status"):
    tick, = struct.unpack_from("<Q", d, 16)
    _, state, n = struct.unpack_from("<QII", d, 24)
    if GOAL_STATES[state] == "accepted" and tick >= pressed:
        accepted.append(tick)
        continued += d[40:40 + n - 1].decode().startswith("continues jog goal")
check(continued >= 2, f"deadman: {continued} of {len(accepted)} renewals continued the held jog "
      f"(want >= 2)")
# The planner's setpoints of joint 1 as published (the bag; plant.csv's sp columns are what the
# emulator observed in time, NaN for a tick whose setpoint came late).
sp1 = {t: v[0] for (j, t), v in bag["setpoint"].items() if j == 1}


def sp_near(t):
    """Joint 1's setpoint of the first published tick at or after t."""
    return next(sp1[k] for k in range(t, t + 1000) if k in sp1)


if accepted:
    rest_tick = max(accepted) + round(runs_out_s / 0.001) + 1
    sp = [sp1[t] for t in range(rest_tick, closed + 2000) if t in sp1]
    check(sp_near(closed) - sp_near(pressed) > 0.5 * JOG_V * 0.8,
          f"deadman: joint 1's setpoint did not jog while held (ticks {pressed}..{closed})")
    check(len(sp) > 100 and max(sp) == min(sp),
          f"deadman: joint 1's setpoint still moved after tick {rest_tick} ({runs_out_s:.3f} s "
          f"after the last renewal at {max(accepted)}; page closed at about {closed}; "
          f"renewals at {accepted})")

# The e-stop: JointState / plant.csv flags 4 valve held, 64 emergency stop (idl/bolter.idl).
VALVE_HELD, EMERGENCY_STOP = 4, 64
shown_tick = min(int(f["position"]["tick"]) for f in out["estop"]["panels"].values())
held = [t for t, row in rows.items() if all(
    int(row[f"f{j}"]) & (VALVE_HELD | EMERGENCY_STOP) == VALVE_HELD | EMERGENCY_STOP and
    float(row[f"u{j}"]) == 0 for j in range(1, 7))]
first = min(held, default=None)
last = max(rows)
check(first is not None and first <= shown_tick and
      len([t for t in held if t >= first]) == last - first + 1,
      f"e-stop: first tick with every valve held {first}, shown at {shown_tick}, "
      f"{len(held)} held ticks up to {last}")
check(all("emergency_stop" in f["flags"] and "valve_held" in f["flags"]
          for f in out["estop"]["panels"].values()) and "hmi-b" in out["estop"]["badge"],
      f"e-stop on A's panels: {out['estop']}")

for name in ["hmi-a.png", "hmi-b.png"]:
    png = (shots / name).read_bytes() if (shots / name).is_file() else b""
    # PNG signature, then the IHDR chunk: width, height (big-endian) at bytes 16..24.
    size = struct.unpack(">II", png[16:24]) if png[:8] == b"\x89PNG\r\n\x1a\n" else None
    check(size == (1280, 800), f"{shots / name}: {size}")
print(f"browser part {browser_s:.1f} s; screenshots in {shots}")
finish()
