#!/usr/bin/env python3
"""What bolter-bridge costs the loop: the whole loop at 1 kHz on the wall clock
(rt-full-cyclone.yaml) beside the same with the bridge (rt-full-cyclone-bridge.yaml) and 0, 1
or 4 clients (tests/js/bridge_subscriber.mjs) subscribed to every channel, as a layout showing
everything, or to bolter/joint_state only, as a plot of the joints.

CPU per tick, in steady state: the loop's processes (the launcher's children: every service,
the bridge among them) are measured over a window of SECONDS that starts SETTLE after the
clients start (after READY where there are none), from each thread's run time
(/proc/PID/task/TID/schedstat, in ns), over the window's wall time at 1 kHz; what comes before
it (node's start-up on the same cores, the subscriptions, the bridge's readers created and
matched by every writer) is left out. "added" is the bridge row's steady total (bridge included) against the no-bridge row's (target
<= 5 %); "added outside the bridge" is what the other processes spend more (their writers
sending to the bridge's readers, and the clients' share of the two cores), in us/tick. Rows run
interleaved, each paired with the no-bridge runs around it (below). Prints a Markdown table
(run-bench.sh writes it to RESULTS.md). Runs inside tools/bolter-isolated.

  bridge_bench.py BUILD_DIR SOURCE_DIR SECONDS REPEATS [ROWS [CLIENTS]]
    ROWS: the rows to run, by number from 0, comma-separated, or "all" (the default; row 0, no
    bridge, always runs: the others are measured against it)
    CLIENTS: the clients' scheduling, "normal" (the default: as the loop's processes) or "idle"
    (SCHED_IDLE: the loop's processes always come first, nearer to clients on the operator's
    computer; their share of the caches and of the cores' time still counts)
"""
import json
import os
import re
import statistics
import subprocess
import sys
import threading
import time
from pathlib import Path

build, source, seconds, repeats = Path(sys.argv[1]), Path(sys.argv[2]), float(sys.argv[3]), int(sys.argv[4])
here = Path(__file__).resolve().parent
BRIDGE = "rt-full-cyclone-bridge.yaml"
JOINTS = "bolter/joint_state"
NONE = "rt-full-cyclone.yaml"
PORT = "8765"  # the bridge's --listen in rt-full-cyclone-bridge.yaml; the stand-in's too
RATE_HZ = 1000  # the loop's tick rate (deploy/params/joints.yaml, real time)
# Seconds from the clients' start to the window: node starts in about 0.5 s, and a subscription
# to every channel has the bridge create some 25 readers that every writer then matches.
SETTLE = 3.0
# The control row's server (tests/js/foxglove_stand_in.mjs): npm's FoxgloveServer, no bridge, sending
# each client what the bridge sends one on every channel (about 1330 samples a second of about
# 80 bytes at view_rate_hz 50: six joints' four streams at 50 Hz and the statuses).
STAND_IN = ["tests/js/foxglove_stand_in.mjs", PORT, "20", "1330", "80"]
# name, deployment, clients, the topics they subscribe to (None: every channel), their server
ROWS = [("no bridge", NONE, None, None, None), ("bridge, 0 clients", BRIDGE, 0, None, "bridge"),
        ("1 client, all", BRIDGE, 1, None, "bridge"), ("4 clients, all", BRIDGE, 4, None, "bridge"),
        ("1 client, joints", BRIDGE, 1, JOINTS, "bridge"), ("4 clients, joints", BRIDGE, 4, JOINTS, "bridge"),
        ("no bridge, 4 clients of a stand-in", NONE, 4, None, "stand-in")]
if len(sys.argv) > 5 and sys.argv[5] != "all":
    ROWS = [r for i, r in enumerate(ROWS) if i == 0 or str(i) in sys.argv[5].split(",")]
CLIENTS = sys.argv[6] if len(sys.argv) > 6 else "normal"
if CLIENTS not in ("idle", "normal"):
    sys.exit(f"bridge_bench: CLIENTS is idle or normal, not '{CLIENTS}'")
SCHED = ["chrt", "--idle", "0"] if CLIENTS == "idle" else []


def run_time_s(pid):
    """A process's threads' run time so far, s (0 once it is gone)."""
    total = 0
    try:
        for tid in os.listdir(f"/proc/{pid}/task"):
            try:
                with open(f"/proc/{pid}/task/{tid}/schedstat") as f:
                    total += int(f.read().split()[0])
            except OSError:
                pass  # the thread ended
    except OSError:
        return 0.0
    return total / 1e9


def children(ppid):
    """{pid: comm} of the processes whose parent is ppid."""
    out = {}
    for pid in filter(str.isdigit, os.listdir("/proc")):
        try:
            with open(f"/proc/{pid}/stat") as f:
                stat = f.read()
        except OSError:
            continue
        comm, rest = stat[stat.index("(") + 1:stat.rindex(")")], stat[stat.rindex(")") + 2:].split()
        if int(rest[1]) == ppid:
            out[int(pid)] = comm
    return out


