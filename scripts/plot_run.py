#!/usr/bin/python3
"""Plots a dysmal-run output directory: energy terms, contacts and film thickness, bubble
deformation against time. Writes <dir>/run.png and prints its path."""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    with open(path) as f:
        rows = [r for r in csv.reader(line for line in f if not line.startswith("#"))]
    head, body = rows[0], rows[1:]
    return {h: [float(r[i]) for r in body] for i, h in enumerate(head)}


def main(run_dir):
    panels = []
    for name in ("energy.csv", "contacts.csv", "bubble_shape.csv"):
        if os.path.exists(os.path.join(run_dir, name)):
            panels.append((name, read(os.path.join(run_dir, name))))
    if not panels:
        sys.exit(f"no CSV outputs in {run_dir}")
    fig, axes = plt.subplots(len(panels), 1, figsize=(7, 3 * len(panels)), sharex=True)
    axes = axes if len(panels) > 1 else [axes]
    for ax, (name, d) in zip(axes, panels):
        t = [x * 1e3 for x in d["time"]]
        if name == "energy.csv":
            for key in d:
                if key.startswith("potential_") or key == "kinetic":
                    base = d[key][0]
                    ax.plot(t, [v - base for v in d[key]], label=key + " (minus initial)")
            ax.set_ylabel("energy change (J)")
        elif name == "contacts.csv":
            film = [v * 1e6 if v < 1 else float("nan") for v in d["min_film_bubble"]]
            ax.plot(t, film, label="minimum bubble-bubble film")
            ax.set_ylabel("film (um)")
        else:
            for b in sorted(set(d["bubble"])):
                idx = [i for i, v in enumerate(d["bubble"]) if v == b]
                ax.plot([t[i] for i in idx], [d["deformation"][i] for i in idx], label=f"bubble {int(b)}")
            ax.set_ylabel("a/b - 1")
        ax.legend(fontsize=7)
    axes[-1].set_xlabel("time (ms)")
    out = os.path.join(run_dir, "run.png")
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print(f"figure: {out}")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "out/two_bubbles")
