#!/usr/bin/python3
"""A film of the non-affine motion (issue 22's pictures): continue a study's foam from one of its
states for a short wall strain with snapshots, then draw every snapshot's bubbles coloured by
their non-affine speed, the frames as a GIF, and the bubbles' non-affine trajectories.

  /usr/bin/python3 scripts/swirl_frames.py SOURCE --pipeline SWEEP.json --rate R --out DIR
      [--strain 1] [--frames 20] [--threads 1] [--magnify 5] [--shear build/shear]
  /usr/bin/python3 scripts/swirl_frames.py --redraw --out DIR [--magnify M]   (draw DIR's film again)

SOURCE is a sweep's `checkpoint.dat` or a state JSON (`final_state.json`, `relaxed_state.json`,
or a finished study's `final_state.json.gz`):
its positions, velocities, forces, masses and outline weights are the continuation's start (the
checkpoint's `state`, written out as DIR/state.json). SWEEP.json is the run's sweep pipeline
(materials, forces, redistribution, integrator), whose protocol is replaced by one hold at the
wall rate R (1/s) for the wall strain asked and whose observables by `snapshots` and `swirl`.
The snapshots come every hold/FRAMES steps, at the multiples of that interval (the engine counts
steps from the run's start, so a state at step S gets its first snapshot at the first multiple
at or after S): FRAMES of them, or FRAMES + 1 where S is a multiple. DIR must not exist. It gets the pipeline, the run
(DIR/run/, with swirl.csv and the snapshots), frames/frame_NN.png, swirl.gif,
trajectories.png and frames.csv: per snapshot the rms non-affine speed and the correlation
length of the non-affine velocity (the `swirl` observable's, so both equal swirl.csv's where a
sample falls on a snapshot's step), and the correlation lengths of its x and y components alone.

The non-affine velocity of a bubble is plot_nonaffine.py's (the `swirl` observable's): its
nodes' mean velocity minus the binned mean flow at its height. Its non-affine trajectory is the
sum, frame to frame, of its centroid's displacement minus the binned mean displacement at its
height (the same construction, applied to displacements, with x unwrapped across the periodic
boundary): what is left when the mean shear's own advection is taken out. trajectories.png draws
each bubble's, magnified (--magnify), from its centroid in the first frame; a collective swirl
shows as neighbouring trajectories curling together, a cage rattle as short tangles. The script
also prints the correlation length of these displacements at the film's end (the velocities'
construction, from the first frame's centres): a swirl that drifts slowly correlates them over
its size even where fast local rearrangements set the instantaneous velocity's.
"""
import argparse
import copy
import glob
import gzip
import json
import math
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import plot_nonaffine as pn  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def fail(msg):
    sys.exit(f"swirl_frames.py: error: {msg}")


def read_state(path):
    with (gzip.open(path, "rb") if path.endswith(".gz") else open(path, "rb")) as f:
        head = f.read(19)
        f.seek(0)
        if head.startswith(b"dysmal-checkpoint-"):
            f.readline()
            doc = json.loads(f.read())
            if "state" not in doc:
                fail(f"{path}: a checkpoint without a state")
            return doc["state"]
        doc = json.loads(f.read())
    if doc.get("format") != "dysmal-state-1":
        fail(f"{path}: not a dysmal state (format {doc.get('format')!r}) nor a checkpoint")
    return doc


def make_pipeline(sweep, state_path, rate, strain, frames, threads):
    p = copy.deepcopy(sweep)
    dt = p["integrator"]["dt"]
    hold = strain / rate
    steps = round(hold / dt)
    every = steps // frames
    if every < 1:
        fail(f"{frames} frames over {steps} steps")
    p["scene"] = {"box": sweep["scene"]["box"], "state": os.path.abspath(state_path)}
    p["protocol"] = {"rates": [rate], "hold": every * frames * dt, "transient": 0.0,
                     "checkpoint_every": every * frames * dt}
    swirl = next((o for o in sweep.get("observables", []) if o.get("type") == "swirl"), {"type": "swirl"})
    p["observables"] = [swirl, {"type": "snapshots", "every": every}]
    p["threads"] = threads
    p.pop("output", None)
    p["description"] = (f"swirl_frames.py: {strain:g} wall strain at {rate:g} 1/s from {state_path}, "
                        f"a snapshot every {every} steps")
    for key in ("preset", "preset_applied", "foam_relaxation"):
        p.pop(key, None)
    return p


