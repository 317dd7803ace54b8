#!/usr/bin/env python3
"""recorder.out_dir_new_file_per_start: out_dir_test.py BUILD_DIR

`bolter-recorder --out-dir DIR` is how an unattended recorder (systemd, Restart=on-failure)
records: each start creates a new DIR/run-<UTC>.bag, so a restarted recorder neither refuses to
start (the file exists) nor replaces the recording it was making. Three starts into one
directory leave three readable recordings, and the earlier files are byte-for-byte what they
were. Giving both --out and
--out-dir, or neither, is refused with a message and creates nothing.
"""
import hashlib
import os
import re
import subprocess
import sys
import tempfile

BUILD = os.path.abspath(sys.argv[1])
RECORDER = os.path.join(BUILD, "services", "recorder", "bolter-recorder")
BAG = os.path.join(BUILD, "tools", "bag", "bolter-bag")
NAME = re.compile(r"run-\d{8}T\d{6}\.\d{3}Z(-\d+)?\.bag")


def fail(msg):
    print(f"FAIL: {msg}", flush=True)
    sys.exit(1)


def check(cond, msg):
    if not cond:
        fail(msg)
    print(f"ok: {msg}", flush=True)


def digest(path):
    return hashlib.sha256(open(path, "rb").read()).hexdigest()


with tempfile.TemporaryDirectory(prefix="bolter-outdir-") as work:
    out = os.path.join(work, "records")  # does not exist yet: the recorder creates it
    seen = {}
    for start in range(3):
        r = subprocess.run([RECORDER, "--out-dir", out, "--duration", "0.2", "--drain-ms", "0",
                            "--ready-delay-ms", "0"], capture_output=True, text=True, timeout=60)
        check(r.returncode == 0, f"start {start + 1}: the recorder exited 0 ({r.stderr[-300:]})")
        files = sorted(os.listdir(out))
        new = [f for f in files if f not in seen]
        check(len(files) == start + 1 and len(new) == 1 and NAME.fullmatch(new[0]),
              f"start {start + 1}: one new recording named run-<UTC>.bag beside the earlier "
              f"ones ({files})")
        check(f"file={os.path.join(out, new[0])}" in r.stdout,
              f"start {start + 1}: its READY and SUMMARY lines name the file")
        for f, h in seen.items():
            check(digest(os.path.join(out, f)) == h, f"start {start + 1}: {f} is unchanged")
        seen[new[0]] = digest(os.path.join(out, new[0]))
    for f in seen:
        info = subprocess.run([BAG, "info", os.path.join(out, f)], capture_output=True,
                              text=True, timeout=60)
        check(info.returncode == 0 and re.search(r"state:\s+complete", info.stdout),
              f"bolter-bag info reads {f} as a complete recording")

    for args, word in ((["--out", os.path.join(work, "x.bag"), "--out-dir", out], "excludes"),
                       ([], "give --out FILE or --out-dir DIR")):
        r = subprocess.run([RECORDER, *args, "--duration", "0.2"], capture_output=True,
                           text=True, timeout=60)
        check(r.returncode != 0 and word in r.stdout + r.stderr,
              f"recorder {' '.join(os.path.basename(a) for a in args) or '(no output)'}: "
              f"refused, saying '{word}'")
    check(sorted(os.listdir(out)) == sorted(seen) and not os.path.exists(
        os.path.join(work, "x.bag")), "the refused starts created no file")
