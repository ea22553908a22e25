#!/usr/bin/python3
"""A picture of where the guard stopped a run: the last valid state around the bubble its
message names (docs/study.md, "What sets region D"). Reads RUN_DIR's sweep.log for the guard's
last error line ("node N of bubble A is inside bubble B", and "bubble C folded at its node K"
where it found a fold), RUN_DIR's last_valid_state.json(.gz) and the box's period from
RUN_DIR's pipeline.json. Draws every bubble whose centre lies within --window of the folded (or
entered) bubble, each moved to its periodic image nearest to it; the folded bubble's segments
coloured by the surface material they hold against their share (segment_weight), the fold's
node and the crossing node marked. Writes --out (PNG) and prints its path.

  fold_picture.py RUN_DIR --out docs/figures/region_d/fold_V_redist_quarter.png [--window 4] [--dpi 110]
"""
import argparse
import json
import os
import re
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "python"))
from dysmal.io import read_state  # noqa: E402

STOP = re.compile(r"node (\d+) of bubble (\d+) is inside bubble (\d+)")
SELF = re.compile(r"bubble (\d+) intersects itself \(segments (\d+) and (\d+)\)")
FOLD = re.compile(r"bubble (\d+) folded at its node (\d+)")


def guard_stop(run_dir):
    """(the guard's last error line, its numbers) from run_dir/sweep.log; exits when none. The
    line is a node inside another bubble ("node N of bubble A is inside bubble B") or an outline
    across itself ("bubble A intersects itself (segments J and K)"), either with the fold the
    guard found ("bubble C folded at its node K") or without."""
    path = os.path.join(run_dir, "sweep.log")
    line = None
    try:
        with open(path, errors="replace") as f:
            for text in f:
                if "[error]" in text and (STOP.search(text) or SELF.search(text)):
                    line = text.split("] ", 2)[-1].strip()
    except OSError as e:
        sys.exit(f"fold_picture.py: error: {path}: {e.strerror}")
    if line is None:
        sys.exit(f"fold_picture.py: error: {path} has no guard stop of the form "
                 "'node N of bubble A is inside bubble B' or 'bubble A intersects itself' (did the run stop?)")
    fold = FOLD.search(line)
    stop = {"node": None, "bubble": None, "entered": None, "segments": None,
            "folded": int(fold.group(1)) if fold else None,
            "fold_node": int(fold.group(2)) if fold else None}
    if STOP.search(line):
        stop["node"], stop["bubble"], stop["entered"] = (int(g) for g in STOP.search(line).groups())
    else:
        b, j, k = (int(g) for g in SELF.search(line).groups())
        stop["bubble"], stop["entered"], stop["segments"] = b, b, (j, k)
    return line, stop


def state_path(run_dir):
    for name in ("last_valid_state.json.gz", "last_valid_state.json"):
        if os.path.exists(os.path.join(run_dir, name)):
            return os.path.join(run_dir, name)
    sys.exit(f"fold_picture.py: error: {run_dir} has no last_valid_state.json(.gz)")


def period(run_dir):
    try:
        with open(os.path.join(run_dir, "pipeline.json")) as f:
            box = json.load(f)["scene"]["box"]
    except (OSError, ValueError, KeyError):
        return 0.0
    return float(box.get("length_x", 0.0)) if box.get("periodic_x") else 0.0


