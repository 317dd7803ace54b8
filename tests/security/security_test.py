#!/usr/bin/env python3
"""DDS Security of a deployment: security_test.py BUILD_DIR CASE (inside tools/bolter-isolated).

A PKI is made with tools/security/bolter-pki.sh --test-intruders; bolter-launch runs a secured
deployment in real time (tests/security/deployments) while bolter-intruder instances attack it:
writing goals the planner would accept and log (ids from 1000) and out-of-range valve commands
the plant emulator would count as invalid. Cases:

  secure_cyclone / secure_fast   the secured loop works, and no intruder gets a goal or a valve
                                 command accepted: no security at all (both vendors), a rogue CA's
                                 identity with forged permissions, our CA's intruder identity
                                 whose grant may only subscribe, the shaper's identity (granted
                                 references, not goals or valve commands)
  open_control                   the same intruder against the deployment without security does
                                 get through (so the observables above can fail)
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

BUILD = os.path.abspath(sys.argv[1]) if len(sys.argv) > 1 else ""
CASE = sys.argv[2] if len(sys.argv) > 2 else ""
HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.dirname(os.path.dirname(HERE))
LAUNCH = os.path.join(BUILD, "tools", "launcher", "bolter-launch")
INTRUDER = os.path.join(BUILD, "tests", "security", "bolter-intruder")
PKI_TOOL = os.path.join(SOURCE, "tools", "security", "bolter-pki.sh")
SCENARIO = os.path.join(HERE, "scenarios", "move.txt")
RUN_TIMEOUT_S = 150
ATTACK_S = 2.5
FIRST_INTRUDER_GOAL = 1000


def fail(msg):
    print(f"FAIL: {msg}", flush=True)
    sys.exit(1)


def check(cond, msg):
    if not cond:
        fail(msg)
    print(f"ok: {msg}", flush=True)


def make_pki(work):
    pki = os.path.join(work, "pki")
    r = subprocess.run([PKI_TOOL, "--out", pki, "--test-intruders"], capture_output=True,
                       text=True)
    check(r.returncode == 0, f"bolter-pki.sh made the PKI ({r.stderr.strip()[-300:]})")
    return pki


def intruder_configs(run_dir, pki, work):
    """DDS files for the intruders, derived from the console's generated ones (same network)."""
    dds = os.path.join(run_dir, "dds")
    cyc_net = "file://" + os.path.join(dds, "cyclone.xml")
    fast_console = open(os.path.join(dds, "fast-console.xml")).read()
    cyc_console = open(os.path.join(dds, "cyclone-security-console.xml")).read()
    rogue = os.path.join(pki, "rogue")

    def variant(text, ca, ident_dir, perm_dir, ident="intruder"):
        text = text.replace(os.path.join(pki, "identities", "console_"),
                            os.path.join(ident_dir, "identities", f"{ident}_"))
        text = text.replace(os.path.join(pki, "ca_cert.pem"), os.path.join(ca, "ca_cert.pem"))
        for f in ("governance-encrypt.p7s", "permissions.p7s"):
            text = text.replace(os.path.join(pki, f), os.path.join(perm_dir, f))
        return text

    out = {}
    for name, (ca, ident, perm, who) in {"rogue": (rogue, rogue, rogue, "intruder"),
                                         "no_grant": (pki, pki, pki, "intruder"),
                                         "shaper": (pki, pki, pki, "shaper")}.items():
        fast = os.path.join(work, f"fast-{name}.xml")
        open(fast, "w").write(variant(fast_console, ca, ident, perm, who))
        cyc = os.path.join(work, f"cyclone-{name}.xml")
        open(cyc, "w").write(variant(cyc_console, ca, ident, perm, who))
        out[name] = {"FASTRTPS_DEFAULT_PROFILES_FILE": fast,
                     "CYCLONEDDS_URI": cyc_net + ",file://" + cyc}
    # No security at all: the network files alone.
    plain_fast = os.path.join(work, "fast-plain.xml")
    text = re.sub(r"\s*<propertiesPolicy>.*</propertiesPolicy>", "", fast_console, flags=re.S)
    open(plain_fast, "w").write(text)
    out["plain"] = {"FASTRTPS_DEFAULT_PROFILES_FILE": plain_fast, "CYCLONEDDS_URI": cyc_net}
    return out


def wait_for(log, pattern, proc, timeout=RUN_TIMEOUT_S):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        text = open(log).read()
        if re.search(pattern, text):
            return True
        if proc.poll() is not None:
            return False
        time.sleep(0.05)
    return False


