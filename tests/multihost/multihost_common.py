"""What the multi-host cases share (multihost_test.py runs them): the paths and thresholds, the
launch of every host's share in its namespace, and the checks of a run's recording (the closed
loop followed, no multicast, nothing left behind)."""
import csv
import os
import re
import sqlite3
import subprocess
import sys
import time

try:
    import yaml  # python3-yaml
except ImportError:
    sys.exit("FAIL: python3-yaml is missing (apt-get install python3-yaml)")

BUILD = os.path.abspath(sys.argv[1]) if len(sys.argv) > 1 else ""
HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.dirname(os.path.dirname(HERE))
LAUNCH = os.path.join(BUILD, "tools", "launcher", "bolter-launch")
PKI_TOOL = os.path.join(SOURCE, "tools", "security", "bolter-pki.sh")
INTRUDER = os.path.join(BUILD, "tests", "security", "bolter-intruder")
INTRUDER_ADDRESS = "10.77.0.66"  # on the bridge, not in the deployment
INTRUDER_S = 4  # longer than the lockstep run after every host is ready
REALTIME_INTRUDER_S = 6  # the real-time attack scenario's move and most of its settling
MIN_PROGRESS = 0.5  # of each joint's step by the end of the attack scenario
RUN_TIMEOUT_S = 150

# Closed loop: every joint within this fraction of its step of the target at the end, and no
# overshoot beyond this fraction (the tuned loop settles well inside both; a loop that does not
# act stays at 100 % error).
FINAL_ERROR_FRACTION = 0.02
OVERSHOOT_FRACTION = 0.15
# The same in the real-time link-cut run, where the loop is loose on a loaded 2-core machine:
# the three hosts' dozen processes keep only 740-850 ticks/s and the controllers hold for late
# cross-vendor references on ~40 % of ticks, so the final error of a move scatters 0.3-5.8 % of
# its step from run to run. The test is about the cut (valves held, joints still, the loop back
# after it); "back" is a move that gets within 10 % of its step (a loop that does not act stays
# at 100 %).
REALTIME_FINAL_ERROR_FRACTION = 0.10
# Link cut: the link of host B is down this long, starting this long after the console sent the
# scenario's hold at 3 s of plant time (scenarios/cut.txt; the first move has settled then).
# Plant time, not wall time: a loaded machine (or the secured loop's crypto) runs the plant below
# 1 kHz, and a cut timed by the wall clock would fall into the move.
CUT_S = 5.0  # scenarios/cut.txt holds from 3 s to 10 s of plant time, longer than the cut
CUT_AFTER_S = 0.1
# While the link is down the emulator must hold every joint for most of the cut: at least this
# share of the ticks it made in that second (on a loaded machine it makes fewer than 1000 per
# wall second; its command timeout is 3 ticks), and a held joint must stay put.
MIN_HELD_SHARE = 0.6
HELD_DRIFT_M = 1e-3
SAMPLE_TIME_S = 0.001
CUT_MARGIN_S = 0.5  # the link commands take effect within this
HOLD_SETTLE_TICKS = 100


def fail(msg):
    print(f"FAIL: {msg}", flush=True)
    sys.exit(1)


def check(cond, msg):
    if not cond:
        fail(msg)
    print(f"ok: {msg}", flush=True)


def hosts_of(deployment):
    with open(deployment) as f:
        d = yaml.safe_load(f)
    return [(h["name"], h["address"], h["interface"]) for h in d["hosts"]], d


def read_csv(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) for r in rows] for k in rows[0]}


def scenario_targets(path):
    """[(time, [6 targets])] of the scenario's move lines."""
    out = []
    for line in open(path):
        parts = line.split("#")[0].split()
        if len(parts) >= 8 and parts[1] == "move":
            out.append((float(parts[0]), [float(x) for x in parts[2:8]]))
    return out


def started_pids(log):
    """Pids the launcher reported ('started name=pid ...')."""
    pids = []
    for line in open(log):
        if "bolter-launch: started " in line:
            pids += [int(p.split("=")[1]) for p in line.split("started ", 1)[1].split()]
    return pids


def run_hosts(lab, deployment, scenario, work, during=None, extra=(), expect_ok=True):
    """Starts every host's launcher (console host last), waits for all; returns their logs."""
    _, d = hosts_of(deployment)
    names = [h["name"] for h in d["hosts"]]  # the lab may hold more computers
    console = next(h["name"] for h in d["hosts"] if h.get("console"))
    order = [n for n in names if n != console] + [console]
    procs, logs = {}, {}
    for n in order:
        logs[n] = os.path.join(work, f"launch-{n}.log")
        argv = [LAUNCH, deployment, "--host", n, "--run-dir", os.path.join(work, n),
                "--runs-dir", os.path.join(work, n, "runs"), "--scenario", scenario, *extra]
        procs[n] = lab.start(n, argv, logs[n])
    if during:
        during(logs)
    deadline = time.monotonic() + RUN_TIMEOUT_S
    codes = {}
    for n in order:
        try:
            codes[n] = procs[n].wait(timeout=max(1, deadline - time.monotonic()))
        except subprocess.TimeoutExpired:
            codes[n] = None
    for n in order:
        print(f"----- host {n} (exit {codes[n]}) -----")
        print(open(logs[n]).read())
    for n in order:
        if expect_ok:
            check(codes[n] == 0, f"host {n}'s launcher exited 0 (got {codes[n]})")
        else:
            check(codes[n] is not None, f"host {n}'s launcher ended (exit {codes[n]})")
    return logs


