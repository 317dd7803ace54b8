#!/usr/bin/env python3
"""Runs the README's walk-through of a recorded run verbatim: every line of the sh block between
`<!-- walkthrough:begin -->` and `<!-- walkthrough:end -->` in README.md, in one bash with
`set -e`, as a user's shell would (none of the harness's isolation variables), from a directory
that looks like the repository (deploy/ and build/ linked in), so that runs/ and the exported
files land there and not in the source tree.

Then checks what the walk-through promises, independently of the tools' own verdicts:
  - runs/latest is a link to runs/local-<UTC time>/ holding run.bag;
  - `info` lists bolter/joint_state with 6 x the plant's ticks (13.5 s of the demo at 1 kHz:
    13 500 ticks, 81 000 samples), and the bag is marked complete;
  - the CSV has one row per tick of joint 3 and its first and last positions are the home
    pose's (the demo starts and ends at home), and the PNG is a PNG;
  - `play` published every joint state of the recording (its SUMMARY count = info's count);
  - `check` says EQUAL (exit status 0, which set -e already requires).

Usage: readme_walkthrough.py BUILD_DIR SOURCE_DIR   (root; ctest runs it isolated)
"""
import csv
import os
import re
import subprocess
import sys

import yaml
from user_shell import readme_block, run_in_checkout


def fail(msg, out=""):
    sys.stderr.write(out[-6000:])
    sys.exit(f"readme_walkthrough: FAIL: {msg}")


def main():
    build, src = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    commands = readme_block(src, "walkthrough")
    if commands is None:
        fail("README.md has no walk-through block")
    if len(commands) < 5:
        fail(f"the walk-through has {len(commands)} commands, expected run/info/export/play/check")
    work, rc, out = run_in_checkout(build, src, commands, timeout=900)
    if rc != 0:
        fail(f"a walk-through command failed (exit {rc})", out)

    runs = os.path.join(work, "runs")
    latest = os.readlink(os.path.join(runs, "latest"))
    if not re.fullmatch(r"local-\d{8}T\d{6}Z(-\d+)?", latest):
        fail(f"runs/latest -> {latest}, expected local-<UTC time>", out)
    if not os.path.isfile(os.path.join(runs, latest, "run.bag")):
        fail("no run.bag in the run directory", out)

    scenario = open(os.path.join(src, "deploy/scenarios/demo.txt")).read()
    end_s = float(re.search(r"^\s*([\d.]+)\s+end\b", scenario, re.M).group(1))
    ticks = round(end_s / 0.001)
    # count, rate, bytes, writers, missed, repeats: a lockstep plant re-sends a tick's states
    # when commands come late (a loaded machine), so distinct states = count - repeats.
    m = re.search(r"^bolter/joint_state\s+\S+\s+(\d+)\s+\S+\s+\d+\s+\d+\s+(\d+)\s+(\d+)$",
                  out, re.M)
    if not m or int(m.group(1)) - int(m.group(3)) != 6 * ticks or int(m.group(2)) != 0:
        fail(f"info: expected {6 * ticks} distinct joint states (6 x {ticks} ticks), none missed",
             out)
    if not re.search(r"^state:\s+complete", out, re.M):
        fail("info does not say the recording is complete", out)

    csv_files = [c for c in commands if "export" in c and "--out" in c]
    csv_name = csv_files[0].split("--out", 1)[1].split()[0]
    png_name = csv_files[0].split("--plot", 1)[1].split()[0]
    rows = list(csv.DictReader(open(os.path.join(work, csv_name))))
    home = yaml.safe_load(open(os.path.join(src, "deploy/params/joints.yaml")))["poses"]["home"]
    repeats = int(m.group(3))
    if not ticks <= len(rows) <= ticks + repeats:
        fail(f"export: {len(rows)} rows of joint 3, expected one per tick ({ticks}) plus at most "
             f"the {repeats} re-sent states", out)
    for row in (rows[0], rows[-1]):
        if abs(float(row["position"]) - home[2]) > 2e-3:
            fail(f"export: joint 3 at {row['position']} m, expected the home pose {home[2]}", out)
    if open(os.path.join(work, png_name), "rb").read(8) != b"\x89PNG\r\n\x1a\n":
        fail("export --plot wrote no PNG", out)

    # play publishes every recorded sample but the recorded processes' transport-profile
    # announcements (they describe processes that are gone; tools/bag/README.md): info's count.
    played = re.search(r"SUMMARY bolter-bag play samples=(\d+)", out)
    total = re.search(r"^samples:\s+(\d+)", out, re.M)
    profiles = re.search(r"^bolter/transport_profile\s+\S+\s+(\d+)", out, re.M)
    if not profiles:
        fail("info lists no bolter/transport_profile announcements (every service sends one)", out)
    if not played or not total or int(played.group(1)) != int(total.group(1)) - int(profiles.group(1)):
        fail("play did not publish every recorded sample but the profile announcements", out)
    if "EQUAL: the replay reproduces the recording" not in out:
        fail("check did not reproduce the recording", out)
    subprocess.run(["rm", "-rf", work])
    print(f"readme_walkthrough: OK ({len(commands)} commands, {ticks} ticks recorded, played "
          f"{played.group(1)} samples, replay equal)")


if __name__ == "__main__":
    main()
