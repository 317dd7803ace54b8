#!/usr/bin/env python3
"""A real plant emulator with plant.load in its parameter file (test/load.yaml), started by
bolter-launch with the six joint controllers, the shaper and a step source that holds the home
pose (test/load-deployment.yaml), lockstep for 6 s. Each loaded joint settles off its reference
by the steady-state error of its PD law against the load (final-value theorem on eq. 1 with its
load term, common/plant/include/bolter/plant/load.hpp and common/simulation/test/load_loop_test.cpp):

  X = G U + G_F F,  G = Kv/(s D),  G_F = c (1 + T s)/(s D),  c = K_ce/A^2 = 2 z/(wh m_t)
  u = Kp (e + Kd s e),  e = r - x   ->   e_ss = -c F / (Kp Kv)

(F positive extends). The paper's plant: 45.1 / (s (s^2/436.81 + 0.04 s + 1)) -> Kv = 45.1,
wh = sqrt(436.81) = 20.9, z = 0.04 wh / 2 = 0.418; m_t = 2000 kg, Kp = 0.2 (load.yaml):
joint 1, F = 1500 N: e_ss = -3.33 mm; joint 2, F = -1000 N from 0.5 s: e_ss = +2.22 mm.
The slowest closed-loop mode decays faster than exp(-5 t) (Kp Kv = 9 1/s against
1 + Kp Kv Kd = 1.18 s), so at 5.5 s (5 s after the step) the error is within 1e-9 m of e_ss. An
unloaded joint stays at its home position (to 1e-12 m: rounding in the controller's filters).

usage: load_process_test.py LAUNCHER DEPLOYMENT
"""
import csv
import math
import os
import subprocess
import sys
import tempfile


def main():
    launcher, deployment = sys.argv[1], sys.argv[2]
    wh = math.sqrt(436.81)
    z = 0.04 * wh / 2.0
    kv, kp, m_t = 45.1, 0.2, 2000.0
    c = 2.0 * z / (wh * m_t)
    with tempfile.TemporaryDirectory() as tmp:
        run = subprocess.run(
            [launcher, deployment, "--duration", "6", "--run-dir", tmp, "--quiet"],
            capture_output=True, text=True, timeout=120)
        if run.returncode != 0:
            print(run.stdout, run.stderr)
            print(f"FAIL: bolter-launch exited with {run.returncode}")
            return 1
        with open(os.path.join(tmp, "plant.csv")) as f:
            rows = list(csv.DictReader(f))
    failures = []

    def expect(what, got, want, tol):
        ok = abs(got - want) <= tol
        print(f"{'ok' if ok else 'FAIL'}: {what}: {got:.12f} (expected {want:.12f} +- {tol:g}, off by {got - want:.3g})")
        if not ok:
            failures.append(what)

    by_tick = {int(r["tick"]): r for r in rows}
    last = max(by_tick)
    if last < 5500:
        print(f"FAIL: the recording ends at tick {last}")
        return 1
    for tick in (5500, last):
        row = by_tick[tick]
        e1 = float(row["r1"]) - float(row["q1"])
        expect(f"joint 1 error at tick {tick}", e1, -c * 1500.0 / (kp * kv), 1e-9)
        e2 = float(row["r2"]) - float(row["q2"])
        expect(f"joint 2 error at tick {tick}", e2, c * 1000.0 / (kp * kv), 1e-9)
        expect(f"joint 3 position at tick {tick}", float(row["q3"]), 0.5, 1e-12)
    # Before its step (first tick with t >= 0.4995 s: 500) joint 2 has not moved.
    expect("joint 2 position at tick 499", float(by_tick[499]["q2"]), 0.5, 1e-12)
    if failures:
        print(f"FAIL: {len(failures)} check(s)")
        return 1
    print("PASS")
    return 0


if __name__ == "__main__":
    sys.exit(main())
