#!/usr/bin/env python3
"""Crafted recordings: a recording from another machine is as safe to inspect, export, play and
check as a CSV file.

Each case rewrites a copy of the golden recording (tests/recorder/golden/cyclone.bag) with the
sqlite3 module: a stored deployment naming /bin/sh, a relative path out of the tree, an unknown
service, an argument writing outside the run directory, oversized and non-UTF-8 fields, a
malformed stored parameter file, a truncated file, malformed samples, receive times that
would overflow a span. For each one
`bolter-bag check` must exit 2 with a message naming the field, before anything is written or
started (a /bin/sh payload would create a sentinel file; the work directory must not even be
made), and `info`, `export`, `play` must start nothing and write nothing but the export the user
asked for. The crafted file itself must be unchanged afterwards (hash before and after).

usage: crafted_recordings.py BUILD_DIR SOURCE_DIR   (inside tools/bolter-isolated: play is DDS)
"""
import hashlib
import os
import shutil
import sqlite3
import struct
import subprocess
import sys
import tempfile

BUILD, SOURCE = sys.argv[1], sys.argv[2]
BAG = os.path.join(BUILD, "tools", "bag", "bolter-bag")
GOLDEN = os.path.join(SOURCE, "tests", "recorder", "golden", "cyclone.bag")
ROOT = tempfile.mkdtemp(prefix="bolter-crafted-")
SENTINEL = os.path.join(ROOT, "outside", "sentinel")
OUTSIDE = os.path.join(ROOT, "outside")
os.makedirs(OUTSIDE)
failures = []


