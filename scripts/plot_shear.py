#!/usr/bin/python3
"""Figures of one or several shear runs (directories written by `shear`):
  flow_curve.png        stress against wall and foam shear rate (SI), and tau<d>/sigma against Ca
  layering.png          layering map: centroid-y histogram per rate, rates along the bottom
  order.png             deformation and nematic order against dimensionless stress
  snapshot.png          the last state's bubbles with their second-moment ellipses
Usage: plot_shear.py RUN_DIR [RUN_DIR ...] [--out FIG_DIR]   (default FIG_DIR: the first run)"""
import argparse
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Ellipse, Polygon  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from shape import ellipse_of  # noqa: E402  (the engine's ellipse fit, one for every script)


def read_csv(path):
    with open(path) as f:
        rows = list(csv.reader(line for line in f if not line.startswith("#")))
    return {h: [float(r[i]) for r in rows[1:]] for i, h in enumerate(rows[0])}


def flow_curve(runs, out):
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.2))
    for d in runs:
        s = read_csv(os.path.join(d, "summary.csv"))
        label = os.path.basename(os.path.normpath(d))
        ax1.errorbar(s["wall_shear_rate"], s["shear_stress"], yerr=s["shear_stress_std"], fmt="o-", ms=4,
                     label=f"{label}: wall rate")
        # The foam rate's spread (std of the single profiles' slopes), where the summary has it.
        xerr = s["foam_shear_rate_std"] if "foam_shear_rate_std" in s else None
        ax1.errorbar(s["foam_shear_rate"], s["shear_stress"], xerr=xerr, fmt="s--", ms=3, capsize=2,
                     label=f"{label}: foam rate")
        ax2.plot(s["capillary_number"], s["stress_dimless"], "o-", ms=4, label=label)
    for ax in (ax1, ax2):
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.legend(fontsize=7)
    ax1.set(xlabel="shear rate (1/s)", ylabel="wall shear stress (Pa)", title="flow curve")
    ax2.set(xlabel="Ca = mu gamma_foam <d> / sigma", ylabel="tau <d> / sigma", title="dimensionless")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "flow_curve.png"), dpi=110)


def layering(run, out):
    d = read_csv(os.path.join(run, "layering.csv"))
    rates = sorted(set(d["wall_shear_rate"]), reverse=True)
    ys = sorted(set(d["y"]))
    grid = [[float("nan")] * len(rates) for _ in ys]
    for r, y, f in zip(d["wall_shear_rate"], d["y"], d["fraction"]):
        grid[ys.index(y)][rates.index(r)] = f
    fig, ax = plt.subplots(figsize=(7, 4))
    im = ax.imshow(grid, origin="lower", aspect="auto", cmap="viridis",
                   extent=(-0.5, len(rates) - 0.5, ys[0] * 1e3, ys[-1] * 1e3))
    ax.set_xticks(range(len(rates)))
    ax.set_xticklabels([f"{r:.3g}" for r in rates], rotation=60, fontsize=7)
    ax.set(xlabel="wall shear rate (1/s)", ylabel="centroid y (mm)", title="layering")
    fig.colorbar(im, ax=ax, label="fraction of bubbles")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "layering.png"), dpi=110)


def order(runs, out):
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4))
    for d in runs:
        s = read_csv(os.path.join(d, "summary.csv"))
        label = os.path.basename(os.path.normpath(d))
        ax1.plot(s["stress_dimless"], s["deformation"], "o-", ms=4, label=label)
        ax2.plot(s["stress_dimless"], s["nematic_order"], "o-", ms=4, label=label)
    ax1.set(xscale="log", xlabel="tau <d> / sigma", ylabel="deformation a/b - 1")
    ax2.set(xscale="log", xlabel="tau <d> / sigma", ylabel="nematic order S")
    ax1.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "order.png"), dpi=110)


def snapshot(run, out):
    with open(os.path.join(run, "final_state.json")) as f:
        state = json.load(f)
    with open(os.path.join(run, "pipeline.json")) as f:
        box = json.load(f)["scene"]["box"]
    fig, ax = plt.subplots(figsize=(10, 10 * box["height_y"] / box["length_x"] + 0.6))
    for b in state["bubbles"]:
        xs, ys = [x * 1e3 for x in b["x"]], [y * 1e3 for y in b["y"]]
        ax.add_patch(Polygon(list(zip(xs, ys)), closed=True, fc="#cfe3f7", ec="#2b5d8a", lw=0.6))
        (cx, cy), a, bb, th = ellipse_of(xs, ys)
        ax.add_patch(Ellipse((cx, cy), 2 * a, 2 * bb, angle=math.degrees(th), fill=False, ec="#c0392b", lw=0.7))
    for w in state["walls"]:
        ax.axhline(w["y"] * 1e3, color="k", lw=2)
    ax.set_xlim(-1, box["length_x"] * 1e3 + 1)
    ax.set_ylim(-0.3, box["height_y"] * 1e3 + 0.3)
    ax.set_aspect("equal")
    ax.set(xlabel="x (mm)", ylabel="y (mm)", title=f"t = {state['time']:.4g} s: bubbles and their ellipses")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "snapshot.png"), dpi=110)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--out")
    args = ap.parse_args()
    out = args.out or args.runs[0]
    os.makedirs(out, exist_ok=True)
    flow_curve(args.runs, out)
    order(args.runs, out)
    layering(args.runs[0], out)
    snapshot(args.runs[0], out)
    for name in ("flow_curve.png", "order.png", "layering.png", "snapshot.png"):
        print(f"figure: {os.path.join(out, name)}")


if __name__ == "__main__":
    main()