def host_recording(work, host):
    """The one recording a host's recorder made in this run (runs/latest/run-<UTC>.bag)."""
    latest = os.path.join(work, host, "runs", "latest")
    bags = sorted(f for f in os.listdir(latest) if f.endswith(".bag")) if os.path.isdir(latest) \
        else []
    check(len(bags) == 1 and re.fullmatch(r"run-\d{8}T\d{6}\.\d{3}Z\.bag", bags[0]) is not None,
          f"host {host} kept one recording named run-<UTC>.bag in runs/latest/ ({bags})")
    return os.path.join(latest, bags[0])


def topic_writers(bag, topic):
    """The writers (GUIDs) of a topic's samples in a recording."""
    db = sqlite3.connect(f"file:{bag}?mode=ro", uri=True)
    rows = db.execute("SELECT DISTINCT w.guid FROM samples s JOIN topics t ON s.topic_id = t.id "
                      "JOIN writers w ON s.writer_id = w.id WHERE t.name = ?", (topic,)).fetchall()
    db.close()
    return {guid for guid, in rows}


def check_no_multicast(lab, frames, control_frames):
    check(len(control_frames) > 0,
          f"the sniffer sees multicast on the bridge (control datagram: {len(control_frames)} "
          "frames)")
    check(frames == [], f"no multicast frame crossed the bridge during the run ({frames[:5]})")
    for n, _, _ in lab.hosts:
        groups = lab.igmp_groups(n)
        check(groups == [], f"host {n} joined no multicast group ({groups})")


def send_control_multicast(lab, host, address):
    code = ("import socket;s=socket.socket(socket.AF_INET,socket.SOCK_DGRAM);"
            f"s.setsockopt(socket.IPPROTO_IP,socket.IP_MULTICAST_IF,socket.inet_aton('{address}'));"
            "s.sendto(b'control',('239.255.0.1',7399))")
    lab.run(host, [sys.executable, "-c", code])


def overshoot_fraction(q, start, target):
    """How far the samples q went past target, as a fraction of the step start -> target.

    An independent check of the C++ figures, by the same definition (common/metrics/README.md):
    relative to the commanded target, the sampled peak in the direction of the step, >= 0.
    """
    step = target - start
    return max(0.0, max((qk - target) / step for qk in q))


def check_loop(rec, scenario, until_s=None, final_error_fraction=FINAL_ERROR_FRACTION):
    """Each move of the scenario: final error and overshoot per joint."""
    t = rec["t_s"]
    moves = scenario_targets(scenario)
    for i, (t0, target) in enumerate(moves):
        t1 = moves[i + 1][0] if i + 1 < len(moves) else (until_s or t[-1])
        i0 = next(k for k, tk in enumerate(t) if tk >= t0)
        i1 = max(k for k, tk in enumerate(t) if tk < t1)
        for j in range(6):
            q = rec[f"q{j + 1}"]
            start, goal = q[i0], target[j]
            step = abs(goal - start)
            if step < 1e-9:
                continue
            err = abs(q[i1] - goal) / step
            over = overshoot_fraction(q[i0:i1 + 1], start, goal)
            check(err < final_error_fraction and over < OVERSHOOT_FRACTION,
                  f"move {i + 1} joint {j + 1}: {start:.3f} -> {goal:.3f} m: final error "
                  f"{100 * err:.2f} % of the step (< {100 * final_error_fraction:g} %), "
                  f"overshoot {100 * over:.2f} % (< {100 * OVERSHOOT_FRACTION:g} %)")


def check_clean(lab, pids, shm_before):
    left = lab.teardown()
    check(left == [], f"no network namespace left ({left})")
    alive = [p for p in pids if os.path.exists(f"/proc/{p}")]
    check(alive == [], f"every started process has exited ({alive})")
    shm = sorted(set(os.listdir("/dev/shm")) - shm_before)
    check(shm == [], f"nothing new in /dev/shm ({shm})")


def make_pki(work):
    pki = os.path.join(work, "pki")
    r = subprocess.run([PKI_TOOL, "--out", pki, "--hosts", "A B C"], capture_output=True,
                       text=True)
    check(r.returncode == 0, f"bolter-pki.sh made the PKI in the test's directory "
          f"({r.stderr.strip()})")
    return pki
