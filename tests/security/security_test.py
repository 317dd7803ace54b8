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
  cross_vendor                   secured across vendors: where the handshake fails (exactly the
                                 pairs predicted from the certificates), and a deployment whose
                                 vendor split avoids those pairs working
  open_control                   the same intruder against the deployment without security does
                                 get through (so the observables above can fail)
  two_booms                      both booms secured, each with its boom's identities: the loop
                                 works, and a left-boom controller's identity can neither command
                                 nor read the right boom (its own boom's valve commands, the
                                 control, do reach the left plant)
"""
import base64
import hashlib
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

try:
    import yaml  # python3-yaml
except ImportError:
    sys.exit("FAIL: python3-yaml is missing (apt-get install python3-yaml)")

BUILD = os.path.abspath(sys.argv[1]) if len(sys.argv) > 1 else ""
CASE = sys.argv[2] if len(sys.argv) > 2 else ""
HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.dirname(os.path.dirname(HERE))
LAUNCH = os.path.join(BUILD, "tools", "launcher", "bolter-launch")
INTRUDER = os.path.join(BUILD, "tests", "security", "bolter-intruder")
PAIR = os.path.join(BUILD, "tests", "security", "bolter-goal-pair")
PAIR_S = 6.0  # secure discovery and handshake take ~0.5 s; failed ones retry every second
PKI_TOOL = os.path.join(SOURCE, "tools", "security", "bolter-pki.sh")
SCENARIO = os.path.join(HERE, "scenarios", "move.txt")
RUN_TIMEOUT_S = 150
# Long enough for a discovery that missed Fast DDS's initial announcements (the next comes
# after its 3 s announcement period) and well inside the scenario's run (move.txt ends at 6 s).
ATTACK_S = 4.5
FIRST_INTRUDER_GOAL = 1000


def fail(msg):
    print(f"FAIL: {msg}", flush=True)
    sys.exit(1)


def check(cond, msg):
    if not cond:
        fail(msg)
    print(f"ok: {msg}", flush=True)


def make_pki(work, arms=None):
    pki = os.path.join(work, "pki")
    r = subprocess.run([PKI_TOOL, "--out", pki, "--test-intruders"] +
                       (["--arms", " ".join(arms)] if arms else []), capture_output=True,
                       text=True)
    check(r.returncode == 0, f"bolter-pki.sh made the PKI ({r.stderr.strip()[-300:]})")
    return pki


def intruder_configs(run_dir, pki, work, wanted=()):
    """DDS files for the intruders, derived from the console's generated ones (same network):
    a rogue CA's identity, ours without a grant, the shaper's, no security at all, and each name
    in `wanted` that is one of the PKI's identities (it has a certificate there)."""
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
    chosen = {"rogue": (rogue, rogue, rogue, "intruder"),
              "no_grant": (pki, pki, pki, "intruder"), "shaper": (pki, pki, pki, "shaper")}
    chosen.update({who: (pki, pki, pki, who) for who in wanted if who not in chosen and
                   os.path.exists(os.path.join(pki, "identities", f"{who}_cert.pem"))})
    for name, (ca, ident, perm, who) in chosen.items():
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


