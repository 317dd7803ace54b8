#!/usr/bin/env python3
"""A real bolter-plant-emulator with plant.load in its parameter file (test/load.yaml), run in
real time for 4 s with no controller: the valves stay centred, so a loaded linear joint drifts
along the load path of eq. 1 (common/plant/include/bolter/plant/load.hpp):

  X/F = c (1 + T s) / (s (s^2/wh^2 + 2 z s/wh + 1)),  c = 2 z / (wh m_t),  T = 1 / (2 z wh)

whose response to a force step F at t0 tends to  x(t) = x0 + c F (t - t0 + T - 2 z / wh)
(partial fractions at the double pole at 0; the rest decays as exp(-z wh (t - t0)): 3 s after
the step exp(-26), amplitude ~ c F 2 z / wh ~ 1e-3 m, so below 1e-14 m). The paper's plant: 45.1 / (s (s^2/436.81 + 0.04 s + 1)) -> wh = 20.9,
z = 0.04 wh / 2 = 0.418. The ZOH force staircase steps exactly at tick instants, so the samples
equal the continuous solution. An unloaded joint does not move at all.

usage: load_drift_test.py EMULATOR PARAMS
"""
import csv
import math
import os
import subprocess
import sys
import tempfile


def main():
    emulator, params = sys.argv[1], sys.argv[2]
    wh = math.sqrt(436.81)
    z = 0.04 * wh / 2.0
    m_t = 2000.0
    c = 2.0 * z / (wh * m_t)
    lead = 1.0 / (2.0 * z * wh)
    with tempfile.TemporaryDirectory() as tmp:
        record = os.path.join(tmp, "run.csv")
        run = subprocess.run(
            [emulator, "--params", params, "--mode", "realtime", "--ticks", "4000",
             "--expect-readers", "0", "--record", record],
            capture_output=True, text=True, timeout=60)
        if run.returncode != 0:
            print(run.stdout, run.stderr)
            print(f"FAIL: emulator exited with {run.returncode}")
            return 1
        if "joint 1 load: force 1500 N" not in run.stdout:
            print(run.stdout)
            print("FAIL: the emulator does not report joint 1's load")
            return 1
        with open(record) as f:
            rows = list(csv.DictReader(f))
    failures = []

    def expect(what, got, want, tol):
        ok = abs(got - want) <= tol
        print(f"{'ok' if ok else 'FAIL'}: {what}: {got:.9f} (expected {want:.9f} +- {tol:g})")
        if not ok:
            failures.append(what)

    by_tick = {int(r["tick"]): r for r in rows}
    x0 = 0.5
    for tick in (3500, 3999):
        t = tick * 1e-3
        # joint 1: 1500 N from t = 0 (extending): drifts outwards.
        want = x0 + c * 1500.0 * (t + lead - 2.0 * z / wh)
        expect(f"joint 1 at t = {t} s", float(by_tick[tick]["q1"]), want, 1e-9)
        # joint 2: -1000 N from tick 500 (t0 = 0.5 s, the first tick with t >= 0.4995 s).
        want = x0 - c * 1000.0 * (t - 0.5 + lead - 2.0 * z / wh)
        expect(f"joint 2 at t = {t} s", float(by_tick[tick]["q2"]), want, 1e-9)
        expect(f"joint 3 at t = {t} s", float(by_tick[tick]["q3"]), x0, 0.0)
    # Before its step joint 2 has not moved.
    expect("joint 2 at t = 0.499 s", float(by_tick[499]["q2"]), x0, 0.0)
    if failures:
        print(f"FAIL: {len(failures)} check(s)")
        return 1
    print("PASS")
    return 0


if __name__ == "__main__":
    sys.exit(main())
