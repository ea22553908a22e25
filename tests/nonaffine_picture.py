#!/usr/bin/python3
"""scripts/plot_nonaffine.py against the engine (issue 22): on the tiny sweep sheared at 200 1/s,
with the `swirl` observable and snapshots at the same steps, the script's rms non-affine speed
(its own Python reading of the snapshot: centroids, node-mean velocities, the binned mean flow)
must equal swirl.csv's nonaffine_speed (the engine's C++) at every sampled step. Both print six
or more significant digits; the tolerance is 1e-5 of the value, the script's printing.

  tests/nonaffine_picture.py SHEAR_BINARY WORKDIR
"""
import csv
import json
import os
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from tiny_sweep import tiny_sweep  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def main(shear, work):
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    c = tiny_sweep(protocol={"rates": [200.0], "hold": 0.002},
                   observables=[{"type": "swirl", "every": 500}, {"type": "snapshots", "every": 500}])
    cfg = os.path.join(work, "tiny.json")
    with open(cfg, "w") as f:
        json.dump(c, f)
    run = subprocess.run([shear, "--config", cfg, "--out", os.path.join(work, "out"), "--threads", "1"],
                         capture_output=True, text=True)
    if run.returncode != 0:
        sys.exit(f"nonaffine_picture.py: shear failed: {run.stderr[-800:]}")
    with open(os.path.join(work, "out", "swirl.csv")) as f:
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    checked = 0
    for r in rows:
        step, want = int(r["step"]), float(r["nonaffine_speed"])
        if want == 0:
            continue  # the sample at rest
        snap = os.path.join(work, "out", "snapshots", f"snap_{step:010d}.vtp")
        if not os.path.exists(snap):
            sys.exit(f"nonaffine_picture.py: no snapshot at step {step}")
        got = subprocess.run(["/usr/bin/python3", os.path.join(ROOT, "scripts", "plot_nonaffine.py"), snap,
                              "--out", os.path.join(work, f"na_{step}.png")], capture_output=True, text=True)
        if got.returncode != 0:
            sys.exit(f"nonaffine_picture.py: plot_nonaffine.py failed on {snap}: {got.stderr[-800:]}")
        value = float(got.stdout.split("nonaffine_speed (rms):")[1].split()[0])
        print(f"step {step}: swirl.csv {want:.8g} m/s, plot_nonaffine.py {value:.8g} m/s")
        if abs(value - want) > 1e-5 * abs(want):
            sys.exit(f"nonaffine_picture.py: step {step}: {value} against the engine's {want}")
        checked += 1
    if checked < 3:
        sys.exit(f"nonaffine_picture.py: only {checked} samples compared")
    print(f"{checked} samples agree")


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
