#!/usr/bin/env python3
"""bag_checks.py BOLTER_BAG CHECK ARGS: what a fault test asserts from recorder bags
(service_faults.sh). Exit 1 with a FAIL line per violated property.

  killed-plant BAG KILL_NS
      No joint moves after the kill: no joint state is stamped after it and the plant is the
      only writer of joint states. No valve command without a fresh state: every command of
      joint j answers a recorded state of joint j (its state_tick; or the plant's very last
      tick, whose keyed copy for the recorder a kill may cut off), none answers a state twice,
      so after the plant's last state no controller commands any more.
  recorder-prefix KILLED_BAG FULL_BAG KILL_NS COMMIT_S
      The killed recorder's bag against a second recorder that ran to the end: per writer and
      key of the control streams (joint states, valve commands) the killed bag holds exactly
      the full bag's samples from the first up to its last (no hole, nothing the other did not
      receive), and a stream missing from it starts after its last commit; that last commit is
      within COMMIT_S of the kill (commits every 100 ms; the rest is a loaded machine's lag).
  stalled-plant BAG STALL_S TS_S
      The plant stopped STALL_S: every joint's states show one gap of >= STALL_S in source
      time, across which the ticks are consecutive (the plant neither skips nor bursts) and the
      position moves no more than one tick at its velocity (+1 um): the state is the state
      from before the stall. Every controller answers the states after it (a command for one
      of the 100 ticks after the gap).
"""
import csv
import io
import subprocess
import sys
from collections import defaultdict

BAG = sys.argv[1]
failures = []


def fail(msg):
    failures.append(msg)
    print("FAIL " + msg)


def export(bag, topic, fields):
    out = subprocess.run([BAG, "--no-progress", "export", bag, "--topic", topic, "--fields",
                          ",".join(fields)], check=True, capture_output=True, text=True).stdout
    return list(csv.DictReader(io.StringIO(out)))


def killed_plant(bag, kill_ns):
    states = export(bag, "bolter/joint_state", ["joint", "header.tick", "position"])
    commands = export(bag, "bolter/valve_command", ["joint", "state_tick"])
    if not states or not commands:
        fail(f"the bag holds {len(states)} joint states and {len(commands)} valve commands")
        return
    writers = {s["writer"] for s in states}
    if len(writers) != 1:
        fail(f"{len(writers)} writers of joint states (the plant alone expected)")
    late = [s for s in states if int(s["source_ns"]) > kill_ns]
    if late:
        fail(f"{len(late)} joint states stamped after the kill, the first {late[0]}")
    ticks = defaultdict(set)
    for s in states:
        ticks[s["joint"]].add(int(s["header.tick"]))
    answered = defaultdict(list)
    for c in commands:
        answered[c["joint"]].append(int(c["state_tick"]))
    last_tick = max(max(t) for t in ticks.values())
    for j in sorted(ticks):
        got = answered.get(j, [])
        # The plant writes a joint's per-joint state (the controller's) before the keyed one
        # (the recorder's): a kill in between leaves the very last state unrecorded.
        unknown = sorted(t for t in set(got) - ticks[j]
                         if not (t == max(ticks[j]) + 1 and t <= last_tick + 1))
        twice = len(got) - len(set(got))
        after = [c for c in commands if c["joint"] == j and int(c["source_ns"]) > kill_ns]
        print(f"joint {j}: last state tick {max(ticks[j])}, {len(got)} commands, the last for "
              f"tick {max(got) if got else '-'}; {len(after)} sent after the kill")
        if unknown:
            fail(f"joint {j}: {len(unknown)} commands answer no recorded state (ticks {unknown[:5]})")
        if twice:
            fail(f"joint {j}: {twice} commands answer a state already answered")


def streams(bag, topic):
    by = defaultdict(list)
    for s in export(bag, topic, ["joint", "header.seq"]):
        by[(s["writer"], s["joint"])].append((int(s["header.seq"]), int(s["source_ns"])))
    return by


