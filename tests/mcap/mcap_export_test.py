#!/usr/bin/env python3
"""A recording exported as MCAP, read back by independent readers and compared with the bag.

The readers are the MCAP project's own TypeScript library (@mcap/core, stream and indexed
reading) and Foxglove's OMG IDL/CDR deserializer (tests/js/mcap_dump.mjs). The bag is read here
with Python's sqlite3, not with bolter's code, and the decoded values are compared with
`bolter-bag export` CSV (bolter's own codec): two decoders of one byte stream must agree.

  mcap_export_test.py BOLTER_BAG NODE_DUMP_SCRIPT RECORDING.bag WORK_DIR
"""
import csv
import io
import json
import re
import sqlite3
import subprocess
import sys
from pathlib import Path

bag_tool, dump_script, bag, work = sys.argv[1], Path(sys.argv[2]), Path(sys.argv[3]), Path(sys.argv[4])
work.mkdir(parents=True, exist_ok=True)
failures = []


def check(ok, what):
    if not ok:
        failures.append(what)
        print("FAIL:", what)


def run(*args, **kw):
    return subprocess.run([str(a) for a in args], capture_output=True, text=True, **kw)


def node_dump(mcap):
    if not (dump_script.parent / "node_modules" / "@mcap" / "core").is_dir():
        sys.exit(f"{dump_script.parent}/node_modules is missing: tools/setup-deps.sh runs npm ci there")
    r = run("node", dump_script, mcap)
    return r, (json.loads(r.stdout) if r.returncode == 0 else None)


def flatten(v, prefix=""):
    """Decoded message -> {dotted name: leaf}, the CSV's naming ("header.tick", "target[2]")."""
    out = {}
    if isinstance(v, dict):
        for k, x in v.items():
            out.update(flatten(x, f"{prefix}.{k}" if prefix else k))
    elif isinstance(v, list):
        out[f"{prefix}.size"] = len(v)
        for i, x in enumerate(v):
            out.update(flatten(x, f"{prefix}[{i}]"))
    else:
        out[prefix] = v
    return out


def enumerators(idl):
    """Every enumerator of the IDL text -> its index in its enum (IDL 4.2 section 7.4.1.4.4.4)."""
    index = {}
    for body in re.findall(r"\benum\s+\w+\s*\{([^}]*)\}", idl):
        names = [n.strip() for n in re.sub(r"//[^\n]*", "", body).split(",") if n.strip()]
        index.update({n: i for i, n in enumerate(names)})
    return index


db = sqlite3.connect(f"file:{bag}?mode=ro", uri=True)
topics = {tid: (name, idl) for tid, name, idl in db.execute(
    "SELECT topics.id, topics.name, types.idl FROM topics JOIN types ON types.id = topics.type_id")}
samples = list(db.execute(
    "SELECT topic_id, source_ns, receive_ns, seq, data FROM samples ORDER BY id"))
bag_counts = {}
for s in samples:
    bag_counts[topics[s[0]][0]] = bag_counts.get(topics[s[0]][0], 0) + 1
bag_metadata = dict(db.execute("SELECT key, value FROM metadata"))
bag_files = list(db.execute("SELECT role, path, content FROM files"))

for compression in ("zstd", "none"):
    mcap = work / f"{bag.stem}-{compression}.mcap"
    r = run(bag_tool, "--no-progress", "export", bag, "--format", "mcap", "--out", mcap,
            "--compression", compression)
    check(r.returncode == 0, f"export ({compression}) exited {r.returncode}: {r.stderr}")
    r, d = node_dump(mcap)
    check(d is not None, f"@mcap/core could not read the {compression} file: {r.stderr}")
    if d is None:
        continue
    where = f"{mcap.name}:"
    # Every channel's count: the summary's statistics, the indexed reader and the stream all
    # equal the bag's.
    check(d["statistics"]["channel_message_counts"] == bag_counts, f"{where} statistics {d['statistics']}")
    check(d["indexed_counts"] == bag_counts, f"{where} indexed counts {d['indexed_counts']}")
    check(int(d["statistics"]["message_count"]) == len(samples), f"{where} message_count")
    check(d["chunk_indexes"] == d["statistics"]["chunk_count"] >= 1, f"{where} one chunk index per chunk")
    for c in d["channels"]:
        check(c["message_encoding"] == "cdr" and c["schema_encoding"] == "omgidl",
              f"{where} channel {c}")
    # Message by message, in the bag's receive order: the same bytes and times.
    msgs = d["messages"]
    check(len(msgs) == len(samples), f"{where} {len(msgs)} messages for {len(samples)} samples")
    for i, (m, s) in enumerate(zip(msgs, samples)):
        topic, _ = topics[s[0]]
        same = (m["topic"] == topic and m["data_hex"] == bytes(s[4]).hex()
                and int(m["log_time"]) == s[2] and int(m["publish_time"]) == s[1]
                and m["sequence"] == ((s[3] or 0) & 0xFFFFFFFF))
        if not same:
            check(False, f"{where} message {i} differs from sample {i}: {m['topic']} vs {topic}")
            break
    # Metadata: the run's table and every stored file, verbatim.
    check(d["metadata"].get("bolter.run") == bag_metadata, f"{where} bolter.run metadata")
    for role, path, content in bag_files:
        got = d["metadata"].get(f"bolter.file.{role}", {})
        check(got.get("path") == path and got.get("content") == bytes(content).decode(),
              f"{where} file {role}")

# Decoded values against bolter-bag's CSV of each topic (zstd file's decode).
r, d = node_dump(work / f"{bag.stem}-zstd.mcap")
for tid, (topic, idl) in topics.items():
    enum_index = enumerators(idl)
    e = run(bag_tool, "--no-progress", "export", bag, "--topic", topic)
    rows = list(csv.DictReader(io.StringIO(e.stdout)))
    decoded = [flatten(m["decoded"]) for m in d["messages"] if m["topic"] == topic]
    check(len(rows) == len(decoded) == bag_counts[topic], f"{topic}: {len(rows)} CSV rows")
    compared = 0
    for row, dec in zip(rows, decoded):
        for name, text in row.items():
            if name in ("receive_s", "source_ns", "writer") or text == "":
                continue
            got = dec.get(name)
            check(got is not None, f"{topic}: field {name} missing from the decoded message")
            if isinstance(got, bool):
                ok = text == ("true" if got else "false")
            elif text in enum_index:
                ok = got == enum_index[text]
            elif isinstance(got, str) and not re.fullmatch(r"-?\d+", got):
                ok = got == text
            else:
                ok = float(got) == float(text) if "." in text or "e" in text else int(got) == int(text)
            if not ok:
                check(False, f"{topic}: {name} decoded {got!r}, bag export {text!r}")
                break
            compared += 1
    check(compared > 0, f"{topic}: no field compared")
    print(f"{topic}: {len(decoded)} messages, {compared} values equal")

# A damaged chunk is caught by the reader's CRC check (the test can fail).
good = (work / f"{bag.stem}-none.mcap").read_bytes()
bad = bytearray(good)
bad[len(good) // 3] ^= 0xFF
(work / "damaged.mcap").write_bytes(bytes(bad))
r, _ = node_dump(work / "damaged.mcap")
check(r.returncode != 0, "a damaged MCAP file was read without an error")

print(f"{len(samples)} samples of {bag.name}: {'OK' if not failures else f'{len(failures)} failures'}")
sys.exit(1 if failures else 0)
