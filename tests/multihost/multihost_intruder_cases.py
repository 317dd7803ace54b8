"""The security cases across hosts: an intruder on the bridge against the unsecured and the
secured deployments (lockstep and the shipped real-time onboard.yaml), and --host on the wrong
computer or without its identity."""
import os
import re
import shutil
import tempfile
import time

import netns_lab
from multihost_common import (
    HERE,
    SOURCE,
    LAUNCH,
    INTRUDER,
    INTRUDER_ADDRESS,
    INTRUDER_S,
    REALTIME_INTRUDER_S,
    MIN_PROGRESS,
    RUN_TIMEOUT_S,
    OVERSHOOT_FRACTION,
    check,
    hosts_of,
    read_csv,
    scenario_targets,
    started_pids,
    run_hosts,
    host_recording,
    topic_writers,
    overshoot_fraction,
    check_clean,
    make_pki,
)


def intruder_env(work, hosts, domain):
    """Cyclone DDS without identity, unicast to every host of the deployment, on D's eth0."""
    cfg = os.path.join(work, "intruder-cyclone.xml")
    peers = "".join(f'<Peer address="{a}"/>' for _, a, _ in hosts)
    open(cfg, "w").write(
        '<CycloneDDS xmlns="https://cdds.io/config"><Domain id="any"><General>'
        '<Interfaces><NetworkInterface name="eth0"/></Interfaces>'
        '<AllowMulticast>false</AllowMulticast></General><Discovery>'
        '<ParticipantIndex>auto</ParticipantIndex>'
        f'<MaxAutoParticipantIndex>31</MaxAutoParticipantIndex><Peers>{peers}'
        '</Peers></Discovery></Domain></CycloneDDS>')
    return dict(os.environ, BOLTER_DDS_VENDOR="cyclone", BOLTER_DDS_DOMAIN=str(domain),
                CYCLONEDDS_URI="file://" + cfg)


def intruder_after_ready(lab, work, env, started, seconds=INTRUDER_S):
    """A `during` for run_hosts: starts the intruder on D once every host is ready (a
    participant announces itself when it starts and then only every 30 s, so it comes last)."""
    def start(logs):
        deadline = time.monotonic() + RUN_TIMEOUT_S
        while time.monotonic() < deadline:
            if all("processes ready" in open(logs[n]).read() for n in logs):
                break
            time.sleep(0.01)
        started["t"] = time.monotonic()
        started["p"] = lab.start("D", [INTRUDER, "--seconds", str(seconds)],
                                 os.path.join(work, "intruder.log"), env=env)
    return start


def network_intruder():
    """A fourth computer D on the same bridge, not in the deployment, runs bolter-intruder
    (Cyclone, no identity, unicast to A, B and C) during the whole run: against the unsecured
    deployment its goals are accepted (the control), against the secured one nothing of it is."""
    scenario = os.path.join(HERE, "scenarios", "move.txt")
    for secure in (False, True):
        name = "lockstep-cyclone-secure.yaml" if secure else "lockstep-cyclone.yaml"
        deployment = os.path.join(HERE, "deployments", name)
        hosts, d = hosts_of(deployment)
        lab = netns_lab.Lab(hosts + [("D", INTRUDER_ADDRESS, "eth0")])
        shm_before = set(os.listdir("/dev/shm"))
        with tempfile.TemporaryDirectory(prefix="bolter-multihost-") as work:
            pids = []
            try:
                lab.up()
                env = intruder_env(work, hosts, d["domain"])
                started = {}
                start_intruder = intruder_after_ready(lab, work, env, started)
                extra = ["--pki", make_pki(work)] if secure else []
                logs = run_hosts(lab, deployment, scenario, work, extra=extra,
                                 expect_ok=secure, during=start_intruder)
                for n in logs:
                    pids += started_pids(logs[n])
                a_log = open(logs["A"]).read()
                m = re.search(r"goals (\d+) accepted / (\d+) rejected", a_log)
                check(m is not None, "the planner reported its goal counters")
                check("p" in started, "the intruder ran during the run")
                started["p"].wait(timeout=INTRUDER_S + 30)
                intruder_log = open(os.path.join(work, "intruder.log")).read()
                print(intruder_log)
                accepted = int(m.group(1))
                if secure:
                    check(accepted == 1, f"secured: the planner accepted only the operator's "
                          f"goal ({accepted})")
                    summary = re.search(r"SUMMARY plant_emulator .* invalid=(\d+) ",
                                        open(logs["C"]).read())
                    check(summary is not None and int(summary.group(1)) == 0,
                          "secured: the plant received no intruder valve command")
                    check("goal_readers=0" in intruder_log and "command_readers=0" in
                          intruder_log, "secured: the intruder never matched a reader")
                else:
                    # Unsecured, the intruder's goals reach the planner, which judges them:
                    # command authority (the operator's, taken with its goal) rejects those
                    # that come while the operator holds it, and accepts any after it lapsed.
                    judged = accepted + int(m.group(2))
                    check(judged > 1, f"unsecured: the planner received the intruder's goals "
                          f"too ({accepted} accepted, {m.group(2)} rejected)")
            finally:
                check_clean(lab, pids, shm_before)