def run_attack(deployment, pki, work, intruders, scenario=SCENARIO):
    """Launches the deployment; once ready, runs the intruders [(label, vendor, env_name[,
    extra intruder arguments])]; env_name None: no DDS files, else a key of intruder_configs
    (an identity's name gets that identity)."""
    run_dir = os.path.join(work, "run")
    log = os.path.join(work, "launch.log")
    argv = [LAUNCH, deployment, "--run-dir", run_dir, "--scenario", scenario]
    if pki:
        argv += ["--pki", pki]
    with open(log, "w") as f:
        launcher = subprocess.Popen(argv, stdout=f, stderr=subprocess.STDOUT,
                                    start_new_session=True)
    results = {}
    try:
        ready = wait_for(log, r"all \d+ processes ready", launcher)
        if not intruders:
            ready = ready or None  # the caller judges readiness
        if ready:
            configs = intruder_configs(run_dir, pki, work, [i[2] for i in intruders]) if pki else {}
            procs = []
            for label, vendor, cfg, *extra in intruders:
                env = dict(os.environ, BOLTER_DDS_VENDOR=vendor, BOLTER_DDS_DOMAIN="0")
                if cfg:
                    env.update(configs[cfg])
                p = subprocess.Popen([INTRUDER, "--seconds", str(ATTACK_S)] + (extra[0] if extra
                                                                              else []), env=env,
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
    if ready is not None:
        check(ready, "every process of the deployment was ready")
    return code, text, results


def plant_counter(text, arm=None, counter="invalid"):
    """A counter of the plant emulator's SUMMARY (of the plant of `arm`, if given)."""
    prefix = re.escape(f"[{arm}.plant_emulator] ") if arm else ""
    m = re.search(prefix + rf"SUMMARY plant_emulator .* {counter}=(\d+) ", text)
    check(m is not None, f"the plant emulator{' of the ' + arm + ' boom' if arm else ''} "
          "printed its SUMMARY")
    return int(m.group(1))


def intruder_goals_seen(text):
    return sorted({int(g) for g in re.findall(r"bolter-planner: info: goal (\d+) ", text)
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
                check("state_writers=0 states=0" in out,
                      f"{label}: its joint-state reader matched no writer, received nothing")
        check(intruder_goals_seen(text) == [], f"the planner saw no intruder goal "
              f"({intruder_goals_seen(text)[:5]})")
        check(re.search(r"goals 1 accepted / 0 rejected", text) is not None,
              "the planner accepted exactly the operator's one goal")
        check(plant_counter(text) == 0, "the plant emulator received no intruder valve command")


def open_control():
    deployment = os.path.join(HERE, "deployments", "open-cyclone.yaml")
    with tempfile.TemporaryDirectory(prefix="bolter-security-") as work:
        code, text, results = run_attack(deployment, None, work,
                                         [("plain-cyclone", "cyclone", None),
                                          ("plain-fast", "fast", None)])
        seen = intruder_goals_seen(text)
        check(len(seen) > 0, f"without security the planner accepted intruder goals ({seen[:5]})")
        check(plant_counter(text) > 0, "without security the plant received intruder commands")
        for label, out in results.items():
            summary = next((l for l in out.splitlines() if l.startswith("SUMMARY")), "none")
            check(re.search(r"goal_readers=[1-9]", out) is not None,
                  f"{label}: matched the planner ({summary})")
            check(re.search(r"state_writers=[1-9]\d* states=[1-9]", out) is not None,
                  f"{label}: read the plant's joint states ({summary})")


def two_booms():
    deployment = os.path.join(HERE, "deployments", "secure-two-booms.yaml")
    scenario = os.path.join(HERE, "scenarios", "two-booms.txt")
    spy = "left.joint_controller.1"
    with tempfile.TemporaryDirectory(prefix="bolter-security-") as work:
        pki = make_pki(work, ["right", "left"])
        # The left boom's first controller, its own identity: on the right boom's topics, and on
        # its own boom's (valve commands only: the control, which its grant allows).
        intruders = [("left-identity-on-right", "cyclone", spy, ["--arm", "right"]),
                     ("left-identity-on-left", "cyclone", spy, ["--arm", "left", "--no-goals"])]
        code, text, results = run_attack(deployment, pki, work, intruders, scenario)
        check(code == 0, f"the secured two-boom deployment ran its scenario (exit {code})")
        for arm in ("right", "left"):
            check(re.search(rf"goal \d+ '[^'\n]* {arm}: move [^'\n]*': accepted", text) is not None,
                  f"the operator's goal to the {arm} boom was accepted")
        check(len(results) == len(intruders), "every intruder ran")
        on_right, on_left = results["left-identity-on-right"], results["left-identity-on-left"]
        check("goal_writer=refused" in on_right and "command_writer=refused" in on_right and
              "state_reader=refused" in on_right,
              "a left-boom identity may neither command nor read the right boom: its own "
              "participant refused the goal and valve-command writers and the state reader")
        check(re.search(r"command_writer=created command_readers=[1-9]\d* commands=[1-9]",
                        on_left) is not None,
              "the same identity wrote valve commands on its own boom, matched by its plant")
        # The intruder's commands carry its own ticks: the plant counts one as invalid (spool 5)
        # or, first, as for another tick than the one it waits for. (The right plant's counts
        # prove nothing: its resends give it commands for other ticks too. There the writer
        # was refused: nothing was sent.)
        got = plant_counter(text, "left") + plant_counter(text, "left", "other_tick")
        check(got > 0, f"the left boom's plant received them ({got} counted as invalid or for "
              "another tick)")


def der_items(data, pos, end):
    """(tag, start, content_start, end) of each DER item in data[pos:end]."""
    items = []
    while pos < end:
        tag, length, head = data[pos], data[pos + 1], 2
        if length & 0x80:
            n = length & 0x7F
            length, head = int.from_bytes(data[pos + 2:pos + 2 + n], "big"), 2 + n
        items.append((tag, pos, pos + head, pos + head + length))
        pos += head + length
    return items


def guid_prefix(cert_pem):
    """The first 6 bytes of the participant GUID both vendors derive under DDS Security:
    0x80 | (SHA-256 of the DER subject name >> 1), as tools/security/README.md explains."""
    body = "".join(l for l in open(cert_pem) if not l.startswith("-----"))
    der = base64.b64decode(body)
    cert = der_items(der, 0, len(der))[0]
    tbs = der_items(der, cert[2], cert[3])[0]
    fields = der_items(der, tbs[2], tbs[3])
    if fields[0][0] == 0xA0:  # [0] version
        fields = fields[1:]
    subject = fields[4]  # serial, signature algorithm, issuer, validity, subject
    h = hashlib.sha256(der[subject[1]:subject[3]]).digest()
    return ((int.from_bytes(h[:6], "big") >> 1) | (1 << 47)).to_bytes(6, "big").hex()


def vendors_of(deployment):
    """{process name: vendor} of a single-host deployment file (the launcher is console)."""
    d = yaml.safe_load(open(deployment))
    out = {"console": d.get("vendor", "cyclone")}
    for p in d["processes"]:
        v = p.get("vendor", d.get("vendor", "cyclone"))
        for j in p.get("joints", [None]):
            out[p["name"].replace("{joint}", str(j))] = v
    return out


def cross_vendor():
    with tempfile.TemporaryDirectory(prefix="bolter-security-") as work:
        pki = make_pki(work)
        prefix = {os.path.basename(f)[:-len("_cert.pem")]: guid_prefix(os.path.join(
            pki, "identities", f)) for f in os.listdir(os.path.join(pki, "identities"))
            if f.endswith("_cert.pem")}
        for name in sorted(prefix, key=prefix.get):
            print(f"guid prefix {prefix[name]} {name}")

        # 1. The vendor split of deploy/deployments/mixed.yaml: Fast initiates (lower GUID)
        # towards some Cyclone participants, whose handshakes fail: never ready.
        deployment = os.path.join(HERE, "deployments", "secure-mixed.yaml")
        vendors = vendors_of(deployment)
        cyc = [n for n, v in vendors.items() if v == "cyclone"]
        fast = [n for n, v in vendors.items() if v == "fast"]
        predicted = {(c, f) for c in cyc for f in fast if prefix[f] < prefix[c]}
        check(predicted, f"the mixed split has Fast-initiated pairs ({len(predicted)} of "
              f"{len(cyc) * len(fast)})")
        code, text, _ = run_attack(deployment, pki, work, [])
        check(code == 1 and "not ready after" in text,
              "the secured mixed deployment does not become ready")
        asn1 = "Begin handshake reply failed: Failed to convert octet sequence to ASN1 integer"
        check(asn1 in text, f"Cyclone logged '{asn1}'")

        # 2. One pair, the same two identities in both vendor assignments: console writes goals,
        # planner reads them. It works exactly when the Cyclone one has the lower GUID.
        check(prefix["console"] < prefix["planner"],
              f"premise: console's GUID prefix {prefix['console']} < planner's {prefix['planner']}")
        dds = os.path.join(work, "run", "dds")
        for writer_vendor, expect in (("cyclone", True), ("fast", False)):
            reader_vendor = "fast" if writer_vendor == "cyclone" else "cyclone"
            procs = {}
            for role, ident, vendor in (("reader", "planner", reader_vendor),
                                        ("writer", "console", writer_vendor)):
                env = dict(os.environ, BOLTER_DDS_VENDOR=vendor, BOLTER_DDS_DOMAIN="0",
                           FASTRTPS_DEFAULT_PROFILES_FILE=os.path.join(dds, f"fast-{ident}.xml"),
                           CYCLONEDDS_URI="file://" + os.path.join(dds, "cyclone.xml") +
                           ",file://" + os.path.join(dds, f"cyclone-security-{ident}.xml"))
                procs[role] = subprocess.Popen([PAIR, "--role", role, "--seconds",
                                                str(PAIR_S)], env=env, stdout=subprocess.PIPE,
                                               stderr=subprocess.STDOUT, text=True)
            out = {r: p.communicate(timeout=60)[0] for r, p in procs.items()}
            print(f"----- pair {writer_vendor} console -> {reader_vendor} planner -----\n"
                  f"{out['writer']}{out['reader']}")
            got = re.search(r"role=reader .* samples=(\d+)", out["reader"])
            received = int(got.group(1)) if got else -1
            initiator = writer_vendor if prefix["console"] < prefix["planner"] else reader_vendor
            if expect:
                check(received > 0, f"secured {writer_vendor} console -> {reader_vendor} planner "
                      f"({initiator} initiates): {received} goals delivered")
            else:
                cyclone_role = "reader" if reader_vendor == "cyclone" else "writer"
                check(received == 0 and asn1 in out[cyclone_role],
                      f"secured {writer_vendor} console -> {reader_vendor} planner "
                      f"({initiator} initiates): nothing delivered, Cyclone logs '{asn1}'")

        # 3. A split where every Cyclone participant has the lower GUID works end to end.
        deployment = os.path.join(HERE, "deployments", "secure-mixed-ordered.yaml")
        vendors = vendors_of(deployment)
        cyc = [n for n, v in vendors.items() if v == "cyclone"]
        fast = [n for n, v in vendors.items() if v == "fast"]
        check(max(prefix[c] for c in cyc) < min(prefix[f] for f in fast),
              "in the ordered split every Cyclone GUID is below every Fast GUID")
        work2 = os.path.join(work, "ordered")
        os.makedirs(work2)
        code, text, _ = run_attack(deployment, pki, work2, [])
        check(code == 0, f"the secured ordered mixed deployment ran its scenario (exit {code})")
        check(re.search(r"goal 1 '.*': accepted", text) is not None,
              "its operator goal was accepted across vendors")


def main():
    for f in (LAUNCH, INTRUDER, PAIR):
        if not os.access(f, os.X_OK):
            fail(f"{f} is not built")
    if os.environ.get("BOLTER_ISOLATED_NETNS") != "1":
        fail("run inside tools/bolter-isolated (ctest does)")
    cases = {"secure_cyclone": lambda: secure("cyclone"), "secure_fast": lambda: secure("fast"),
             "open_control": open_control, "cross_vendor": cross_vendor, "two_booms": two_booms}
    if CASE not in cases:
        fail(f"unknown case '{CASE}' (cases: {', '.join(cases)})")
    cases[CASE]()
    print(f"PASS {CASE}")


if __name__ == "__main__":
    main()