def one_run(deployment, clients, topics, server):
    lines, ready = [], threading.Event()
    stand_in = None
    if server == "stand-in":
        stand_in = subprocess.Popen(SCHED + ["node", source / STAND_IN[0], *STAND_IN[1:]], cwd=source,
                                    stdout=subprocess.PIPE, text=True)
        if "READY stand-in" not in stand_in.stdout.readline():
            sys.exit("the stand-in server did not start")
    started = "READY bridge" if server == "bridge" else "READY plant_emulator"
    # The run outlasts the window: its end (the processes stopping) stays out of it.
    system = subprocess.Popen(
        [build / "bin/bolter-launch", here / deployment, "--duration", str(SETTLE + seconds + 2), "--quiet"],
        cwd=source, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)

    def pump():
        for line in system.stdout:
            lines.append(line)
            if started in line:
                ready.set()
    threading.Thread(target=pump, daemon=True).start()
    if not ready.wait(60):
        system.kill()
        sys.exit(f"no '{started}': {''.join(lines)[-2000:]}")
    loop = children(system.pid)  # every process is started before any is READY
    subs = [subprocess.Popen(SCHED + ["node", source / "tests/js/bridge_subscriber.mjs", f"ws://127.0.0.1:{PORT}",
                              str(SETTLE + seconds + 1)] + ([topics] if topics else []), stdout=subprocess.PIPE,
                             text=True)
            for _ in range(clients or 0)]
    time.sleep(SETTLE)
    client_pids = [s.pid for s in subs] + ([stand_in.pid] if stand_in else [])
    at = {pid: run_time_s(pid) for pid in list(loop) + client_pids}
    t0 = time.monotonic()
    time.sleep(seconds)
    end = {pid: run_time_s(pid) for pid in list(loop) + client_pids}
    t1 = time.monotonic()
    rc = system.wait()
    for s in subs:
        s.wait()
    if stand_in:
        stand_in.kill()
        stand_in.wait()
    time.sleep(0.2)
    text = "".join(lines)
    if rc != 0:
        sys.exit(f"{deployment} failed ({rc}): {text[-2000:]}")
    # The launcher names every process it ran in its per-process CPU line: all measured?
    launched = re.search(r"CPU from tick 0 to the end per process: (.*)", text).group(1).count(",") + 1
    if len(loop) != launched:
        sys.exit(f"{deployment}: {len(loop)} processes measured, {launched} launched: {sorted(loop.values())}")
    if any(end[pid] == 0 for pid in loop):
        sys.exit(f"{deployment}: a process ended before the window's end: {text[-2000:]}")
    ticks = (t1 - t0) * RATE_HZ
    used = {pid: (end[pid] - at[pid]) * 1e6 / ticks for pid in list(loop) + client_pids}  # us/tick
    per = {}  # by process name (the six controllers together)
    for pid, comm in loop.items():
        per[comm] = per.get(comm, 0.0) + used[pid]
    total = sum(used[pid] for pid in loop)
    bridge = per.get("bolter-bridge", 0.0)
    got = [json.loads(s.stdout.read()) for s in subs]
    rate = statistics.mean(g["messages"] / g["receiving_s"] if g["receiving_s"] else 0 for g in got) if got else 0
    # The clients' own CPU (not in "all": they stand for the operator's computers), us/tick.
    clients_cpu = sum(used[pid] for pid in client_pids)
    # Each process's share, on stderr (not in RESULTS.md): where an added cost goes.
    print(f"{deployment} clients={clients} topics={topics or 'all'} server={server}: " + ", ".join(
        f"{n} {v:.0f}" for n, v in sorted(per.items())) + " us/tick", file=sys.stderr)
    return {"total": total, "bridge": bridge, "rate": rate, "clients": clients_cpu}


# The machine's CPU per tick drifts by several per cent over minutes (and the first run after an
# idle spell is low), more than the 5 % to be measured. So one warm-up run is discarded, every
# repeat starts with a no-bridge run and one more ends the last, and each bridge run is compared
# with the no-bridge level interpolated (linearly in run order) between the no-bridge runs
# around it: a drift that is linear over a repeat cancels. Each figure is the median over the
# repeats of these paired differences. (A single repeat is a smoke run: no warm-up.)
if repeats > 1:
    one_run(NONE, None, None, None)
bridge_rows = ROWS[1:]
nones, runs = [], {name: [] for name, *_ in bridge_rows}
for _ in range(repeats):
    nones.append(one_run(NONE, None, None, None))
    for name, deployment, clients, topics, server in bridge_rows:
        runs[name].append(one_run(deployment, clients, topics, server))
nones.append(one_run(NONE, None, None, None))
for i in range(repeats):
    for k, (name, *_) in enumerate(bridge_rows, start=1):
        w = k / (len(bridge_rows) + 1)
        r = runs[name][i]
        r["base"] = (1 - w) * nones[i]["total"] + w * nones[i + 1]["total"]
        r["added"] = 100 * (r["total"] - r["base"]) / r["base"]
        r["outside"] = r["total"] - r["bridge"] - r["base"]
runs[ROWS[0][0]] = nones

med = lambda name, key: statistics.median(r[key] for r in runs[name])
print(f"real time, {RATE_HZ} Hz; steady state: the loop's CPU over a {seconds:g} s window from {SETTLE:g} s after "
      f"the clients' start; {repeats} runs per row (medians of runs paired with the no-bridge level around them); "
      "every process on Cyclone DDS; clients scheduled "
      f"{'SCHED_IDLE' if CLIENTS == 'idle' else 'as the loop (SCHED_OTHER)'}\n")
print("| row                                | CPU us/tick, all | of it the bridge | added outside the bridge | added vs no bridge (<= 5 %) | samples/s per client | the clients' own, us/tick |")
print("|------------------------------------|------------------|------------------|--------------------------|-----------------------------|----------------------|---------------------------|")
for name, _, clients, _, server in ROWS:
    total = med(name, "total")
    added, outside = "-", "-"
    if clients is not None:
        verdict = "(control)" if server == "stand-in" else "PASS" if med(name, "added") <= 5 else "MISS"
        added = f"{med(name, 'added'):+.1f} % {verdict}"
        outside = f"{med(name, 'outside'):+.1f}"
    print(f"| {name:34} | {total:16.1f} | {med(name, 'bridge'):16.1f} | {outside:>24} | "
          f"{added:27} | {med(name, 'rate'):20.0f} | {med(name, 'clients'):25.1f} |")