def recorder_prefix(killed, full, kill_ns, commit_s):
    last_source = 0
    for topic in ("bolter/joint_state", "bolter/valve_command"):
        k, f = streams(killed, topic), streams(full, topic)
        for key, samples in k.items():
            last_source = max(last_source, max(t for _, t in samples))
        compared = 0
        for key, full_samples in f.items():
            full_seqs = sorted(q for q, _ in full_samples)
            if key not in k:
                first = min(t for _, t in full_samples)
                if first <= last_source:
                    fail(f"{topic} writer {key}: missing from the killed bag, started before "
                         "its last sample")
                continue
            seqs = sorted(q for q, _ in k[key])
            want = [q for q in full_seqs if seqs[0] <= q <= seqs[-1]]
            if seqs != want:
                fail(f"{topic} writer {key}: the killed bag holds {len(seqs)} samples of seq "
                     f"{seqs[0]}..{seqs[-1]}, the full bag {len(want)} of them")
            if seqs[0] != full_seqs[0]:
                fail(f"{topic} writer {key}: the killed bag starts at seq {seqs[0]}, the full "
                     f"one at {full_seqs[0]}")
            compared += len(seqs)
        extra = [key for key in k if key not in f]
        if extra:
            fail(f"{topic}: writers {extra} in the killed bag only")
        print(f"{topic}: {compared} samples of {len(k)} writers/keys are the full bag's prefix")
    lag = (kill_ns - last_source) * 1e-9
    print(f"the killed bag's last sample: {lag:.3f} s before the kill")
    if not 0 <= lag <= commit_s:
        fail(f"the killed bag's last sample is {lag:.3f} s before the kill (bound {commit_s} s)")


def stalled_plant(bag, stall_s, ts_s):
    states = export(bag, "bolter/joint_state", ["joint", "header.tick", "position", "velocity"])
    commands = export(bag, "bolter/valve_command", ["joint", "state_tick"])
    by = defaultdict(list)
    for s in states:
        by[s["joint"]].append(s)
    answered = defaultdict(set)
    for c in commands:
        answered[c["joint"]].add(int(c["state_tick"]))
    for j, seq in sorted(by.items()):
        seq.sort(key=lambda s: int(s["header.tick"]))
        gaps = [(int(b["source_ns"]) - int(a["source_ns"]), a, b) for a, b in zip(seq, seq[1:])]
        gap, a, b = max(gaps, key=lambda g: g[0])
        ka, kb = int(a["header.tick"]), int(b["header.tick"])
        qa, qb = float(a["position"]), float(b["position"])
        step = ts_s * max(abs(float(a["velocity"])), abs(float(b["velocity"]))) + 1e-6
        print(f"joint {j}: stall of {gap * 1e-9:.3f} s between ticks {ka} and {kb}, position "
              f"{qa:.6f} -> {qb:.6f} m (one tick at its velocity: {step:.2e} m)")
        if gap < stall_s * 1e9:
            fail(f"joint {j}: no gap of {stall_s} s in its states (the largest {gap * 1e-9:.3f} s)")
        if kb != ka + 1:
            fail(f"joint {j}: the ticks jump from {ka} to {kb} across the stall")
        if abs(qb - qa) > step:
            fail(f"joint {j}: the position jumps {abs(qb - qa):.2e} m across the stall")
        if not any(kb <= t < kb + 100 for t in answered[j]):
            fail(f"joint {j}: no command answers the 100 states after the stall")


check = sys.argv[2]
if check == "killed-plant":
    killed_plant(sys.argv[3], int(sys.argv[4]))
elif check == "recorder-prefix":
    recorder_prefix(sys.argv[3], sys.argv[4], int(sys.argv[5]), float(sys.argv[6]))
elif check == "stalled-plant":
    stalled_plant(sys.argv[3], float(sys.argv[4]), float(sys.argv[5]))
else:
    fail(f"unknown check {check}")
sys.exit(1 if failures else 0)
