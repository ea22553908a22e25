#!/usr/bin/python3
"""A checkpoint of format 1 (written before checkpoints keyed their modules by name, 2026-12-23)
still resumes, and bit for bit: tests/fixtures/checkpoint_format1/run is a tiny sweep stopped at
step 5500 (inside the second hold's window, every observable that saves something listed) by the
build before the change. A copy of it is resumed with SHEAR_EXE; the same pipeline is run
straight with SHEAR_EXE; every file both wrote must be byte-identical (the logs, pipeline.json,
the checkpoints, which now have format 2, and the lock excepted), but for one column.

health.csv's power_residual (the walls' power less every named channel: a difference of sums) may
differ in its last digits: the old build's energy ledger, which the checkpoint carries, still
held the foam's relaxation, which the new build's straight run empties when the relaxation
ends, so the running sums round differently. Every channel itself is byte-identical; the
residual must agree to 1e-9 of the walls' power (measured: 6e-12 of itself).

  tests/checkpoint_format1.py SHEAR_EXE WORK_DIR
"""
import csv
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


def health_differs(p, q):
    """[] when the two health.csv files agree as the docstring says, else what differs."""
    def rows(path):
        with open(path) as f:
            return [r for r in csv.reader(f) if r and not r[0].startswith("#")]
    a, b = rows(p), rows(q)
    if len(a) != len(b) or a[0] != b[0]:
        return ["health.csv (rows or header)"]
    col, pin = a[0].index("power_residual"), a[0].index("power_in")
    for ra, rb in zip(a[1:], b[1:]):
        if ra[:col] + ra[col + 1:] != rb[:col] + rb[col + 1:]:
            return [f"health.csv (step {ra[0]}: a column other than power_residual)"]
        if abs(float(ra[col]) - float(rb[col])) > 1e-9 * abs(float(ra[pin])):
            return [f"health.csv (step {ra[0]}: power_residual {ra[col]} against {rb[col]})"]
    return []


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
    differ = sorted(f for f in a & b if f != "health.csv" and
                    not filecmp.cmp(os.path.join(resumed, f), os.path.join(straight, f),
                                    shallow=False))
    differ += health_differs(os.path.join(resumed, "health.csv"),
                             os.path.join(straight, "health.csv"))
    if a != b or differ:
        print(f"checkpoint_format1: only resumed {sorted(a - b)}, only straight {sorted(b - a)}, "
              f"differ {differ}", file=sys.stderr)
        return 1
    with open(os.path.join(resumed, "checkpoint.dat"), "rb") as f:
        new = json.loads(f.read().split(b"\n", 1)[1])
    if new.get("format") != 2:
        print("checkpoint_format1: the resumed run's checkpoint is not format 2", file=sys.stderr)
        return 1
    print(f"checkpoint_format1: the format-1 checkpoint resumed to the straight run's {len(a)} "
          "files (health.csv's power_residual to 1e-9 of the walls' power, the rest byte for "
          "byte)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