def plant_per_joint_invalid(plant_log):
    """The emulator's per-joint count of valve commands it received and rejected as invalid."""
    per_joint = re.search(r"plant_emulator: per joint:.*", plant_log)
    check(per_joint is not None, "the plant emulator printed its per-joint counters")
    return [int(x) for x in re.findall(r"j\d:late=\d+,missing=\d+,invalid=(\d+)",
                                       per_joint.group(0))]


def onboard_intruder():
    """The shipped deploy/deployments/onboard.yaml in real time with a fourth computer D on the
    bridge: bolter-intruder without identity writes goals and out-of-range valve commands
    (spool 5, which the emulator counts as invalid and does not apply) for every joint and reads
    bolter/joint_state. The control is the unsecured onboard-mixed.yaml: there the emulator
    counts its commands for every joint and it receives the plant's states. Against onboard.yaml
    its writers and its reader match nothing, the emulator counts no invalid command, the
    planner accepts only the operator's goal and the joints go the way of the operator's move."""
    scenario = os.path.join(HERE, "scenarios", "attack.txt")
    for name, secure in (("onboard-mixed.yaml", False), ("onboard.yaml", True)):
        deployment = os.path.join(SOURCE, "deploy", "deployments", name)
        hosts, d = hosts_of(deployment)
        check(("security" in d) == secure, f"{name} is {'' if secure else 'un'}secured")
        lab = netns_lab.Lab(hosts + [("D", INTRUDER_ADDRESS, "eth0")])
        shm_before = set(os.listdir("/dev/shm"))
        t0 = time.monotonic()
        with tempfile.TemporaryDirectory(prefix="bolter-multihost-") as work:
            pids = []
            try:
                lab.up()
                started = {}
                start_intruder = intruder_after_ready(
                    lab, work, intruder_env(work, hosts, d["domain"]), started,
                    REALTIME_INTRUDER_S)
                extra = ["--pki", make_pki(work)] if secure else []
                logs = run_hosts(lab, deployment, scenario, work, extra=extra,
                                 expect_ok=secure, during=start_intruder)
                for n in logs:
                    pids += started_pids(logs[n])
                check("p" in started, "the intruder ran while every host was ready")
                started["p"].wait(timeout=REALTIME_INTRUDER_S + 30)
                intruder = open(os.path.join(work, "intruder.log")).read()
                print(intruder)
                m = re.search(r"SUMMARY intruder .*commands=(\d+) state_reader=created "
                              r"state_writers=(\d+) states=(\d+)", intruder)
                check(m is not None and int(m.group(1)) > 0,
                      f"{name}: the intruder wrote valve commands and had a joint-state reader")
                commands, state_writers, states = (int(x) for x in m.groups())
                invalid = plant_per_joint_invalid(open(logs["C"]).read())
                check(len(invalid) == 6, f"{name}: the emulator counted all six joints")
                if not secure:
                    check(all(n > 0 for n in invalid),
                          f"unsecured: the emulator received the intruder's valve commands for "
                          f"every joint (invalid per joint {invalid} of {commands} written)")
                    check(state_writers >= 1 and states > 0,
                          f"unsecured: the intruder read the joint states ({states} samples "
                          f"from {state_writers} writer(s))")
                    continue
                check("command_readers=0" in intruder and "goal_readers=0" in intruder,
                      "secured: the intruder's valve command and goal writers matched no reader")
                check(invalid == [0] * 6,
                      f"secured: the emulator received no intruder valve command ({invalid} "
                      f"invalid per joint, {commands} written)")
                check(state_writers == 0 and states == 0,
                      f"secured: the intruder's joint-state reader matched no writer and "
                      f"received nothing ({state_writers} writers, {states} samples)")
                # The recorder on C holds a grant to read every topic: it decrypts the states
                # the intruder could not read, and records no valve command of the intruder.
                bag = host_recording(work, "C")
                valve_writers = topic_writers(bag, "bolter/valve_command")
                state_writers_c = topic_writers(bag, "bolter/joint_state")
                goal_writers = topic_writers(bag, "bolter/goal")
                check(len(state_writers_c) == 1 and len(valve_writers) == 6
                      and len(goal_writers) == 1,
                      f"secured: the recording on C has the plant's states, the six "
                      f"controllers' valve commands and the operator's goal, nothing of the "
                      f"intruder ({len(state_writers_c)} state writer(s), {len(valve_writers)} "
                      f"valve command writers, {len(goal_writers)} goal writer(s))")
                a_log = open(logs["A"]).read()
                check(re.search(r"goals 1 accepted", a_log) is not None,
                      "secured: the planner accepted only the operator's goal")
                # The joints went the operator's way only. How close they get in the time is
                # the loop's business (the closed-loop tests); on this loaded machine the
                # secured real-time plant has run at 390-500 ticks/s with most rounds late.
                rec = read_csv(os.path.join(work, "C", "plant.csv"))
                (_, target), = scenario_targets(scenario)
                for j in range(6):
                    q = rec[f"q{j + 1}"]
                    step = target[j] - q[0]
                    progress = (q[-1] - q[0]) / step
                    over = overshoot_fraction(q, q[0], target[j])
                    check(progress >= MIN_PROGRESS and over < OVERSHOOT_FRACTION,
                          f"secured: joint {j + 1} moved {100 * progress:.0f} % of the way to "
                          f"the operator's target (>= {100 * MIN_PROGRESS:g} %), overshoot "
                          f"{100 * over:.1f} % (< {100 * OVERSHOOT_FRACTION:g} %)")
            finally:
                check_clean(lab, pids, shm_before)
                print(f"{name}: {time.monotonic() - t0:.1f} s", flush=True)


