#!/usr/bin/env python3
"""Runs the README's identification of a joint verbatim: every line of the sh block between
`<!-- identify:begin -->` and `<!-- identify:end -->` in README.md, in one bash with `set -e`,
as a user's shell would, from a directory that looks like the repository (deploy/ and build/
linked in). Then checks what the README promises, independently of the tools' own verdicts:

  - the estimate is the deployed joint's plant: deploy/params/joints.yaml runs eq. 1 as printed
    (preset paper), 45.1 / (s (s^2/436.81 + 0.04 s + 1)), so Kv = 45.1, omega_h = sqrt(436.81)
    = 20.9 rad/s, zeta_h = 0.04 omega_h / 2 = 0.418; within 3 % (Kv) and 5 % (omega_h, zeta_h),
    each inside its own 95 % interval's neighbourhood, and the record says it excites the mode;
  - the retune's params_change, merged into the parameter file under joints.3, is a file the
    system takes (bolter-analyze stability reads it), and the loop it gives is what was asked:
    stable, gain crossover 12 rad/s (0.1 %) and phase margin 70 deg (0.1 deg), found by the
    stability analysis from the file's gains, not by the tuner that chose them.

Usage: readme_identify.py BUILD_DIR SOURCE_DIR   (root; ctest runs it isolated)
"""
import json
import math
import os
import subprocess
import sys

import yaml
from user_shell import readme_block, run_in_checkout


def fail(msg, out=""):
    sys.stderr.write(out[-6000:])
    sys.exit(f"readme_identify: FAIL: {msg}")


def main():
    build, src = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    commands = readme_block(src, "identify")
    if commands is None:
        fail("README.md has no identify block")
    work, rc, out = run_in_checkout(build, src, commands, timeout=600)
    if rc != 0:
        fail(f"a command of the block failed (exit {rc})", out)
    if "excited: true" not in out:
        fail("the plain identify does not say the record excites the mode", out)
    d = json.load(open(os.path.join(work, "retune.json")))

    wh = math.sqrt(436.81)
    truth = {"velocity_gain": (45.1, 0.03), "omega_h_rad_s": (wh, 0.05),
             "zeta_h": (0.04 * wh / 2.0, 0.05)}
    if d.get("excited") is not True:
        fail(f"retune.json: not excited: {d.get('message')}", out)
    for key, (want, rel) in truth.items():
        got = d[key]["value"]
        if abs(got - want) > rel * want:
            fail(f"{key} = {got}, the deployed plant's is {want} (tolerance {rel * 100:g} %)", out)

    change = yaml.safe_load(d["retune"]["params_change"])["joints"][3]
    params = yaml.safe_load(open(os.path.join(src, "deploy/params/joints.yaml")))
    params["joints"][3] = {"name": params["joints"][3]["name"], **change}
    tuned = os.path.join(work, "retuned.yaml")
    with open(tuned, "w") as f:
        yaml.safe_dump(params, f)
    s = subprocess.run([os.path.join(build, "bin/bolter-analyze"), "stability", "--params", tuned,
                        "--joint", "3", "--json"], capture_output=True, text=True, timeout=60)
    if s.returncode != 0:
        fail(f"bolter-analyze stability refused the retuned file (exit {s.returncode})",
             s.stdout + s.stderr)
    st = json.loads(s.stdout)
    if not st["stable"]:
        fail(f"the retuned loop is not stable: {st}")
    if abs(st["gain_crossover_rad_s"] - 12.0) > 0.012 or abs(st["phase_margin_deg"] - 70.0) > 0.1:
        fail(f"the retuned loop crosses at {st['gain_crossover_rad_s']} rad/s with "
             f"{st['phase_margin_deg']} deg, asked 12 rad/s and 70 deg")
    subprocess.run(["rm", "-rf", work])
    print(f"readme_identify: OK (Kv {d['velocity_gain']['value']:.4f}, omega_h "
          f"{d['omega_h_rad_s']['value']:.4f}, zeta_h {d['zeta_h']['value']:.4f}; retuned "
          f"crossover {st['gain_crossover_rad_s']:.4f} rad/s, margin {st['phase_margin_deg']:.3f} deg)")


if __name__ == "__main__":
    main()
