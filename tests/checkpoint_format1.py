#!/usr/bin/python3
"""A checkpoint of format 1 (written before checkpoints keyed their modules by name, 2026-12-23)
still resumes, and bit for bit: tests/fixtures/checkpoint_format1/run is a tiny sweep stopped at
step 5500 (inside the second hold's window, every observable that saves something listed) by the
build before the change. A copy of it is resumed with SHEAR_EXE; the same pipeline is run
straight with SHEAR_EXE; every file both wrote must be byte-identical (the logs, pipeline.json,
the checkpoints, which now have format 2, and the lock excepted).

  tests/checkpoint_format1.py SHEAR_EXE WORK_DIR
"""
import filecmp
import json
import os
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
FIXTURE = os.path.join(HERE, "fixtures", "checkpoint_format1")
SKIP = {"pipeline.json", "checkpoint.dat", "checkpoint.prev.dat", ".dysmal.lock"}


def files(root):
    out = set()
    for d, _, names in os.walk(root):
        for n in names:
            if n not in SKIP and not n.endswith(".log"):
                out.add(os.path.relpath(os.path.join(d, n), root))
    return out


def main():
    shear, work = sys.argv[1], sys.argv[2]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    with open(os.path.join(FIXTURE, "run", "checkpoint.dat"), "rb") as f:
        payload = json.loads(f.read().split(b"\n", 1)[1])
    if "format" in payload or not isinstance(payload.get("observables"), list):
        print("checkpoint_format1: the fixture is not a format-1 checkpoint", file=sys.stderr)
        return 1
    resumed = os.path.join(work, "resumed")
    shutil.copytree(os.path.join(FIXTURE, "run"), resumed)
    straight = os.path.join(work, "straight")
    for cmd in ([shear, "--resume", resumed],
                [shear, "--config", os.path.join(FIXTURE, "pipeline.json"), "--out", straight]):
        r = subprocess.run(cmd, capture_output=True, text=True)
        if r.returncode != 0:
            print(f"checkpoint_format1: {' '.join(cmd)} exited {r.returncode}:\n{r.stderr}",
                  file=sys.stderr)
            return 1
    a, b = files(resumed), files(straight)
    differ = sorted(f for f in a & b
                    if not filecmp.cmp(os.path.join(resumed, f), os.path.join(straight, f),
                                       shallow=False))
    if a != b or differ:
        print(f"checkpoint_format1: only resumed {sorted(a - b)}, only straight {sorted(b - a)}, "
              f"differ {differ}", file=sys.stderr)
        return 1
    with open(os.path.join(resumed, "checkpoint.dat"), "rb") as f:
        new = json.loads(f.read().split(b"\n", 1)[1])
    if new.get("format") != 2:
        print("checkpoint_format1: the resumed run's checkpoint is not format 2", file=sys.stderr)
        return 1
    print(f"checkpoint_format1: the format-1 checkpoint resumed; {len(a)} files byte-identical "
          "to the straight run's")
    return 0


if __name__ == "__main__":
    sys.exit(main())
