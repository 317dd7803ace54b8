#!/usr/bin/env python3
"""Seeds of the fuzz targets that read recordings and what a recording stores:

  corpus/bag/           the golden recording cut to its first 3 ticks (page size 512, so that a
                        seed is a few tens of kB), without and with row edits (fuzz_bag.cpp)
  corpus/replay_files/  each golden deployment + NUL + the parameter file it was recorded with,
                        and one naming /bin/sh
  corpus/plant_csv/     a plant CSV of the emulator's columns (services/plant_emulator)

usage: tests/fuzz/make_seeds.py   (from the repository root; rewrites those seeds)
"""
import os
import shutil
import sqlite3
import struct
import tempfile

CORPUS = os.path.join("tests", "fuzz", "corpus")


def write(path, data):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "wb") as f:
        f.write(data)


def small_bag(golden):
    tmp = tempfile.mkdtemp()
    path = os.path.join(tmp, "small.bag")
    shutil.copyfile(golden, path)
    db = sqlite3.connect(path)
    db.execute("DELETE FROM samples WHERE tick >= 3")
    db.execute("UPDATE metadata SET value = 'x' WHERE key = 'tunings'")
    db.commit()
    db.execute("PRAGMA journal_mode=DELETE")
    db.execute("PRAGMA page_size=512")
    db.execute("VACUUM")
    db.close()
    with open(path, "rb") as f:
        data = f.read()
    shutil.rmtree(tmp)
    return data


def edit(table, row, column, value):
    return bytes([table, row, column]) + struct.pack("<H", len(value)) + value


def main():
    bag = small_bag(os.path.join("tests", "recorder", "golden", "cyclone.bag"))
    write(os.path.join(CORPUS, "bag", "golden-3-ticks.bin"), b"\x00" + bag)
    with open(os.path.join("tests", "recorder", "deployments", "golden-cyclone.yaml"), "rb") as f:
        shell = f.read().replace(b"service: bolter-plant-emulator", b"service: /bin/sh", 1)
    # files row 0 = the deployment (table 0, column 0 = content); metadata row 0 (value).
    write(os.path.join(CORPUS, "bag", "edit-shell-service.bin"),
          b"\x01" + edit(0, 0, 0, shell) + bag)
    write(os.path.join(CORPUS, "bag", "edit-mode-and-sample.bin"),
          b"\x02" + edit(1, 9, 0, b"lockstep") + edit(2, 5, 0, b"\x00\x01\x00\x00\xff\xff") + bag)
    with open(os.path.join("deploy", "params", "joints.yaml"), "rb") as f:
        params = f.read()
    for name in ("cyclone", "mixed"):
        with open(os.path.join("tests", "recorder", "deployments", f"golden-{name}.yaml"),
                  "rb") as f:
            write(os.path.join(CORPUS, "replay_files", f"golden-{name}.bin"),
                  f.read() + b"\x00" + params)
    write(os.path.join(CORPUS, "replay_files", "shell-service.bin"), shell + b"\x00" + params)
    header = "tick,t_s" + "".join(f",q{j},v{j},u{j},r{j},sp{j},f{j}" for j in range(1, 7))
    rows = [header]
    for k in range(40):
        t = k * 0.001
        cells = [str(k), repr(t)]
        for j in range(1, 7):
            q = 0.1 * j + (0.2 if k >= 10 else 0.0) * min(1.0, (k - 10) / 20.0 if k >= 10 else 0)
            cells += [repr(q), "0", "0.5", repr(q), repr(0.1 * j + 0.2), "0"]
        rows.append(",".join(cells))
    write(os.path.join(CORPUS, "plant_csv", "step.csv"), ("\n".join(rows) + "\n").encode())
    write(os.path.join(CORPUS, "plant_csv", "bad-cell.csv"), (header + "\n1,x\n").encode())


if __name__ == "__main__":
    main()