def wrong_host():
    deployment = os.path.join(SOURCE, "deploy", "deployments", "onboard.yaml")
    hosts, _ = hosts_of(deployment)
    lab = netns_lab.Lab(hosts)
    work = tempfile.TemporaryDirectory(prefix="bolter-multihost-")
    try:
        pki = make_pki(work.name)
        lab.up()
        r = lab.run("B", [LAUNCH, deployment, "--host", "D", "--check"])
        check(r.returncode == 2 and "unknown host 'D' (hosts: A, B, C)" in r.stderr,
              f"--host D: exit 2 naming the known hosts ({r.returncode}: {r.stderr.strip()})")
        r = lab.run("B", [LAUNCH, deployment, "--host", "A", "--check"])
        check(r.returncode == 2 and "address 10.77.0.1 is not assigned to interface 'eth0' here"
              in r.stderr,
              f"--host A on computer B: exit 2 ({r.returncode}: {r.stderr.strip()})")
        r = lab.run("B", [LAUNCH, deployment, "--host", "B", "--check", "--pki", pki])
        check(r.returncode == 0 and "host B: 6 processes" in r.stdout,
              f"--host B on computer B: valid ({r.returncode}: {r.stdout.strip()})")
        short = os.path.join(work.name, "pki-B")  # B's own identities only, as its bundle
        os.makedirs(os.path.join(short, "identities"))
        for f in ("ca_cert.pem", "governance-encrypt.p7s", "permissions.p7s"):
            shutil.copy(os.path.join(pki, f), short)
        for i in [f"joint_controller.{j}" for j in range(1, 7)] + ["monitor.B"]:
            for kind in ("cert", "key"):
                shutil.copy(os.path.join(pki, "identities", f"{i}_{kind}.pem"),
                            os.path.join(short, "identities"))
        r = lab.run("B", [LAUNCH, deployment, "--host", "B", "--check", "--pki", short])
        check(r.returncode == 0, f"--host B with only B's identities: valid ({r.returncode}: "
              f"{r.stderr.strip()})")
        os.remove(os.path.join(short, "identities", "monitor.B_key.pem"))
        r = lab.run("B", [LAUNCH, deployment, "--host", "B", "--check", "--pki", short])
        check(r.returncode == 2 and "monitor.B_key.pem is missing" in r.stderr,
              f"--host B without its launcher's key: exit 2 naming it ({r.returncode}: "
              f"{r.stderr.strip()})")
    finally:
        work.cleanup()
        left = lab.teardown()
        check(left == [], f"no network namespace left ({left})")