def snapshot_step(path):
    """The step a snapshot was written at, from its name (snap_NNNNNNNNNN.vtp)."""
    return int(os.path.basename(path).split("_")[1].split(".")[0])


def bubbles(snapshot):
    points, velocity, rings, (y0, y1), (xmin, xmax) = pn.read(snapshot)
    centres, vels, polys = [], [], []
    for ring in rings:
        poly = [points[i] for i in ring]
        polys.append(poly)
        centres.append(pn.centroid(poly))
        vs = [velocity[i] for i in ring]
        vels.append((sum(v[0] for v in vs) / len(vs), sum(v[1] for v in vs) / len(vs)))
    return {"centres": centres, "vels": vels, "polys": polys, "walls": (y0, y1), "x": (xmin, xmax)}


def trajectories(frames, bins):
    """Per bubble, the cumulative non-affine displacement at every frame (module docstring)."""
    period = frames[0]["x"][1] - frames[0]["x"][0]
    n = len(frames[0]["centres"])
    paths = [[(0.0, 0.0)] for _ in range(n)]
    for a, b in zip(frames, frames[1:]):
        if len(b["centres"]) != n:
            fail("the bubble count changed between snapshots")
        d = []
        for (xa, ya), (xb, yb) in zip(a["centres"], b["centres"]):
            dx = xb - xa
            dx -= period * round(dx / period)
            d.append((dx, yb - ya))
        mid = [(xa, (ya + yb) / 2) for (xa, ya), (_, yb) in zip(a["centres"], b["centres"])]
        u = pn.nonaffine(mid, d, *a["walls"], bins)
        for i in range(n):
            px, py = paths[i][-1]
            paths[i].append((px + u[i][0], py + u[i][1]))
    return paths