def sha256(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def listing(top):
    out = set()
    for d, _, files in os.walk(top):
        for f in files:
            out.add(os.path.join(d, f))
    return out


def stored(db, role):
    return db.execute("SELECT content FROM files WHERE role = ?", (role,)).fetchone()[0]


def set_stored(db, role, content):
    db.execute("UPDATE files SET content = ? WHERE role = ?", (content, role))


def edit_deployment(fn):
    def apply(db):
        text = bytes(stored(db, "deployment")).decode()
        set_stored(db, "deployment", fn(text))
    return apply


def replace_once(old, new):
    def fn(text):
        assert old in text, old
        return text.replace(old, new, 1)
    return fn


def shell_payload(text):
    # The plant emulator entry runs a shell that would create the sentinel.
    return replace_once("service: bolter-plant-emulator\n    args: [--mode, \"{mode}\", --ticks, "
                        "\"{ticks}\", --breakpoints, \"{breakpoints}\"]",
                        "service: /bin/sh\n    args: [-c, \"touch " + SENTINEL + "\"]")(text)


def first_sample(db, topic):
    return db.execute("SELECT samples.id, data FROM samples JOIN topics ON topics.id = topic_id "
                      "WHERE topics.name = ? ORDER BY samples.id LIMIT 1", (topic,)).fetchone()


def set_sample(db, sample_id, data):
    db.execute("UPDATE samples SET data = ? WHERE id = ?", (data, sample_id))


def malformed_cdr(topic):
    def apply(db):
        sid, _ = first_sample(db, topic)
        # XCDR1 little endian, then a body far shorter than the type.
        set_sample(db, sid, b"\x00\x01\x00\x00\xff\xff\xff\xff")
    return apply


def forged_tick(db):
    sid, data = first_sample(db, "bolter/joint_state")
    data = bytearray(data)
    fmt = "<Q" if data[1] == 1 else ">Q"
    # JointState: joint (uint8), then SampleHeader {seq, stamp_ns, tick} 8-aligned: tick at body 24.
    struct.pack_into(fmt, data, 4 + 24, 1 << 40)
    set_sample(db, sid, bytes(data))


def pose_with_newline(db):
    for sid, data in db.execute("SELECT samples.id, data FROM samples JOIN topics ON topics.id = "
                                "topic_id WHERE topics.name = 'bolter/goal'").fetchall():
        data = bytes(data)
        needle = b"mid\x00"
        if needle in data:
            set_sample(db, sid, data.replace(needle, b"m\nd\x00", 1))
            return
    raise AssertionError("the golden recording holds no 'pose mid' goal")


def wal_header_with_shell(db):
    edit_deployment(shell_payload)(db)


def set_wal_header(path):
    # Bytes 18 and 19 of the SQLite header: file format versions, 2 = WAL.
    with open(path, "r+b") as f:
        f.seek(18)
        f.write(b"\x02\x02")


def opposite_receive_times(db):
    first, last = db.execute("SELECT min(id), max(id) FROM samples").fetchone()
    db.execute("UPDATE samples SET receive_ns = ? WHERE id = ?", (-(1 << 62), first))
    db.execute("UPDATE samples SET receive_ns = ? WHERE id = ?", (1 << 62, last))


def truncate(path):
    size = os.path.getsize(path)
    with open(path, "r+b") as f:
        f.truncate(size // 2)


# (name, how the copy is changed, what check's message must name)
CASES = [
    ("absolute-service", edit_deployment(shell_payload),
     "processes[0].service: '/bin/sh' is not a service a replay runs"),
    ("relative-service-escaping", edit_deployment(replace_once(
        "service: bolter-shaper", "service: ../../../../../../bin/sh")),
     "processes[3].service: '../../../../../../bin/sh' is not a service"),
    ("unknown-service", edit_deployment(replace_once("service: bolter-shaper",
                                                     "service: bolter-not-a-service")),
     "processes[3].service: 'bolter-not-a-service' is not a service"),
    ("argument-writing-outside", edit_deployment(replace_once(
        "args: [--quiet]", "args: [--quiet]\n  - name: plant2\n    service: bolter-plant-emulator"
        "\n    args: [--record, " + os.path.join(OUTSIDE, "plant.csv") + "]")),
     "(value of --record): '" + os.path.join(OUTSIDE, "plant.csv") + "' is a path outside the "
     "replay's run directory"),
    ("argument-escaping-run-dir", edit_deployment(replace_once(
        "args: [--quiet]", "args: [--quiet]\n  - name: plant2\n    service: bolter-plant-emulator"
        "\n    args: [--record, \"{run_dir}/../../escaped.csv\"]")),
     "(value of --record): '{run_dir}/../../escaped.csv': '..' is not a plain file"),
    ("unknown-option", edit_deployment(replace_once("args: [--quiet]",
                                                    "args: [--quiet, --dds-config, /etc/passwd]")),
     "processes[4] 'planner'.args[1]: '--dds-config' is not an option a replay passes"),
    ("record-dir-placeholder", edit_deployment(replace_once(
        "args: [--quiet]", "args: [--quiet]\n  - name: plant2\n    service: bolter-plant-emulator"
        "\n    args: [--record, \"{record_dir}/x.csv\"]")),
     "'{record_dir}/x.csv' is a path outside the replay's run directory"),
    ("process-name-with-path", edit_deployment(replace_once("name: shaper", "name: ../../shaper")),
     "processes[3].name: '../../shaper' is not a process name"),
    ("hosts-section", edit_deployment(replace_once(
        "processes:", "hosts: [{name: A, address: 10.0.0.1, interface: eth0, console: true}]\n"
        "processes:")),
     "hosts: not taken from a recording"),
    ("oversized-field", edit_deployment(replace_once("name: shaper", "name: " + "s" * 5000)),
     "processes[3].name: 5000 bytes (at most 256 accepted)"),
    ("oversized-deployment", edit_deployment(lambda t: t + "#" * (1 << 21) + "\n"),
     "content: 209"),
    ("non-utf8-deployment", lambda db: set_stored(db, "deployment", bytes(
        stored(db, "deployment")).replace(b"name: shaper", b"name: sh\xffper", 1)),
     "content: not UTF-8 text"),
    ("deeply-nested-deployment", edit_deployment(lambda t: t + "x: " + "[" * 5000 + "]" * 5000),
     "content: nested 5000 levels deep"),
    ("parameter-file-malformed-yaml", lambda db: set_stored(db, "params", b"defaults: [1, 2\n"),
     "stored parameter file 'deploy/params/joints.yaml'"),
    ("parameter-file-wrong-schema", lambda db: set_stored(db, "params",
                                                          b"defaults: {sample_time_s: -1}\n"),
     "stored parameter file 'deploy/params/joints.yaml'"),
    ("non-utf8-metadata", lambda db: db.execute(
        "UPDATE metadata SET value = ? WHERE key = 'mode'", (b"lock\xffstep\x1b[2J",)),
     "lockstep recordings only (this one is 'lock\\xffstep\\x1b[2J')"),
    ("truncated-sqlite", None, "truncated or corrupt"),
    ("wal-header-without-wal-file", wal_header_with_shell,
     "processes[0].service: '/bin/sh' is not a service a replay runs"),
    ("malformed-valve-command", malformed_cdr("bolter/valve_command"),
     "bolter/valve_command: sample"),
    ("malformed-joint-state", malformed_cdr("bolter/joint_state"),
     "bolter/joint_state: sample"),
    ("forged-tick", forged_tick, "bolter/joint_state: header.tick 1099511627776"),
    ("pose-name-with-newline", pose_with_newline, "pose_name: 'm\\x0ad' is not a pose name"),
    # Spans and play pacing subtract receive times: -2^62 and 2^62 would overflow int64.
    ("receive-times-of-opposite-sign", opposite_receive_times,
     f"receive time {-(1 << 62)} ns is before 1970"),
]


def run(args):
    r = subprocess.run([BAG, "--no-progress"] + args, stdout=subprocess.PIPE,
                       stderr=subprocess.STDOUT, timeout=120)
    return r.returncode, r.stdout.decode(errors="replace")


def check_case(name, change, expected):
    case_dir = os.path.join(ROOT, name)
    os.makedirs(case_dir)
    bag = os.path.join(case_dir, "run.bag")
    shutil.copyfile(GOLDEN, bag)
    if change is None:
        truncate(bag)
    else:
        db = sqlite3.connect(bag)
        change(db)
        db.commit()
        db.close()
        if name.startswith("wal-header"):  # opened read-only, it must not grow -shm/-wal files
            set_wal_header(bag)
    before_hash = sha256(bag)
    before = listing(ROOT)
    work = os.path.join(case_dir, "work")
    csv = os.path.join(case_dir, "export.csv")

    def fail(what):
        failures.append(f"{name}: {what}")

    rc, out = run(["check", bag, "--work-dir", work])
    if rc != 2:
        fail(f"check exited {rc}, not 2:\n{out}")
    if expected not in out:
        fail(f"check's message does not name the field ('{expected}'):\n{out}")
    if "\x1b" in out:
        fail("check printed a raw escape character")
    if os.path.exists(work):
        fail("check created its work directory before refusing")
    rc, out = run(["info", bag])
    if rc not in (0, 2) or "\x1b" in out:
        fail(f"info exited {rc} or printed a raw escape character:\n{out}")
    if name == "truncated-sqlite" and rc != 2:
        fail(f"info of a truncated file exited {rc}")
    rc, out = run(["export", bag, "--topic", "bolter/valve_command", "--out", csv])
    if rc not in (0, 2):
        fail(f"export exited {rc}:\n{out}")
    if name in ("truncated-sqlite", "malformed-valve-command") and rc != 2:
        fail(f"export of a malformed recording exited {rc}")
    rc, out = run(["play", bag, "--wait-ms", "0", "--rate", "50"])
    if rc not in (0, 2):
        fail(f"play exited {rc}:\n{out}")
    if name.startswith("malformed-") and rc == 0 and "skipped 1 malformed" not in out:
        fail(f"play did not report the malformed sample:\n{out}")
    if os.path.exists(SENTINEL):
        fail("the recording's /bin/sh payload ran")
    new = listing(ROOT) - before - {csv}
    if new:
        fail(f"files written outside what the user asked for: {sorted(new)}")
    if sha256(bag) != before_hash:
        fail("the recording changed")


def main():
    if not os.access(BAG, os.X_OK):
        print(f"crafted_recordings: {BAG} is not built", file=sys.stderr)
        return 1
    for name, change, expected in CASES:
        check_case(name, change, expected)
        print(f"{name}: {'ok' if not any(f.startswith(name + ':') for f in failures) else 'FAILED'}")
    shutil.rmtree(ROOT)
    for f in failures:
        print("FAIL " + f, file=sys.stderr)
    print(f"crafted_recordings: {len(CASES)} recordings, {len(failures)} failure(s)")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
