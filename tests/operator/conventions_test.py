#!/usr/bin/env python3
"""operator.command_line_conventions: conventions_test.py BUILD_DIR

Every installed program (build/bin links them all) keeps the conventions its users rely on:
  --version      exit 0, one line: "<program> X.Y.Z (git REV), Fast DDS A.B.C, Cyclone DDS A.B.C"
  --help         exit 0, for the program and each of its subcommands; every option that takes
                 a number or a time says its unit (s, ms, Hz, rad/s, m, ticks, ...) or is one of
                 the few pure numbers listed below with what it counts; an option with a
                 default shows it ("=value")
  an unknown option: exit 2 and a message naming it, also when a required argument is
                 missing too; on a log line "<time> <program>: error: ..." for the programs that
                 log (the console answers as its command language does)
  --log-level with an unknown level: exit 2, naming the levels
Nothing here starts DDS: every call ends in the command-line parser.
"""
import os
import re
import subprocess
import sys

BUILD = os.path.abspath(sys.argv[1])
BIN = os.path.join(BUILD, "bin")

# Words that give a quantity its unit in a description.
UNIT = re.compile(r"(\bs\b|\bms\b|\bseconds?\b|\bHz\b|rad/s|\bm\b|\bmm\b|\bdegrees?\b|\bticks?\b|"
                  r"\bsamples?\b|\bbytes?\b|\bMiB\b|\bkg\b|\bN\b|%|simulated s|per second)", re.I)
# Numbers without a unit, each with what it is.
PURE = {
    "--pace": "ratio of plant time to wall time",
    "--rate": "speed factor",
    "--tolerance": "in each compared field's own unit",
    "--cpu": "a CPU index",
    "--rt-priority": "a SCHED_FIFO priority",
    "--joint": "a joint number",
    "--joints": "joint numbers",
    "--mu-max": "a fractional order",
    "--status-every": "a count of ticks",
    "--arm-state-every": "a count of ticks",
    "--expect-readers": "a count of readers",
    "--dds-domain": "a DDS domain id",
    "--controllers": "a count",
    "--record-max-ticks": "a count of ticks",
    "--key": "a joint key",
}
VERSION = re.compile(r"^(bolter-[a-z-]+) \d+\.\d+\.\d+ \(git [0-9a-f]{7,}(-dirty)?\), "
                     r"Fast DDS \d+\.\d+\.\d+, Cyclone DDS \d+\.\d+\.\d+$")
LOG_ERROR = re.compile(r"^\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d\.\d{3}Z (bolter-[a-z-]+): error: ")
NOT_LOGGING = {"bolter-console"}  # answers in its command language (stdin:LINE: ...)

failures = []


def check(cond, msg):
    print(f"{'ok' if cond else 'FAIL'}: {msg}", flush=True)
    if not cond:
        failures.append(msg)


def run(argv):
    return subprocess.run(argv, capture_output=True, text=True, timeout=30,
                          env=dict(os.environ, BOLTER_DDS_VENDOR=""))


def options(help_text):
    """[(names, type, default or None, description)] of a --help text. CLI11 writes "  NAME"
    padded to 30 columns and the description from column 30; a NAME of 30 or more columns has
    its description on the next lines, indented by 30 spaces."""
    out, cur = [], None
    lines = help_text.splitlines()
    for i, line in enumerate(lines):
        if line.startswith("  -"):
            nxt = lines[i + 1] if i + 1 < len(lines) else ""
            if nxt.startswith(" " * 30) or len(line) <= 30:
                head, desc = line.strip(), ""
            else:
                head, desc = line[:30].strip(), line[30:].strip()
            names = re.findall(r"--?[a-zA-Z][\w-]*", head.split(" ")[0])
            t = re.search(r" (TEXT|FLOAT|INT|UINT)\b", head)
            d = re.search(r"=(\S+)", head)
            cur = [names, t.group(1) if t else None, d.group(1) if d else None, desc]
            out.append(cur)
        elif cur and line.startswith(" " * 30):
            cur[3] = (cur[3] + " " + line.strip()).strip()
        else:
            cur = None
    return out


def subcommands(help_text):
    m = re.search(r"\nSubcommands:\n((?:  \S.*\n?)+)", help_text)
    return [line.split()[0] for line in m.group(1).splitlines()] if m else []


programs = sorted(os.listdir(BIN))
check(len(programs) >= 10, f"build/bin links the installed programs ({programs})")
for prog in programs:
    exe = os.path.join(BIN, prog)
    r = run([exe, "--version"])
    line = r.stdout.strip()
    m = VERSION.match(line)
    check(r.returncode == 0 and m is not None and m.group(1) == prog,
          f"{prog} --version: '{line}'")

    top = run([exe, "--help"])
    check(top.returncode == 0, f"{prog} --help exits 0")
    helps = [(prog, top.stdout)]
    for sub in subcommands(top.stdout):
        h = run([exe, sub, "--help"])
        check(h.returncode == 0, f"{prog} {sub} --help exits 0")
        helps.append((f"{prog} {sub}", h.stdout))
    if prog == "bolter-launch":
        h = run([exe, "attach", "--help"])
        check(h.returncode == 0 and "usage: bolter-launch attach" in h.stdout,
              "bolter-launch attach --help exits 0 with its usage")
    for where, text in helps:
        for names, typ, default, desc in options(text):
            long = next((n for n in names if n.startswith("--")), names[0])
            if long in ("--help", "--version", "--log-level"):
                continue
            numeric = typ in ("FLOAT", "INT", "UINT") or re.search(
                r"(timeout|duration|period|delay|-ms$|-s$|^--ts$|^--wcg$|^--pm$|amplitude)", long)
            if numeric:
                check(bool(UNIT.search(desc)) or long in PURE,
                      f"{where} {long}: says its unit ('{desc[:90]}')"
                      + (f" or is {PURE[long]}" if long in PURE else ""))
            if default is not None:
                check(default != "", f"{where} {long}: shows its default ({default})")

    r = run([exe, "--no-such-option"])
    said = r.stdout + r.stderr
    check(r.returncode == 2 and "--no-such-option" in said,
          f"{prog} --no-such-option: exit 2 naming it (exit {r.returncode}: "
          f"'{said.strip().splitlines()[0] if said.strip() else ''}')")
    if prog not in NOT_LOGGING:
        first = r.stderr.strip().splitlines()[0] if r.stderr.strip() else ""
        m = LOG_ERROR.match(first)
        check(m is not None and m.group(1) == prog, f"{prog}: the error is a log line ('{first}')")
        r = run([exe, "--log-level", "loud"])
        check(r.returncode == 2 and "trace, debug, info, warning, error or off" in r.stderr,
              f"{prog} --log-level loud: exit 2 naming the levels")

if failures:
    print(f"FAIL: {len(failures)} convention(s) broken", flush=True)
    sys.exit(1)