def correlation_length(centres, u, period, dr, r_max, component=None):
    """The `swirl` observable's correlation length (observables/Swirl.cc, correlation_length):
    C(r) = <u_i . u_j> / <u . u> over pairs in bins of dr up to r_max (minimum image in x), the
    first r where C falls below 1/e, interpolated linearly between bin centres from C(0) = 1;
    r_max when it never does, 0 for a zero field. With component 0 or 1, the same for u_x u_x or
    u_y u_y alone: a layer sliding past the mean flow correlates u_x along the layers and leaves
    u_y alone, a swirl correlates both."""
    n = len(centres)
    dot = ((lambda a, b: a[0] * b[0] + a[1] * b[1]) if component is None
           else (lambda a, b: a[component] * b[component]))
    self = sum(dot(v, v) for v in u) / n
    if not self > 0:
        return 0.0
    bins = max(1, math.ceil(r_max / dr))
    total, count = [0.0] * bins, [0] * bins
    for i in range(n):
        xi, yi = centres[i]
        for j in range(i + 1, n):
            dx = centres[j][0] - xi
            if period > 0:
                dx -= period * round(dx / period)
            r = math.hypot(dx, centres[j][1] - yi)
            if r >= r_max:
                continue
            k = min(bins - 1, int(r / dr))
            total[k] += dot(u[i], u[j])
            count[k] += 1
    r_prev, c_prev, target = 0.0, 1.0, math.exp(-1.0)
    for k in range(bins):
        if count[k] == 0:
            continue
        r, c = (k + 0.5) * dr, total[k] / count[k] / self
        if c < target:
            return r_prev + (c_prev - target) / (c_prev - c) * (r - r_prev)
        r_prev, c_prev = r, c
    return r_max


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("source", nargs="?")
    ap.add_argument("--pipeline", help="the run's sweep pipeline JSON")
    ap.add_argument("--rate", type=float, help="wall shear rate (1/s)")
    ap.add_argument("--strain", type=float, default=1.0, help="wall strain to run (1)")
    ap.add_argument("--frames", type=int, default=20)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--bins", type=int, default=20)
    ap.add_argument("--magnify", type=float, default=5.0, help="scale of the drawn trajectories (5)")
    ap.add_argument("--correlation-bin", type=float, default=None,
                    help="bin of C(r) over <d> (default: the pipeline's swirl observable's, 0.25)")
    ap.add_argument("--out", required=True)
    ap.add_argument("--redraw", action="store_true",
                    help="draw OUT's film again (e.g. with another --magnify), without running the engine")
    ap.add_argument("--shear", default=os.path.join(ROOT, "build", "shear"))
    a = ap.parse_args()
    if not a.magnify > 0:
        fail("--magnify must be positive")
    run = os.path.join(a.out, "run")
    state_path, pipe_path = os.path.join(a.out, "state.json"), os.path.join(a.out, "pipeline.json")
    if a.redraw:
        # the film made before: its pipeline, state and snapshots; the drawings are made again
        for path in (state_path, pipe_path, os.path.join(run, "snapshots")):
            if not os.path.exists(path):
                fail(f"--redraw: {path} does not exist (make the film first, without --redraw)")
        state = read_state(state_path)
        pipe = json.load(open(pipe_path))
        a.rate = pipe["protocol"]["rates"][0]
        for old in glob.glob(os.path.join(a.out, "frames", "frame_*.png")):
            os.remove(old)
        os.makedirs(os.path.join(a.out, "frames"), exist_ok=True)
    else:
        if a.source is None or a.pipeline is None or a.rate is None:
            fail("SOURCE, --pipeline and --rate are needed (or --redraw DIR's film)")
        if not (a.rate > 0 and a.strain > 0 and a.frames >= 2):
            fail("--rate and --strain must be positive, --frames at least 2")
        if os.path.exists(a.out):
            fail(f"{a.out} exists; remove it, give another --out, or --redraw its film")
        if not os.path.exists(a.shear):
            fail(f"{a.shear} not found: build first (scripts/build.sh)")
        state = read_state(a.source)
        sweep = json.load(open(a.pipeline))
        os.makedirs(os.path.join(a.out, "frames"))
        json.dump(state, open(state_path, "w"))
        pipe = make_pipeline(sweep, state_path, a.rate, a.strain, a.frames, a.threads)
        json.dump(pipe, open(pipe_path, "w"), indent=2)
        print(f"swirl_frames.py: {a.strain:g} wall strain at {a.rate:g} 1/s from t = {state.get('time', 0):.4g} s "
              f"into {run}", file=sys.stderr)
        rc = subprocess.run([a.shear, "--config", pipe_path, "--out", run, "--threads", str(a.threads)]).returncode
        if rc != 0:
            fail(f"shear exited {rc}")
    snaps = sorted(glob.glob(os.path.join(run, "snapshots", "*.vtp")))
    if len(snaps) < 2:
        fail(f"{len(snaps)} snapshots in {run}/snapshots")
    frames = [bubbles(s) for s in snaps]
    steps = [snapshot_step(s) for s in snaps]
    times = [step * pipe["integrator"]["dt"] for step in steps]

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.animation import PillowWriter
    from matplotlib.collections import PolyCollection

    y0, y1 = frames[0]["walls"]
    xmin, xmax = frames[0]["x"]
    wall_speed = a.rate * (y1 - y0)
    swirl = next(o for o in pipe["observables"] if o["type"] == "swirl")
    d_mean = 2 * sum(b["nominal_radius"] for b in state["bubbles"]) / len(state["bubbles"])
    dr = (a.correlation_bin or swirl.get("correlation_bin", 0.25)) * d_mean
    period = xmax - xmin if pipe["scene"]["box"].get("periodic_x") else 0.0
    r_max = 0.5 * min(period if period > 0 else math.inf, y1 - y0)
    lengths = []
    fig, ax = plt.subplots(figsize=(10, 10 * (y1 - y0) / (xmax - xmin) + 1.0))
    writer = PillowWriter(fps=5)
    rms_all = []
    with writer.saving(fig, os.path.join(a.out, "swirl.gif"), dpi=70):
        for k, (fr, t) in enumerate(zip(frames, times)):
            ax.clear()
            u = pn.nonaffine(fr["centres"], fr["vels"], y0, y1, a.bins)
            speed = [math.hypot(*w) for w in u]
            rms = math.sqrt(sum(s * s for s in speed) / len(speed))
            rms_all.append(rms)
            lengths.append([correlation_length(fr["centres"], u, period, dr, r_max, c) for c in (None, 0, 1)])
            coll = PolyCollection([[(x * 1e3, y * 1e3) for x, y in p] for p in fr["polys"]],
                                  array=[s / wall_speed for s in speed], cmap="viridis", edgecolors="0.3",
                                  linewidths=0.3)
            coll.set_clim(0, 0.3)
            ax.add_collection(coll)
            ax.quiver([c[0] * 1e3 for c in fr["centres"]], [c[1] * 1e3 for c in fr["centres"]],
                      [w[0] for w in u], [w[1] for w in u], color="tab:red", width=0.0015,
                      scale=5 * wall_speed, scale_units="width")
            pn.box_axes(ax, y0, y1, xmin, xmax)
            ax.set_title(f"t = {t:.3f} s, wall strain {a.rate * (t - times[0]):.2f} at {a.rate:.3g} 1/s: "
                         f"non-affine speed over the walls' {wall_speed:.3g} m/s (colour 0-0.3), rms {rms:.3g} m/s",
                         fontsize=8)
            fig.savefig(os.path.join(a.out, "frames", f"frame_{k:02d}.png"), dpi=110)
            writer.grab_frame()
    plt.close(fig)

    paths = trajectories(frames, a.bins)
    fig, ax = plt.subplots(figsize=(10, 10 * (y1 - y0) / (xmax - xmin) + 1.0))
    coll = PolyCollection([[(x * 1e3, y * 1e3) for x, y in p] for p in frames[0]["polys"]], facecolors="0.93",
                          edgecolors="0.6", linewidths=0.3)
    ax.add_collection(coll)
    for (cx, cy), path in zip(frames[0]["centres"], paths):
        ax.plot([(cx + a.magnify * px) * 1e3 for px, py in path], [(cy + a.magnify * py) * 1e3 for px, py in path],
                lw=0.8, color="tab:blue")
    ends = [path[-1] for path in paths]
    rms_end = math.sqrt(sum(x * x + y * y for x, y in ends) / len(ends))
    pn.box_axes(ax, y0, y1, xmin, xmax)
    ax.set_title(f"non-affine trajectories over wall strain {a.rate * (times[-1] - times[0]):.2f} at {a.rate:.3g} 1/s, "
                 f"x{a.magnify:g}, from {len(frames)} snapshots; rms end displacement {rms_end / d_mean:.3f} <d>",
                 fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "trajectories.png"), dpi=130)
    print(f"frames: {len(frames)}, rms non-affine speed {min(rms_all):.3g}-{max(rms_all):.3g} m/s; "
          f"rms non-affine displacement at the end {rms_end / d_mean:.3f} <d> (nominal <d> = {d_mean * 1e3:.4g} mm)")
    # The same correlation length of the whole film's non-affine displacements, from the first
    # frame's centres: slow collective drifts (swirls) correlate here even where fast local
    # rearrangements dominate the instantaneous velocity.
    disp = [correlation_length(frames[0]["centres"], ends, period, dr, r_max, c) / d_mean for c in (None, 0, 1)]
    print(f"correlation length over <d> of the non-affine displacements over the film: {disp[0]:.3g} (all), "
          f"{disp[1]:.3g} (x alone), {disp[2]:.3g} (y alone)")
    with open(os.path.join(a.out, "frames.csv"), "w") as f:
        f.write("step,time,nonaffine_speed,correlation_length,correlation_length_x,correlation_length_y\n")
        for step, t, rms, ls in zip(steps, times, rms_all, lengths):
            f.write(f"{step},{t:.12g},{rms:.10g}," + ",".join(f"{v:.10g}" for v in ls) + "\n")
    mean = [sum(ls[c] for ls in lengths) / len(lengths) / d_mean for c in range(3)]
    print(f"correlation length over <d> (nominal {d_mean * 1e3:.4g} mm), mean of the frames: {mean[0]:.3g} "
          f"(u), {mean[1]:.3g} (u_x alone), {mean[2]:.3g} (u_y alone)")
    print(f"figures: {a.out}/frames/, {a.out}/swirl.gif, {a.out}/trajectories.png; per frame: {a.out}/frames.csv")


if __name__ == "__main__":
    main()
