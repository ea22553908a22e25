#!/usr/bin/python3
"""workflow/scripts/fold_picture.py on made-up stopped runs: three square bubbles in a periodic
box, one of them across the seam, and a sweep.log whose last error line is the guard's.
  - a fold named ("node 2 of bubble 0 is inside bubble 1: bubble 1 folded at its node 3"): the
    picture is written and the numbers it read are those of the line;
  - a squeezed film (no fold named): the picture is written, "fold: none named";
  - an outline across itself ("bubble 2 intersects itself (segments 1 and 5)", a fold named);
  - a run without a guard stop, and an --out that exists: refused with an error, exit 1.
  fold_picture_check.py WORKDIR"""
import gzip
import json
import os
import shutil
import subprocess
import sys

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
SCRIPT = os.path.join(ROOT, "workflow", "scripts", "fold_picture.py")


def square(cx, cy, half=1e-3, n=8):
    xs, ys = [], []
    for k in range(n):  # around the square's edges, counter-clockwise
        t = 4.0 * k / n
        side, f = int(t), t - int(t)
        x, y = [(-1 + 2 * f, -1), (1, -1 + 2 * f), (1 - 2 * f, 1), (-1, 1 - 2 * f)][side]
        xs.append(cx + half * x), ys.append(cy + half * y)
    return {"x": xs, "y": ys, "vx": [0.0] * n, "vy": [0.0] * n, "segment_weight": [1.0] * n,
            "gas_constant": 1e-4, "nominal_radius": half}


def run_dir(base, name, log_line):
    d = os.path.join(base, name)
    os.makedirs(d)
    # bubble 2 sits across the seam of the 20 mm period (its nodes at x near 19.9 mm)
    state = {"format": "dysmal-state-1", "step": 100, "time": 1e-4, "walls": [],
             "bubbles": [square(5e-3, 5e-3), square(7.1e-3, 5e-3), square(19.9e-3 - 0.0, 5e-3)]}
    with gzip.open(os.path.join(d, "last_valid_state.json.gz"), "wt") as f:
        json.dump(state, f)
    with open(os.path.join(d, "pipeline.json"), "w") as f:
        json.dump({"scene": {"box": {"periodic_x": True, "length_x": 0.02}}}, f)
    with open(os.path.join(d, "sweep.log"), "w") as f:
        f.write("[2026-12-24 05:00:00.000] [info] rate 1/1: wall shear rate 116 1/s\n")
        if log_line:
            f.write(f"[2026-12-24 05:00:10.801] [error] run stopped at step 101, t = 0.000101 s: {log_line}"
                    " Likely cause: dt = 1e-06 s.\n")
    return d


def call(*args):
    return subprocess.run(["/usr/bin/python3", SCRIPT, *args], capture_output=True, text=True)


def main():
    work = sys.argv[1]
    shutil.rmtree(work, ignore_errors=True)  # this check's own folder: a fresh one every run
    os.makedirs(work)
    failures = []
    fold = run_dir(work, "run_fold", "node 2 of bubble 0 is inside bubble 1: bubble 1 folded at its node 3 "
                   "(turning angle 3.14 rad), a slack or overloaded outline.")
    out = os.path.join(work, "fold.png")
    r = call(fold, "--out", out)
    if r.returncode != 0 or not os.path.getsize(out) > 1000:
        failures.append(f"fold: rc {r.returncode}, {r.stderr.strip()}")
    elif "crossing: node 2 of bubble 0 inside bubble 1; fold: bubble 1 at its node 3" not in r.stdout:
        failures.append(f"fold: the numbers read: {r.stdout!r}")
    film = run_dir(work, "run_film", "node 5 of bubble 2 is inside bubble 0 (a film was squeezed through).")
    r = call(film, "--out", os.path.join(work, "film.png"))
    if r.returncode != 0 or "crossing: node 5 of bubble 2 inside bubble 0; fold: none named" not in r.stdout:
        failures.append(f"film: rc {r.returncode}, {r.stdout!r} {r.stderr.strip()}")
    self_cross = run_dir(work, "run_self", "bubble 2 intersects itself (segments 1 and 5): bubble 2 folded at its "
                         "node 3 (turning angle 2.87 rad); its nodes have bunched.")
    r = call(self_cross, "--out", os.path.join(work, "self.png"))
    if r.returncode != 0 or "crossing: bubble 2 across itself, segments 1 and 5; fold: bubble 2 at its node 3" \
            not in r.stdout:
        failures.append(f"self-intersection: rc {r.returncode}, {r.stdout!r} {r.stderr.strip()}")
    none = run_dir(work, "run_none", None)
    r = call(none, "--out", os.path.join(work, "none.png"))
    if r.returncode != 1 or "has no guard stop" not in r.stderr:
        failures.append(f"no stop: rc {r.returncode}, {r.stderr.strip()}")
    r = call(fold, "--out", out)  # exists now
    if r.returncode != 1 or "exists" not in r.stderr:
        failures.append(f"existing --out: rc {r.returncode}, {r.stderr.strip()}")
    for f in failures:
        print("FAIL:", f)
    print("ok" if not failures else f"{len(failures)} failure(s)")
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
