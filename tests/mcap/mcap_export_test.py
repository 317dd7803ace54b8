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
import re
import sys
from pathlib import Path

from mcap_common import Bag, Checks, check_counts, node_dump, run

bag_tool, dump_script, bag_path, work = sys.argv[1], sys.argv[2], Path(sys.argv[3]), Path(sys.argv[4])
work.mkdir(parents=True, exist_ok=True)
check = Checks()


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


bag = Bag(bag_path)
for compression in ("zstd", "none"):
    mcap = work / f"{bag_path.stem}-{compression}.mcap"
    r = run(bag_tool, "--no-progress", "export", bag_path, "--format", "mcap", "--out", mcap,
            "--compression", compression)
    check(r.returncode == 0, f"export ({compression}) exited {r.returncode}: {r.stderr}")
    r, d = node_dump(dump_script, mcap)
    check(d is not None, f"@mcap/core could not read the {compression} file: {r.stderr}")
    if d is None:
        continue
    where = f"{mcap.name}:"
    check_counts(check, d, bag.counts, where)
    check(int(d["statistics"]["message_count"]) == len(bag.samples), f"{where} message_count")
    # One channel per recorded writer, named by its GUID.
    check(sorted((c["topic"], c["metadata"].get("writer_guid")) for c in d["channels"])
          == sorted((bag.topics[t][0], g) for t, g in bag.writers.values()),
          f"{where} one channel per writer")
    # Message by message, in the bag's receive order: the same writer, bytes, times, sequence.
    msgs = d["messages"]
    check(len(msgs) == len(bag.samples), f"{where} {len(msgs)} messages for {len(bag.samples)} samples")
    for i, (m, (topic, guid, src, rcv, seq, data)) in enumerate(zip(msgs, bag.samples)):
        same = (m["topic"] == topic and m["writer_guid"] == guid and m["data_hex"] == data.hex()
                and int(m["log_time"]) == rcv and int(m["publish_time"]) == src
                and m["sequence"] == ((seq or 0) & 0xFFFFFFFF))
        if not check(same, f"{where} message {i} differs from sample {i} ({topic})"):
            break
    # Metadata: the run's table and every stored file, verbatim.
    check(d["metadata"].get("bolter.run") == bag.metadata, f"{where} bolter.run metadata")
    for role, path, content in bag.files:
        got = d["metadata"].get(f"bolter.file.{role}", {})
        check(got.get("path") == path and got.get("content") == content.decode(),
              f"{where} file {role}")

# Decoded values against bolter-bag's CSV of each topic (zstd file's decode).
r, d = node_dump(dump_script, work / f"{bag_path.stem}-zstd.mcap")
for topic, idl in bag.topics.values():
    enum_index = enumerators(idl)
    e = run(bag_tool, "--no-progress", "export", bag_path, "--topic", topic)
    rows = list(csv.DictReader(io.StringIO(e.stdout)))
    decoded = [flatten(m["decoded"]) for m in d["messages"] if m["topic"] == topic]
    check(len(rows) == len(decoded) == bag.counts[topic], f"{topic}: {len(rows)} CSV rows")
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
            if not check(ok, f"{topic}: {name} decoded {got!r}, bag export {text!r}"):
                break
            compared += 1
    check(compared > 0, f"{topic}: no field compared")
    print(f"{topic}: {len(decoded)} messages, {compared} values equal")

# A damaged chunk is caught by the reader's CRC check (the test can fail).
good = (work / f"{bag_path.stem}-none.mcap").read_bytes()
bad = bytearray(good)
bad[len(good) // 3] ^= 0xFF
(work / "damaged.mcap").write_bytes(bytes(bad))
r, _ = node_dump(dump_script, work / "damaged.mcap")
check(r.returncode != 0, "a damaged MCAP file was read without an error")

check.exit(f"{len(bag.samples)} samples of {bag_path.name}")
