#!/usr/bin/env python3
"""Bad input against a running bolter-bridge (tests/js/bridge_bad_input.mjs), and its security
model (tests/js/bridge_token.mjs).

  bad_input: deploy/deployments/local-bridge.yaml in real time without its recorder; one raw
    WebSocket client sends malformed JSON, an oversized text frame, a binary frame of an unknown
    opcode, a subscribe to an unknown channel, an unsubscribe of an unknown id, a client channel
    on a topic clients may not write, data on a channel never advertised, a goal that is not
    CDR and a flood of 300 subscribes; each is answered by error statuses (level 2), that
    client stays connected and can still subscribe, a second client keeps receiving joint
    states all along, and the system run ends cleanly (the bridge never went down).
  token: bolter-bridge alone. A non-loopback address without --token-file is a usage error
    naming it; with one, a client without a token is read-only (no clientPublish, advertising
    bolter/goal refused), a wrong token is refused at the upgrade (HTTP 401), the right token
    may publish.
  http: bolter-bridge alone with --web-root (a directory with a symlink out of it) and the
    shipped parameter file. Plain HTTP on the WebSocket's port: "/" is index.html as text/html,
    /config.json holds the parameter file's poses and joint limits (read here with PyYAML),
    /bolter.idl the IDL file; "..", %2e%2e, a backslash and an absolute-form target are 400,
    the symlink out of the root and a missing file 404, POST 405; a WebSocket client is still
    served on the same port (also with ?rate_hz=10; a rate that is not a number > 0 is refused
    at the upgrade, HTTP 400); a --web-root that is not a directory is a usage error naming it,
    and so are --arms naming an arm twice, an arm's invalid name, and --arms with --arm;
    without --web-root the bridge of the build tree serves the HMI built into BUILD_DIR/web.

  bridge_bad_input_test.py CASE BUILD_DIR SOURCE_DIR WORK_DIR
"""
import json
import shutil
import subprocess
import sys
import threading
import time
from pathlib import Path

from verdict import Verdict  # tests/bridge

case, build, source, work = sys.argv[1], Path(sys.argv[2]), Path(sys.argv[3]), Path(sys.argv[4])
shutil.rmtree(work, ignore_errors=True)
work.mkdir(parents=True)
js = source / "tests/js"


VERDICT = Verdict(f"bridge {case}")
check, finish = VERDICT.check, VERDICT.finish


def wait_line(proc, prefix, lines, timeout=60):
    ready = threading.Event()

    def pump():
        for line in proc.stdout:
            lines.append(line)
            if prefix in line:
                ready.set()
    threading.Thread(target=pump, daemon=True).start()
    return ready.wait(timeout)


def node(script, *args):
    r = subprocess.run(["node", js / script, *map(str, args)], capture_output=True, text=True,
                       timeout=90)
    check(r.returncode == 0, f"{script} failed ({r.returncode}): {r.stderr[-2000:]}")
    return json.loads(r.stdout) if r.returncode == 0 else None