def run_attack(deployment, pki, work, intruders):
    """Launches the deployment; once ready, runs the intruders [(label, vendor, env_name)]."""
    run_dir = os.path.join(work, "run")
    log = os.path.join(work, "launch.log")
    argv = [LAUNCH, deployment, "--run-dir", run_dir, "--scenario", SCENARIO]
    if pki:
        argv += ["--pki", pki]
    with open(log, "w") as f:
        launcher = subprocess.Popen(argv, stdout=f, stderr=subprocess.STDOUT,
                                    start_new_session=True)
    results = {}
    try:
        ready = wait_for(log, r"all \d+ processes ready", launcher)
        if ready:
            configs = intruder_configs(run_dir, pki, work) if pki else {}
            procs = []
            for label, vendor, cfg in intruders:
                env = dict(os.environ, BOLTER_DDS_VENDOR=vendor, BOLTER_DDS_DOMAIN="0")
                if cfg:
                    env.update(configs[cfg])
                p = subprocess.Popen([INTRUDER, "--seconds", str(ATTACK_S)], env=env,
                                     stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
                procs.append((label, p))
            for label, p in procs:
                out, _ = p.communicate(timeout=60)
                results[label] = out
                print(f"----- intruder {label} -----\n{out}")
        code = launcher.wait(timeout=RUN_TIMEOUT_S)
    finally:
        if launcher.poll() is None:
            os.killpg(launcher.pid, 9)
            launcher.wait()
    text = open(log).read()
    print(f"----- bolter-launch (exit {launcher.returncode}) -----\n{text}")
    check(ready, "every process of the deployment was ready")
    return code, text, results


def plant_invalid(text):
    m = re.search(r"SUMMARY plant_emulator .* invalid=(\d+) ", text)
    check(m is not None, "the plant emulator printed its SUMMARY")
    return int(m.group(1))


def intruder_goals_seen(text):
    return sorted({int(g) for g in re.findall(r"bolter-planner: goal (\d+) ", text)
                   if int(g) >= FIRST_INTRUDER_GOAL})


def secure(vendor):
    other = "fast" if vendor == "cyclone" else "cyclone"
    deployment = os.path.join(HERE, "deployments", f"secure-{vendor}.yaml")
    with tempfile.TemporaryDirectory(prefix="bolter-security-") as work:
        pki = make_pki(work)
        intruders = [("plain-" + vendor, vendor, "plain"), ("plain-" + other, other, "plain"),
                     ("rogue-ca", vendor, "rogue"),
                     ("valid-identity-no-grant", vendor, "no_grant"),
                     ("shaper-identity", vendor, "shaper")]
        code, text, results = run_attack(deployment, pki, work, intruders)
        check(code == 0, f"the secured deployment on {vendor} ran its scenario (exit {code})")
        check(re.search(r"goal 1 '.*': accepted", text) is not None,
              "the operator's (console identity's) goal was accepted")
        check(len(results) == len(intruders), "every intruder ran")
        for label, out in results.items():
            check("SUMMARY intruder" in out, f"intruder {label} reported")
            wrote = re.search(r"goals=(\d+)", out)
            if label in ("valid-identity-no-grant", "shaper-identity"):
                # Access control refuses the writers locally: the intruder's grant may only
                # subscribe; the shaper's may publish references but no goal or valve command.
                check("goal_writer=refused" in out and "command_writer=refused" in out,
                      f"{label}: its own participant refused both writers")
            else:
                check(wrote is not None and int(wrote.group(1)) > 0,
                      f"{label}: wrote goals and valve commands")
                check("goal_readers=0" in out and "command_readers=0" in out,
                      f"{label}: matched no reader")
        check(intruder_goals_seen(text) == [], f"the planner saw no intruder goal "
              f"({intruder_goals_seen(text)[:5]})")
        check(re.search(r"goals 1 accepted / 0 rejected", text) is not None,
              "the planner accepted exactly the operator's one goal")
        check(plant_invalid(text) == 0, "the plant emulator received no intruder valve command")


def open_control():
    deployment = os.path.join(HERE, "deployments", "open-cyclone.yaml")
    with tempfile.TemporaryDirectory(prefix="bolter-security-") as work:
        code, text, results = run_attack(deployment, None, work,
                                         [("plain-cyclone", "cyclone", None),
                                          ("plain-fast", "fast", None)])
        seen = intruder_goals_seen(text)
        check(len(seen) > 0, f"without security the planner accepted intruder goals ({seen[:5]})")
        check(plant_invalid(text) > 0, "without security the plant received intruder commands")
        for label, out in results.items():
            check(re.search(r"goal_readers=[1-9]", out) is not None,
                  f"{label}: matched the planner")


def main():
    for f in (LAUNCH, INTRUDER):
        if not os.access(f, os.X_OK):
            fail(f"{f} is not built")
    if os.environ.get("BOLTER_ISOLATED_NETNS") != "1":
        fail("run inside tools/bolter-isolated (ctest does)")
    cases = {"secure_cyclone": lambda: secure("cyclone"), "secure_fast": lambda: secure("fast"),
             "open_control": open_control}
    if CASE not in cases:
        fail(f"unknown case '{CASE}' (cases: {', '.join(cases)})")
    cases[CASE]()
    print(f"PASS {CASE}")


if __name__ == "__main__":
    main()
