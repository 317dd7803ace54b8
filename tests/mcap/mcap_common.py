"""What the MCAP tests share: the bag read with Python's sqlite3 (not bolter's code), the MCAP
read by npm's @mcap/core through tests/js/mcap_dump.mjs, and a failure list."""
import json
import sqlite3
import subprocess
import sys
from pathlib import Path


class Checks:
    def __init__(self):
        self.failures = []

    def __call__(self, ok, what):
        if not ok:
            self.failures.append(what)
            print("FAIL:", what)
        return ok

    def exit(self, what):
        print(f"{what}: {'OK' if not self.failures else f'{len(self.failures)} failures'}")
        sys.exit(1 if self.failures else 0)


def run(*args, cwd=None):
    return subprocess.run([str(a) for a in args], capture_output=True, text=True, cwd=cwd)


def node_dump(dump_script, mcap):
    """(completed process, parsed JSON or None)."""
    dump_script = Path(dump_script)
    if not (dump_script.parent / "node_modules" / "@mcap" / "core").is_dir():
        sys.exit(f"{dump_script.parent}/node_modules is missing: tools/setup-deps.sh runs npm ci there")
    r = run("node", dump_script, mcap)
    return r, (json.loads(r.stdout) if r.returncode == 0 else None)


class Bag:
    """The recording's tables, straight from SQLite."""

    def __init__(self, path):
        db = sqlite3.connect(f"file:{path}?mode=ro", uri=True)
        self.topics = {tid: (name, idl) for tid, name, idl in db.execute(
            "SELECT topics.id, topics.name, types.idl FROM topics "
            "JOIN types ON types.id = topics.type_id")}
        self.writers = {wid: (tid, guid) for wid, tid, guid in db.execute(
            "SELECT id, topic_id, guid FROM writers")}
        # (topic name, writer guid, source_ns, receive_ns, seq, data) in receive order
        self.samples = [(self.topics[t][0], self.writers[w][1], src, rcv, seq, bytes(data))
                        for t, w, src, rcv, seq, data in db.execute(
                            "SELECT topic_id, writer_id, source_ns, receive_ns, seq, data "
                            "FROM samples ORDER BY id")]
        self.counts = {}
        for s in self.samples:
            self.counts[s[0]] = self.counts.get(s[0], 0) + 1
        self.metadata = dict(db.execute("SELECT key, value FROM metadata"))
        self.files = [(r, p, bytes(c)) for r, p, c in db.execute("SELECT role, path, content FROM files")]

    def by_writer(self):
        """(topic, writer guid) -> the sorted data bytes of that writer's samples (sorted: a reader
        takes a keyed topic's instances in an order of its own)."""
        out = {}
        for topic, guid, *_rest, data in self.samples:
            out.setdefault((topic, guid), []).append(data.hex())
        return {k: sorted(v) for k, v in out.items()}


def check_counts(check, d, counts, where):
    """Every topic's count, from the summary's statistics, the indexed read and the stream."""
    streamed = {}
    for m in d["messages"]:
        streamed[m["topic"]] = streamed.get(m["topic"], 0) + 1
    check(d["statistics"]["channel_message_counts"] == counts, f"{where} statistics {d['statistics']}")
    check(d["indexed_counts"] == counts, f"{where} indexed counts {d['indexed_counts']}")
    check(streamed == counts, f"{where} streamed counts {streamed}")
    check(d["chunk_indexes"] == d["statistics"]["chunk_count"] >= 1, f"{where} one chunk index per chunk")
    for c in d["channels"]:
        check(c["message_encoding"] == "cdr" and c["schema_encoding"] == "omgidl", f"{where} channel {c}")


def mcap_by_writer(d):
    """As Bag.by_writer, of the MCAP's messages."""
    out = {}
    for m in d["messages"]:
        out.setdefault((m["topic"], m["writer_guid"]), []).append(m["data_hex"])
    return {k: sorted(v) for k, v in out.items()}