def bad_input():
    lines = []
    system = subprocess.Popen(
        [build / "bin/bolter-launch", source / "deploy/deployments/local-bridge.yaml",
         "--duration", "40", "--no-record", "--run-dir", work / "run", "--quiet"],
        cwd=source, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if not check(wait_line(system, "READY bridge", lines), f"no READY: {''.join(lines)[-3000:]}"):
        system.kill()
        return
    time.sleep(2)
    out = node("bridge_bad_input.mjs", "ws://127.0.0.1:8765")
    system.terminate()  # the run need not go to its end: SIGTERM is its clean stop
    rc = system.wait(timeout=60)
    check(rc in (0, 130, 143), f"the system run failed ({rc}): {''.join(lines)[-3000:]}")
    check(not any("ended unexpectedly" in l for l in lines), f"a process died: {''.join(lines)[-3000:]}")
    if out is None:
        return
    for c in out["cases"]:
        errors = [s for s in c["statuses"] if s["level"] == 2]
        want = 299 if c["name"] == "a flood of subscribes" else 1
        check(len(errors) == want and len(c["statuses"]) == want,
              f"{c['name']}: {len(errors)} error statuses of {len(c['statuses'])}, {want} wanted: "
              f"{c['statuses'][:3]}")
        check(c["open"], f"{c['name']}: the connection was closed")
        print(f"  {c['name']}: {c['statuses'][0]['message'] if c['statuses'] else '-'}")
    a = out["afterwards"]
    check(a["open"] and a["statuses"] == [] and a["binaries"] > 0,
          f"after the bad input a good subscribe: {a}")
    w = out["watcher"]
    # The watcher subscribed to bolter/joint_state before the bad input began and kept getting
    # samples during it and after it (50 Hz per joint: dozens in the last second alone).
    check(not w["closed"] and w["during"] > w["before"] and w["after"] - w["during"] >= 50,
          f"the second client's joint states: {w}")


def token():
    bridge = build / "bin/bolter-bridge"
    r = subprocess.run([bridge, "--listen", "0.0.0.0:8766"], capture_output=True, text=True,
                       timeout=30)
    check(r.returncode == 2 and "needs --token-file" in r.stderr,
          f"non-loopback without a token: rc {r.returncode}, {r.stderr[-500:]}")
    short = work / "short"
    short.write_text("abc\n")
    r = subprocess.run([bridge, "--listen", "0.0.0.0:8766", "--token-file", short],
                       capture_output=True, text=True, timeout=30)
    check(r.returncode == 2 and "at least 16 characters" in r.stderr,
          f"a short token: rc {r.returncode}, {r.stderr[-500:]}")
    secret = "k3Yq9-bolter-bridge-token-0123456789"
    (work / "token").write_text(secret + "\n")
    lines = []
    proc = subprocess.Popen([bridge, "--listen", "0.0.0.0:8766", "--token-file", work / "token"],
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        if not check(wait_line(proc, "READY bridge", lines), f"no READY: {lines}"):
            return
        anon = node("bridge_token.mjs", "ws://127.0.0.1:8766/")
        check(anon and "clientPublish" not in anon["capabilities"] and
              [s["level"] for s in anon["statuses"]] == [2],
              f"without a token: {anon}")
        wrong = node("bridge_token.mjs", f"ws://127.0.0.1:8766/?token={secret[:-1]}X")
        check(wrong == {"httpStatus": 401}, f"a wrong token: {wrong}")
        right = node("bridge_token.mjs", f"ws://127.0.0.1:8766/?token={secret}")
        check(right and "clientPublish" in right["capabilities"] and right["statuses"] == [],
              f"the right token: {right}")
    finally:
        proc.terminate()
        proc.wait(timeout=30)


def http():
    import http.client
    import yaml
    bridge = build / "bin/bolter-bridge"
    root = work / "root"
    (root / "js").mkdir(parents=True)
    (root / "index.html").write_text("<!doctype html><title>t</title>")
    (root / "js/app.js").write_text("let a = 1;")
    (work / "secret.txt").write_text("secret")
    (root / "leak.txt").symlink_to(work / "secret.txt")
    r = subprocess.run([bridge, "--listen", "127.0.0.1:0", "--web-root", work / "nope"],
                       capture_output=True, text=True, timeout=30)
    check(r.returncode == 2 and "--web-root" in r.stderr and "not a directory" in r.stderr,
          f"a missing --web-root: rc {r.returncode}, {r.stderr[-500:]}")
    # --arms: valid arm names, each once, and not with --arm.
    for args, says in ((["--arms", "right,right"], "names an arm twice"),
                       (["--arms", "right", "--arm", "left"], "does not go with --arm"),
                       (["--arms", "Right"], "--arms")):
        r = subprocess.run([bridge, "--listen", "127.0.0.1:0", *args], capture_output=True,
                           text=True, timeout=30)
        check(r.returncode == 2 and says in r.stderr,
              f"{' '.join(args)}: rc {r.returncode}, {r.stderr[-500:]}")

    def get(port, target, method="GET"):
        c = http.client.HTTPConnection("127.0.0.1", port, timeout=30)
        c.putrequest(method, target, skip_host=False, skip_accept_encoding=True)
        c.endheaders()
        res = c.getresponse()
        body = res.read()
        c.close()
        return res.status, res.getheader("Content-Type"), body, res.getheader("Content-Length")

    def serve(*args):
        lines = []
        proc = subprocess.Popen([bridge, "--listen", "127.0.0.1:0", *args], stdout=subprocess.PIPE,
                                stderr=subprocess.STDOUT, text=True)
        if not wait_line(proc, "READY bridge", lines):
            proc.kill()
            check(False, f"no READY: {lines}")
            return proc, None
        ready = next(line for line in lines if "READY bridge" in line)
        return proc, int(ready.split("listen=")[1].split()[0].rsplit(":", 1)[1])

    params = source / "deploy/params/joints.yaml"
    proc, port = serve("--web-root", root, "--params", params)
    try:
        if port is None:
            return
        for target in ["/", "/?token=abc", "/index.html"]:
            st, ct, body, _ = get(port, target)
            check((st, ct, body) == (200, "text/html; charset=utf-8",
                                     b"<!doctype html><title>t</title>"), f"GET {target}: {st} {ct} {body[:80]}")
        st, ct, body, _ = get(port, "/js/app.js")
        check((st, ct, body) == (200, "text/javascript; charset=utf-8", b"let a = 1;"),
              f"GET /js/app.js: {st} {ct} {body[:80]}")
        st, _, body, length = get(port, "/index.html", "HEAD")
        check(st == 200 and body == b"" and length == "31", f"HEAD: {st} {length} {body[:80]}")
        # The poses and limits as the parameter file says (PyYAML, not bolter's parser).
        st, ct, body, _ = get(port, "/config.json")
        cfg = json.loads(body) if st == 200 else {}
        want = yaml.safe_load(params.read_text())
        check(ct == "application/json" and
              {p["name"]: p["position_m"] for p in cfg.get("poses", [])} == want["poses"],
              f"/config.json poses: {st} {cfg.get('poses')}")
        lim = want["defaults"]["limits"]
        check([(j["id"], j["name"], j["position_min_m"], j["position_max_m"]) for j in cfg.get("joints", [])]
              == [(i, want["joints"][i]["name"], lim["position_min_m"], lim["position_max_m"])
                  for i in range(1, 7)], f"/config.json joints: {cfg.get('joints')}")
        st, _, body, _ = get(port, "/bolter.idl")
        check(st == 200 and body == (source / "idl/bolter.idl").read_bytes(), f"/bolter.idl: {st}")
        for target, want_status in [("/../secret.txt", 400), ("/js/../../secret.txt", 400),
                                    ("/%2e%2e/secret.txt", 400), ("/..%5csecret.txt", 400),
                                    ("http://127.0.0.1/index.html", 400), ("/leak.txt", 404),
                                    ("/missing.html", 404), ("/js", 404)]:
            st, _, body, _ = get(port, target)
            check(st == want_status and b"secret" not in body.replace(b"secret.txt", b""),
                  f"GET {target}: {st} (want {want_status}) {body[:120]}")
        st, _, _, _ = get(port, "/", "POST")
        check(st == 405, f"POST /: {st}")
        ws = node("bridge_token.mjs", f"ws://127.0.0.1:{port}/?rate_hz=10")
        check(ws and "clientPublish" in ws["capabilities"], f"WebSocket on the same port: {ws}")
        for bad in ["abc", "0", "-5", "", "nan"]:
            ws = node("bridge_token.mjs", f"ws://127.0.0.1:{port}/?rate_hz={bad}")
            check(ws == {"httpStatus": 400}, f"?rate_hz={bad}: {ws}")
    finally:
        proc.terminate()
        proc.wait(timeout=30)
    built = build / "web/index.html"
    if built.is_file():  # the HMI of this build tree (CMake builds it when node was found)
        proc, port = serve()
        try:
            if port is not None:
                st, ct, body, _ = get(port, "/")
                check(st == 200 and body == built.read_bytes(), f"the build's HMI: {st} {body[:80]}")
                st, ct, _, _ = get(port, "/hmi.js")
                check(st == 200 and ct.startswith("text/javascript"), f"the build's hmi.js: {st} {ct}")
        finally:
            proc.terminate()
            proc.wait(timeout=30)


{"bad_input": bad_input, "token": token, "http": http}[case]()
finish()
