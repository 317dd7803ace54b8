#!/usr/bin/env python3
"""bolter-bag reading MCAP: `info` of a recording and of its MCAP export list the same topics
with the counts Python's sqlite3 reads from the bag (whether the MCAP has its summary or was
cut before it, as a killed recorder leaves it); hostile MCAP files are refused with exit 2, an
error naming the problem, and nothing written.

  mcap_read_test.py BOLTER_BAG RECORDING.bag WORK_DIR
"""
import shutil
import struct
import sys
from pathlib import Path

from mcap_bytes import MAGIC, first_chunk, without_summary
from mcap_common import Bag, Checks, run

bag_tool, bag_path, work = sys.argv[1], Path(sys.argv[2]), Path(sys.argv[3])
shutil.rmtree(work, ignore_errors=True)
work.mkdir(parents=True)
check = Checks()
bag = Bag(bag_path)


def info_counts(path):
    """(exit code, {topic: count} of info's topic table, the whole output)."""
    r = run(bag_tool, "--no-progress", "info", path)
    rows, in_table = {}, False
    for line in r.stdout.splitlines():
        words = line.split()
        if words[:3] == ["topic", "type", "count"]:
            in_table = True
        elif in_table and not words:
            break
        elif in_table:
            rows[words[0]] = int(words[2])
    return r.returncode, rows, r.stdout + r.stderr


# Every topic of the bag's topics table, with its number of samples (0 for a silent topic).
expected = {name: bag.counts.get(name, 0) for name, _idl in bag.topics.values()}
check(sum(expected.values()) > 1000, f"too short a recording: {expected}")
rc, rows, out = info_counts(bag_path)
check(rc == 0 and rows == expected, f"info {bag_path.name}: {rows} != {expected}\n{out}")

plain = work / "plain.mcap"
for compression, mcap in (("zstd", work / "zstd.mcap"), ("none", plain)):
    r = run(bag_tool, "--no-progress", "export", bag_path, "--format", "mcap", "--compression",
            compression, "--out", mcap)
    check(r.returncode == 0, f"export {compression}: {r.stderr}")
    rc, rows, out = info_counts(mcap)
    check(rc == 0 and rows == expected, f"info {mcap.name}: {rows} != {expected}\n{out}")
    check("state:     complete" in out, f"info {mcap.name}: not complete\n{out}")
    # An MCAP export of the MCAP: the same counts again (export reads through the same interface).
    again = work / f"again-{compression}.mcap"
    r = run(bag_tool, "--no-progress", "export", mcap, "--format", "mcap", "--out", again)
    rc, rows, out = info_counts(again)
    check(rc == 0 and rows == expected, f"info {again.name}: {rows} != {expected}\n{out}")

data = bytearray(plain.read_bytes())
# No summary (cut before Data End): the linear scan finds every sample.
killed = work / "killed.mcap"
killed.write_bytes(without_summary(data))
rc, rows, out = info_counts(killed)
check(rc == 0 and rows == expected, f"info {killed.name}: {rows} != {expected}\n{out}")
check("INCOMPLETE" in out, f"info {killed.name}: a file without summary is not complete\n{out}")

# Hostile files, each with the phrase its error must hold.
hostile = {}
hostile["truncated"] = (data[:20], "truncated")  # cut inside the Header record
bad = bytearray(data)
bad[1:5] = b"MCAX"
hostile["bad-magic"] = (bad, "not a bolter recording")
scan = without_summary(data)  # without a summary the reader meets the chunk in its scan
chunk_at, content = first_chunk(scan)
huge = bytearray(scan)
struct.pack_into("<Q", huge, chunk_at + 1, 1 << 62)  # the chunk's record length: 2^62 bytes
hostile["huge-length"] = (huge, f"Chunk record at offset {chunk_at} claims {1 << 62} bytes")
ten_gb = bytearray(scan)
struct.pack_into("<Q", ten_gb, content + 16, 10_000_000_000)  # Chunk.uncompressed_size
hostile["10gb-chunk"] = (ten_gb, "claims 10000000000 uncompressed bytes")
check(scan[:8] == MAGIC, "the export starts with the MCAP magic")
for name, (content_bytes, phrase) in hostile.items():
    f = work / f"{name}.mcap"
    f.write_bytes(content_bytes)
    out_file = work / f"{name}-out.mcap"
    for args in (("info", f), ("export", f, "--format", "mcap", "--out", out_file),
                 ("export", f, "--topic", "bolter/joint_state", "--out", work / f"{name}.csv")):
        r = run(bag_tool, "--no-progress", *args)
        check(r.returncode == 2, f"{name} {args[0]}: exit {r.returncode}, not 2: {r.stderr}")
        check(phrase in r.stderr, f"{name} {args[0]}: the error lacks '{phrase}': {r.stderr}")
    check(not out_file.exists() and not (work / f"{name}.csv").exists(),
          f"{name}: a refused file left output behind")
print(f"{bag_path.name}: {sum(expected.values())} samples in {len(expected)} topics")
check.exit("mcap read")
