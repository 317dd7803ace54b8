"""The closed-loop cases across hosts: lockstep on one or two vendors (secured or not), and the
real-time run with host B's link cut."""
import os
import re
import shutil
import subprocess
import tempfile
import time

import netns_lab
from multihost_common import (
    HERE,
    SOURCE,
    PKI_TOOL,
    RUN_TIMEOUT_S,
    REALTIME_FINAL_ERROR_FRACTION,
    CUT_S,
    CUT_AFTER_S,
    MIN_HELD_SHARE,
    HELD_DRIFT_M,
    SAMPLE_TIME_S,
    CUT_MARGIN_S,
    HOLD_SETTLE_TICKS,
    check,
    hosts_of,
    read_csv,
    scenario_targets,
    started_pids,
    run_hosts,
    check_no_multicast,
    send_control_multicast,
    check_loop,
    check_clean,
    make_pki,
)


def closed_loop(deployment, expect_vendor_a, secure=False):
    scenario = os.path.join(HERE, "scenarios", "move.txt")
    hosts, _ = hosts_of(deployment)
    lab = netns_lab.Lab(hosts)
    shm_before = set(os.listdir("/dev/shm"))
    with tempfile.TemporaryDirectory(prefix="bolter-multihost-") as work:
        pids = []
        try:
            lab.up()
            sniff_log = os.path.join(work, "sniff.log")
            sn = lab.start_sniffer(sniff_log)
            send_control_multicast(lab, hosts[0][0], hosts[0][1])
            time.sleep(0.3)
            control = lab.stop_sniffer(sn, sniff_log)
            sn = lab.start_sniffer(sniff_log)
            extra = []
            if secure:
                pki = os.path.join(work, "pki")
                r = subprocess.run([PKI_TOOL, "--out", pki, "--hosts", "A B C"],
                                   capture_output=True, text=True)
                check(r.returncode == 0, f"bolter-pki.sh made the PKI ({r.stderr.strip()})")
                extra = ["--pki", pki]
            logs = run_hosts(lab, deployment, scenario, work, extra=extra)
            frames = lab.stop_sniffer(sn, sniff_log)
            for n in logs:
                pids += started_pids(logs[n])
            check_no_multicast(lab, frames, control)
            for n, _, _ in hosts:
                c = lab.counters(n)
                check(c["rx_packets"] > 1000 and c["tx_packets"] > 1000,
                      f"host {n} exchanged its traffic over its link ({c})")
            a_log = open(logs[hosts[0][0]]).read()
            check(re.search(rf"READY planner {expect_vendor_a} domain", a_log) is not None,
                  f"the planner on host A runs on {expect_vendor_a}")
            rec = read_csv(os.path.join(work, "C", "plant.csv"))
            check(len(rec["tick"]) > 1000, f"the plant recorded {len(rec['tick'])} ticks")
            check_loop(rec, scenario)
            # The transport profile: every process compares it with every other's, across the
            # hosts (the controllers on B heard the shaper on A), and none disagrees.
            all_logs = "".join(open(logs[n]).read() for n in logs)
            check("agrees with shaper on host" in open(logs["B"]).read(),
                  "the controllers on host B compared their transport profile with the shaper's")
            check("transport profile disagrees" not in all_logs,
                  "no process's transport profile disagrees with another's")
            if secure:
                for n, _, _ in hosts:
                    cfg = os.path.join(work, n, "dds", "cyclone-security-" +
                                       ("console" if n == "A" else f"monitor.{n}") + ".xml")
                    check(os.path.exists(cfg), f"host {n}'s launcher ran with its identity "
                          f"({os.path.basename(cfg)})")
        finally:
            check_clean(lab, pids, shm_before)


