#!/usr/bin/env python3
"""One lockstep run recorded by two recorders at once, into a bag and straight into MCAP
(deployments/record-both.yaml), then the MCAP read by npm's @mcap/core and compared with the
bag: both recorders heard the same writers, so every writer's samples must be the same bytes
(lockstep: no sample is lost), and the MCAP must carry the run's metadata.

  record_mcap_test.py BOLTER_LAUNCH NODE_DUMP_SCRIPT SOURCE_DIR WORK_DIR
"""
import shutil
import sys
from pathlib import Path

from mcap_common import Bag, Checks, check_counts, mcap_by_writer, node_dump, run

launch, dump_script, source, work = sys.argv[1], sys.argv[2], Path(sys.argv[3]), Path(sys.argv[4])
shutil.rmtree(work, ignore_errors=True)
work.mkdir(parents=True)
check = Checks()

r = run(launch, source / "tests/mcap/deployments/record-both.yaml",
        "--scenario", source / "tests/recorder/scenarios/golden.txt", "--run-dir", work, "--quiet",
        cwd=source)  # the deployment names the recorders' DDS configuration from the repository root
if not check(r.returncode == 0, f"the run failed ({r.returncode}): {r.stdout[-2000:]} {r.stderr[-2000:]}"):
    check.exit("record-both")

bag = Bag(work / "run.bag")
r, d = node_dump(dump_script, work / "run.mcap")
if not check(d is not None, f"@mcap/core could not read the recorder's MCAP: {r.stderr[-2000:]}"):
    check.exit("record-both")

check(sum(bag.counts.values()) > 1000, f"too short a run to compare: {bag.counts}")
check_counts(check, d, bag.counts, "run.mcap:")
check(mcap_by_writer(d) == bag.by_writer(), "run.mcap: a writer's samples differ from the bag's")
# Every message's sequence is its sample header's seq (low 32 bits) on the seq-numbered topics.
check(all(m["sequence"] == int(m["decoded"]["header"]["seq"]) & 0xFFFFFFFF for m in d["messages"]),
      "run.mcap: a message's sequence is not its header.seq")
# Receive times only grow in the file (the recorder writes in the order it stamped them).
times = [int(m["log_time"]) for m in d["messages"]]
check(times == sorted(times), "run.mcap: a log time goes back")
run_meta = d["metadata"].get("bolter.run", {})
start_meta = d["metadata"].get("bolter.run.start", {})
check(run_meta.get("mode") == "lockstep" and "ended_ns" in run_meta, f"bolter.run: {run_meta}")
check("started_ns" in start_meta and "ended_ns" not in start_meta, f"bolter.run.start: {start_meta}")
check(d["header"]["library"].startswith("bolter-recorder "), f"header {d['header']}")
print(f"bag {bag.counts}; mcap {d['statistics']['message_count']} messages in "
      f"{d['statistics']['chunk_count']} chunks")
check.exit("record-both")
