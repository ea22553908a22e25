#!/usr/bin/python3
"""scripts/swirl_frames.py (issue 22's film of the non-affine motion).

1. Its trajectories on constructed frames: a jittered lattice of 60 points in a periodic box of
   length 8 under a pure shear, x = x0 + g y t wrapped into [0, 8), over 6 frames in which the
   top rows cross the periodic boundary. Every non-affine trajectory is zero (to 1e-12 of the
   box): the unwrapping and the binned mean displacement take out the whole shear (without the
   unwrapping, a crossing point's step would be off by the period). The same with one point moved up by
   0.05 between frames 2 and 3: it ends with a y-trajectory of exactly 0.05 (only x is corrected).
2. End to end on the tiny sweep (12 bubbles): swirl_frames.py continues its final state for
   wall strain 0.2 at 200 1/s with 4 frames: 5 snapshots, 5 frame PNGs, the GIF and the
   trajectory figure; the continuation's first snapshot is at the state's own step (2000, a multiple
   of the 250-step interval); frames.csv's
   rms speed and correlation length (the script's own Python, from the snapshots) equal the
   engine's swirl.csv at the steps both have, to 1e-6 of the value (the snapshots' and CSVs'
   printing keeps more digits); --redraw draws the film again without the engine; it refuses an
   --out that exists.

  tests/swirl_frames_check.py SHEAR_BINARY WORKDIR
"""
import glob
import json
import math
import os
import random
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(ROOT, "scripts"))
from tiny_sweep import tiny_sweep  # noqa: E402
import swirl_frames  # noqa: E402
from check_report import finish  # noqa: E402


def constructed(failures):
    rng = random.Random(5)
    L, H, g = 8.0, 6.0, 0.7
    base = [(i + 0.3 * rng.random(), 0.5 + j + 0.3 * rng.random()) for i in range(8) for j in range(5)]
    base += [(i + 0.5 + 0.2 * rng.random(), 0.2 + 1.2 * j) for i in range(4) for j in range(5)]
    def make(moved):
        frames = []
        for k in range(6):
            t = 0.5 * k
            centres = [((x + g * y * t) % L, y + (0.05 if (n == moved and k >= 3) else 0.0))
                       for n, (x, y) in enumerate(base)]
            frames.append({"centres": centres, "walls": (0.0, H), "x": (0.0, L)})
        return frames
    frames = make(None)
    crossings = sum(1 for n in range(len(base)) for a, b in zip(frames, frames[1:])
                    if b["centres"][n][0] < a["centres"][n][0])
    if crossings == 0:
        failures.append("the constructed shear crosses no periodic boundary")
    paths = swirl_frames.trajectories(frames, bins=6)
    worst = max(math.hypot(*p) for path in paths for p in path)
    if worst > 1e-12 * L:
        failures.append(f"pure shear: non-affine trajectory {worst:.3g}, want 0 ({crossings} crossings)")
    paths = swirl_frames.trajectories(make(7), bins=6)
    if abs(paths[7][-1][1] - 0.05) > 1e-12:
        failures.append(f"moved point: y-trajectory {paths[7][-1][1]:.15g}, want 0.05")
    return crossings, worst


def end_to_end(shear, work, failures):
    os.makedirs(work)
    c = tiny_sweep(protocol={"rates": [200.0], "hold": 0.002},
                   observables=[{"type": "swirl", "every": 500}])
    cfg = os.path.join(work, "tiny.json")
    json.dump(c, open(cfg, "w"))
    sweep = os.path.join(work, "sweep")
    r = subprocess.run([shear, "--config", cfg, "--out", sweep], capture_output=True, text=True)
    if r.returncode != 0:
        failures.append(f"tiny sweep: rc {r.returncode}: {r.stderr[-2000:]}")
        return
    state = json.load(open(os.path.join(sweep, "final_state.json")))
    out = os.path.join(work, "film")
    cmd = ["/usr/bin/python3", os.path.join(ROOT, "scripts", "swirl_frames.py"),
           os.path.join(sweep, "final_state.json"), "--pipeline", cfg, "--rate", "200", "--strain", "0.2",
           "--frames", "4", "--out", out, "--shear", shear]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        failures.append(f"swirl_frames.py: rc {r.returncode}: {r.stderr[-2000:]}")
        return
    snaps = sorted(glob.glob(os.path.join(out, "run", "snapshots", "*.vtp")))
    if len(snaps) != 5:
        failures.append(f"{len(snaps)} snapshots, want 5")
    elif swirl_frames.snapshot_step(snaps[0]) != state["step"]:
        failures.append(f"first snapshot {os.path.basename(snaps[0])}, want the state's step {state['step']}")
    if len(glob.glob(os.path.join(out, "frames", "frame_*.png"))) != 5:
        failures.append("want 5 frame PNGs")
    sys.path.insert(0, os.path.join(ROOT, "workflow", "scripts"))
    from study_csv import read_csv
    mine = {int(r["step"]): r for r in read_csv(os.path.join(out, "frames.csv"))}
    engine = {int(r["step"]): r for r in read_csv(os.path.join(out, "run", "swirl.csv"))}
    common = sorted(set(mine) & set(engine))
    if len(common) < 2:
        failures.append(f"frames.csv and swirl.csv share {len(common)} steps, want 2 or more")
    for step in common:
        for a, b in (("nonaffine_speed", "nonaffine_speed"), ("correlation_length", "correlation_length")):
            x, y = float(mine[step][a]), float(engine[step][b])
            if not abs(x - y) <= 1e-6 * abs(y):
                failures.append(f"step {step}: {a} {x:.10g} (script) against {y:.10g} (swirl.csv)")
    for f in ("swirl.gif", "trajectories.png"):
        if not os.path.exists(os.path.join(out, f)):
            failures.append(f"no {f}")
    redraw = ["/usr/bin/python3", os.path.join(ROOT, "scripts", "swirl_frames.py"), "--redraw", "--out", out,
              "--magnify", "2"]
    r = subprocess.run(redraw, capture_output=True, text=True)
    if r.returncode != 0 or len(glob.glob(os.path.join(out, "frames", "frame_*.png"))) != 5 \
            or "non-affine displacements over the film" not in r.stdout:
        failures.append(f"--redraw: rc {r.returncode}: {r.stdout[-500:]} {r.stderr[-1000:]}")
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode == 0 or "exists" not in r.stderr:
        failures.append(f"a second run into the same --out: rc {r.returncode}, stderr {r.stderr!r}")


def main(shear, work):
    shutil.rmtree(work, ignore_errors=True)
    failures = []
    crossings, worst = constructed(failures)
    end_to_end(shear, work, failures)
    finish(failures, f"ok: pure shear over {crossings} periodic crossings leaves {worst:.2g} of non-affine trajectory; "
                     "the moved point's y-trajectory is exact; the tiny film has its 5 frames, GIF and trajectories", work=work)


if __name__ == "__main__":
    main(*sys.argv[1:3])