def centre(b):
    return sum(b["x"]) / len(b["x"]), sum(b["y"]) / len(b["y"])


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run_dir")
    ap.add_argument("--out", required=True)
    ap.add_argument("--dpi", type=int, default=110)
    ap.add_argument("--window", type=float, default=4.0,
                    help="half-width of the view in mean bubble diameters (default 4)")
    a = ap.parse_args()
    if os.path.exists(a.out):
        sys.exit(f"fold_picture.py: error: {a.out} exists; remove it or give another --out")
    line, stop = guard_stop(a.run_dir)
    state = read_state(state_path(a.run_dir))
    bubbles = state["bubbles"]
    focus = stop["folded"] if stop["folded"] is not None else stop["entered"]
    if not 0 <= focus < len(bubbles):
        sys.exit(f"fold_picture.py: error: the log names bubble {focus}; the state has {len(bubbles)}")
    length = period(a.run_dir)
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.collections import LineCollection

    diameter = 2 * sum(b["nominal_radius"] for b in bubbles) / len(bubbles)
    cx, cy = centre(bubbles[focus])
    fig, axes = plt.subplots(1, 2, figsize=(12, 6))
    marks = {}
    for ax, half in zip(axes, (a.window * diameter, 0.35 * diameter)):
        for k, b in enumerate(bubbles):
            bx, by = centre(b)
            shift = round((cx - bx) / length) * length if length > 0 else 0.0
            if abs(bx + shift - cx) > a.window * diameter + diameter or abs(by - cy) > a.window * diameter + diameter:
                continue
            xs = [(x + shift) * 1e3 for x in b["x"]] + [(b["x"][0] + shift) * 1e3]
            ys = [y * 1e3 for y in b["y"]] + [b["y"][0] * 1e3]
            if k == focus:
                segs = [[(xs[i], ys[i]), (xs[i + 1], ys[i + 1])] for i in range(len(b["x"]))]
                # segment_weight: the segment's surface material over its share (mean 1); a
                # state without material (model version 1): the segment's length over the mean
                if "segment_weight" in b:
                    colour, what = list(b["segment_weight"]), "a segment's surface material over its share"
                else:
                    lengths = [((xs[i + 1] - xs[i]) ** 2 + (ys[i + 1] - ys[i]) ** 2) ** 0.5 for i in range(len(segs))]
                    mean = sum(lengths) / len(lengths)
                    colour, what = [v / mean for v in lengths], "a segment's length over the mean"
                lc = LineCollection(segs, array=colour, cmap="viridis", linewidths=2.5)
                ax.add_collection(lc)
                ax.plot(xs[:-1], ys[:-1], ".", color="0.2", ms=3)
                if stop["fold_node"] is not None:
                    i = stop["fold_node"]
                    marks["fold"] = (xs[i], ys[i])
                    ax.plot([xs[i]], [ys[i]], "o", mfc="none", mec="red", ms=12,
                            label=f"fold: node {i} of bubble {k}")
            else:
                ax.plot(xs, ys, "-", color="0.55", lw=0.8)
            if k == stop["bubble"] and stop["segments"] is not None:
                for n, j in enumerate(stop["segments"]):
                    ax.plot(xs[j:j + 2], ys[j:j + 2], "-", color="red", lw=1.2,
                            label="the segments that cross" if n == 0 else None)
                marks.setdefault("node", (xs[stop["segments"][0]], ys[stop["segments"][0]]))
            if k == stop["bubble"] and stop["node"] is not None:
                i = stop["node"]
                marks["node"] = (xs[i], ys[i])
                ax.plot([xs[i]], [ys[i]], "x", color="red", ms=10,
                        label=f"node {i} of bubble {k}, inside bubble {stop['entered']}")
        ox, oy = (marks.get("fold") or marks.get("node") or (cx * 1e3, cy * 1e3)) if ax is axes[1] \
            else (cx * 1e3, cy * 1e3)
        ax.set_xlim(ox - half * 1e3, ox + half * 1e3)
        ax.set_ylim(oy - half * 1e3, oy + half * 1e3)
        ax.set_aspect("equal")
        ax.set_xlabel("x (mm)")
        ax.set_ylabel("y (mm)")
        ax.legend(loc="upper right", fontsize=8)
    fig.colorbar(lc, ax=axes, shrink=0.7, label=f"bubble {focus}: {what}")
    run = os.path.basename(os.path.normpath(a.run_dir))
    axes[0].set_title(f"{run}: last valid state, t = {state['time']:.6g} s", fontsize=10)
    axes[1].set_title("around the fold" if "fold" in marks else "around the crossing node", fontsize=10)
    fig.savefig(a.out, dpi=a.dpi)
    print(a.out)
    fold = (f"bubble {stop['folded']} at its node {stop['fold_node']}" if stop["folded"] is not None
            else "none named")
    if stop["node"] is not None:
        print(f"crossing: node {stop['node']} of bubble {stop['bubble']} inside bubble {stop['entered']}; "
              f"fold: {fold}")
    else:
        j, k = stop["segments"]
        print(f"crossing: bubble {stop['bubble']} across itself, segments {j} and {k}; fold: {fold}")
    print(line.split(" Likely cause")[0])


if __name__ == "__main__":
    main()