def link_cut():
    """onboard.yaml (secured) in real time with host B cut off for CUT_S, then back."""
    cut_s, scenario_file = CUT_S, "cut.txt"
    deployment = os.path.join(SOURCE, "deploy", "deployments", "onboard.yaml")
    scenario = os.path.join(HERE, "scenarios", scenario_file)
    hosts, _ = hosts_of(deployment)
    lab = netns_lab.Lab(hosts)
    shm_before = set(os.listdir("/dev/shm"))
    cut = {}

    def cut_link_b(logs):
        console_log = logs["A"]
        deadline = time.monotonic() + RUN_TIMEOUT_S
        while time.monotonic() < deadline:
            text = open(console_log).read()
            if "goal 2 '3.0 hold'" in text:  # the plant has reached 3 s
                break
            if "FAILED" in text:
                return
            time.sleep(0.02)
        time.sleep(CUT_AFTER_S)
        lab.link("B", "down")
        cut["down"] = time.monotonic()
        time.sleep(cut_s)
        lab.link("B", "up")
        cut["up"] = time.monotonic()
        print(f"link of B down for {cut['up'] - cut['down']:.3f} s", flush=True)

    with tempfile.TemporaryDirectory(prefix="bolter-multihost-") as work:
        pids = []
        try:
            lab.up()
            pki = make_pki(work)  # onboard.yaml is secured
            sniff_log = os.path.join(work, "sniff.log")
            sn = lab.start_sniffer(sniff_log)
            # Without C's recorder: the loop's bounds below were set for the secured hosts'
            # processes alone on two cores (onboard_intruder checks the recording).
            logs = run_hosts(lab, deployment, scenario, work, during=cut_link_b,
                             extra=["--pki", pki, "--no-record"])
            frames = lab.stop_sniffer(sn, sniff_log)
            for n in logs:
                pids += started_pids(logs[n])
            check("down" in cut, "the link of host B was cut while the loop ran")
            check(frames == [], f"no multicast frame crossed the bridge ({frames[:5]})")
            plant_log = open(logs["C"]).read()
            m = re.search(r"SUMMARY plant_emulator .*", plant_log)
            check(m is not None, "the plant emulator printed its SUMMARY")
            summary = m.group(0)
            rate = float(re.search(r"ticks_per_s=([0-9.]+)", summary).group(1))
            min_held = int(MIN_HELD_SHARE * rate * cut_s)
            per_joint = re.search(r"plant_emulator: per joint:.*", plant_log)
            check(per_joint is not None, "the plant emulator printed its per-joint counters")
            per_joint = per_joint.group(0)
            rec = read_csv(os.path.join(work, "C", "plant.csv"))
            if os.environ.get("BOLTER_KEEP_TEST_DIR"):
                shutil.copytree(work, work + "-kept", symlinks=True)
                print(f"kept {work}-kept", flush=True)
            held_flag, timeout_flag = 4, 8  # JOINT_VALVE_HELD, JOINT_COMMAND_TIMEOUT (bolter.idl)
            for j in range(1, 7):
                jm = re.search(rf"j{j}:late=\d+,missing=(\d+),invalid=\d+,timeout_ticks=(\d+)",
                               per_joint)
                check(jm is not None, f"joint {j}'s counters are in the SUMMARY")
                missing, timeouts = int(jm.group(1)), int(jm.group(2))
                check(timeouts >= min_held and missing >= min_held,
                      f"joint {j}: the emulator counted the cut (missing={missing}, "
                      f"timeout_ticks={timeouts} >= {min_held} = {MIN_HELD_SHARE:g} x "
                      f"{rate:.0f} ticks/s x {cut_s:g} s)")
                f = rec[f"f{j}"]
                q = rec[f"q{j}"]
                held = [k for k, fk in enumerate(f)
                        if int(fk) & held_flag and int(fk) & timeout_flag]
                check(len(held) >= min_held,
                      f"joint {j}: valve held on command timeout for {len(held)} ticks")
                # The longest stretch of held ticks: the cut; the joint must not move in it.
                runs, start = [], held[0]
                for a, b in zip(held, held[1:] + [None]):
                    if b != a + 1:
                        runs.append((start, a))
                        start = b
                k0, k1 = max(runs, key=lambda r: r[1] - r[0])
                n_held = k1 - k0 + 1
                # A joint still moving when its valve is centred coasts to rest first.
                settled = min(k0 + HOLD_SETTLE_TICKS, k1)
                drift = max(q[settled:k1 + 1]) - min(q[settled:k1 + 1])
                v = rec[f"v{j}"]
                check(min_held <= n_held <= (cut_s + CUT_MARGIN_S) / SAMPLE_TIME_S
                      and drift < HELD_DRIFT_M,
                      f"joint {j}: held {n_held} ticks in one stretch (the cut; speed "
                      f"{abs(v[k0]) * 1e3:.2f} mm/s when it began), moved {drift * 1e3:.3f} mm "
                      f"after its first {HOLD_SETTLE_TICKS} ticks (< {HELD_DRIFT_M * 1e3:g} mm)")
            # After the link is back the loop answers again: the move after the cut is followed.
            moves = scenario_targets(scenario)
            check_loop(rec, scenario, final_error_fraction=REALTIME_FINAL_ERROR_FRACTION)
            check(len(moves) == 2, "the scenario has a move after the cut")
        finally:
            check_clean(lab, pids, shm_before)
