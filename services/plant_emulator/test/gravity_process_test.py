#!/usr/bin/env python3
"""A real plant emulator with the parameter file's gravity section (test/gravity.yaml) and the
boom's geometry (--geometry deploy/params/boom-geometry.yaml), started by bolter-launch with the
six joint controllers, the shaper and a step source that holds the drill pose
(test/gravity-deployment.yaml), lockstep paced at real time for 6 s, twice: with the file's
bit mass M, and with M changed to 2M on the running system at 1 s (bolter-console
`load 1 0 bit=2M at=1000`, answered by the emulator). Each joint
settles where its PD law balances the weight's force along its rod; with the load term of eq. 1
(common/plant/include/bolter/plant/load.hpp, as test/load_process_test.py derives):

  e_ss = r - x = -c F / (Kp Kv),   c = K_ce/A^2 = 2 z / (wh m_t)

with F the rod force gravity exerts at the settled pose, which the emulator prints at the end
("gravity rod forces over the last tick"). The paper's plant: Kv = 45.1, wh = sqrt(436.81),
z = 0.04 wh / 2; m_t = 2000 kg, Kp = 0.2 (gravity.yaml). Checked:

  - every joint's offset equals c F / (Kp Kv) for the force the emulator reports (1e-9 m: the
    slowest mode decays faster than exp(-5 t), 6 s);
  - the swing joint, whose axis is vertical, carries no force and does not move (1e-12 m);
  - every joint's offset after the change likewise, for the forces reported then;
  - the forces are the mass's: F(2M) = 2 F(M) to within the change of the lever arms over the
    few millimetres the joints give way by (2 %), for the joints that carry at least 1 % of
    the weight (the lift, the extension and the feed at this pose): the console's change
    reached the emulator and took effect;
  - gravity.bit_mass_kg above 0 without --geometry: the emulator exits with 2 naming both.

usage: gravity_process_test.py LAUNCHER EMULATOR CONSOLE SOURCE_DIR (inside a private network
namespace)
"""
import csv
import math
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
MASS = 20.0
KP, KV, M_T = 0.2, 45.1, 2000.0
WH = math.sqrt(436.81)
Z = 0.04 * WH / 2.0
C = 2.0 * Z / (WH * M_T)
failures = []


def expect(ok, what):
    print(f"{'ok' if ok else 'FAIL'}: {what}")
    if not ok:
        failures.append(what)


def run(launcher, console, source, tmp, change_to=None):
    """The last plant.csv row and the reported forces of a run with MASS at the bit, changed to
    `change_to` kg at tick 1000 by a console when given."""
    run_dir = tmp / ("file" if change_to is None else "changed")
    run_dir.mkdir()
    shutil.copy(HERE / "gravity.yaml", run_dir / "gravity.yaml")
    shutil.copy(HERE / "gravity-deployment.yaml", run_dir / "deployment.yaml")
    launch = subprocess.Popen([launcher, run_dir / "deployment.yaml", "--duration", "6",
                               "--run-dir", run_dir], cwd=source, stdout=subprocess.PIPE,
                              stderr=subprocess.STDOUT, text=True)
    lines = []
    for line in launch.stdout:
        lines.append(line)
        if line.startswith("[plant_emulator] READY"):
            break
    if change_to is not None:
        c = subprocess.run([console, "--params", run_dir / "gravity.yaml", "--timeout", "20",
                            "load", "1", "0", f"bit={change_to:g}", "at=1000"],
                           capture_output=True, text=True, timeout=60)
        expect(c.returncode == 0 and "accepted" in c.stdout,
               f"the console's change: exit {c.returncode}, {c.stdout[-300:]} {c.stderr[-300:]}")
    lines += launch.stdout.readlines()
    out = "".join(lines)
    if launch.wait(timeout=120) != 0:
        print(out[-4000:])
        sys.exit(f"FAIL: bolter-launch exited with {launch.returncode}")
    expect(f"gravity of {MASS:g} kg at the bit" in out, f"the emulator reports {MASS} kg")
    if change_to is not None:
        expect(f"bit mass {change_to:g} kg" in out, f"the emulator accepted {change_to} kg")
    line = re.search(r"gravity rod forces over the last tick, N:(.*)", out)
    if not line:
        print(out[-4000:])
        sys.exit("FAIL: the emulator printed no gravity forces")
    forces = {int(j): float(f) for j, f in re.findall(r" j(\d)=(\S+)", line.group(1))}
    with open(run_dir / "plant.csv") as f:
        rows = list(csv.DictReader(f))
    return rows[-1], forces


def expect_balanced(last, forces, what):
    for j in range(1, 7):
        offset = float(last[f"q{j}"]) - float(last[f"r{j}"])
        want = C * forces[j] / (KP * KV)
        expect(abs(offset - want) <= 1e-9,
               f"{what}, joint {j}: x - r = {offset:.9e} m, c F / (Kp Kv) = {want:.9e} m "
               f"(F = {forces[j]:.3f} N)")


def main():
    launcher, emulator, console, source = sys.argv[1:4] + [Path(sys.argv[4])]
    with tempfile.TemporaryDirectory() as t:
        tmp = Path(t)
        last, f1 = run(launcher, console, source, tmp)
        last2, f2 = run(launcher, console, source, tmp, change_to=2 * MASS)
        expect_balanced(last, f1, f"{MASS:g} kg from the file")
        expect_balanced(last2, f2, f"{2 * MASS:g} kg from the console")
        expect(f1[2] == 0.0 and abs(float(last["q2"]) - 0.55) <= 1e-12,
               f"the swing joint carries {f1[2]} N and rests at {last['q2']} m (0.55)")
        # A joint whose lever arm is about zero at this pose (the tilt and the drill swing: the
        # weight passes nearly through their axes) carries a force that the millimetres the
        # others give way by change by more than itself; the mass is seen in the joints that
        # carry at least 1 % of the weight M g.
        weight = MASS * 9.80665
        carrying = [j for j in range(1, 7) if abs(f1[j]) >= 0.01 * weight]
        expect(len(carrying) >= 3, f"joints carrying >= 1 % of the weight: {carrying}")
        for j in carrying:
            expect(abs(f2[j] - 2 * f1[j]) <= 0.02 * abs(2 * f1[j]),
                   f"joint {j}: F({2 * MASS:g} kg) = {f2[j]:.3f} N, 2 F({MASS:g} kg) = "
                   f"{2 * f1[j]:.3f} N")
        # Without the geometry the mass has nothing to act through: refused before DDS starts.
        params = tmp / "file" / "gravity.yaml"
        r = subprocess.run([emulator, "--params", params, "--mode", "lockstep",
                            "--ticks", "10"], capture_output=True, text=True, timeout=60)
        expect(r.returncode == 2 and "gravity.bit_mass_kg = 20 kg needs the boom's geometry file"
               in r.stderr + r.stdout, f"no --geometry: exit {r.returncode}, {r.stderr[-300:]}")
    if failures:
        print(f"FAIL: {len(failures)} check(s)")
        return 1
    print("PASS")
    return 0


if __name__ == "__main__":
    sys.exit(main())
