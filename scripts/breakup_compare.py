#!/usr/bin/python3
"""The break-up study against the same runs without break-up (issue 23, docs/breakup.md).

The break-up sweeps (workflow/config/breakup_low.yaml, breakup_high.yaml) hold each rate for
0.5 s; the runs without break-up are the top-decade study's (2-s holds). So that the two are
measured alike, the runs without break-up are averaged over the same window of each hold: from
the hold's start plus the transient fraction of the break-up hold to the end of its first
`window` seconds, from their time series (wall_stress.csv, foam_shear_rate.csv, deformation.csv).
Their tau<d>/sigma and Ca = mu gamma <d> / sigma use the foam's own mean nominal diameter, as summary.csv does.

Prints a markdown table per run (rate by rate: stress, foam rate, tau<d>/sigma, Ca, a/b - 1, S,
and, with break-up, the bubbles at the hold's end and their mean radius), and draws one figure:
stress against foam rate, tau<d>/sigma against Ca, a/b - 1 and S against tau<d>/sigma, and the
number of bubbles against time.

  breakup_compare.py --breakup workflow/results/breakup_low [workflow/results/breakup_high]
                     [--reference workflow/results/top_decade] [--runs II V] [--out PNG]
A break-up run that has not finished is used for the holds it has finished.
"""
import argparse
import json
import math
import os
import statistics
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "workflow", "scripts"))
from study_csv import read_csv  # noqa: E402


def f(r, k):
    try:
        return float(r[k])
    except (KeyError, TypeError, ValueError):
        return float("nan")


def mean_in(rows, key, t0, t1):
    xs = [f(r, key) for r in rows if t0 <= f(r, "time") <= t1]
    xs = [x for x in xs if not math.isnan(x)]
    return statistics.mean(xs) if xs else float("nan")


def schedule(pipeline):
    """(rate, hold start, hold length) of each hold of a sweep pipeline's protocol."""
    p = pipeline["protocol"]
    out, t = [], 0.0
    for rate, hold in zip(p["rates"], p["holds"]):
        out.append((rate, t, hold))
        t += hold
    return out


def reference_rows(ref_dir, window, transient):
    """The run without break-up, averaged over each hold's first `window` s less `transient`
    of it, as the break-up sweep's summary averages its own holds."""
    with open(os.path.join(ref_dir, "pipeline.json")) as fh:
        pipe = json.load(fh)
    with open(os.path.join(ref_dir, "final_state.json")) as fh:
        state = json.load(fh)
    d = 2 * statistics.mean(b["nominal_radius"] for b in state["bubbles"])
    sigma, mu = pipe["materials"]["surface_tension"], pipe["materials"]["viscosity"]
    ws = read_csv(os.path.join(ref_dir, "wall_stress.csv"))
    fr = read_csv(os.path.join(ref_dir, "foam_shear_rate.csv"))
    de = read_csv(os.path.join(ref_dir, "deformation.csv"))
    rows = []
    for rate, start, hold in schedule(pipe):
        t0, t1 = start + transient * window, start + min(window, hold)
        tau = mean_in(ws, "stress_mean", t0, t1)
        g = mean_in(fr, "foam_shear_rate", t0, t1)
        rows.append({"wall_shear_rate": rate, "shear_stress": tau, "foam_shear_rate": g,
                     "stress_dimless": tau * d / sigma, "capillary_number": mu * g * d / sigma,
                     "deformation": mean_in(de, "deformation", t0, t1),
                     "nematic_order": mean_in(de, "nematic_order", t0, t1)})
    return rows


def breakup_rows(run_dir):
    rows = read_csv(os.path.join(run_dir, "summary.csv")) if os.path.exists(
        os.path.join(run_dir, "summary.csv")) else []
    with open(os.path.join(run_dir, "pipeline.json")) as fh:
        pipe = json.load(fh)
    health = read_csv(os.path.join(run_dir, "health.csv"))
    sched = schedule(pipe)
    for r, (rate, start, hold) in zip(rows, sched):
        end = [h for h in health if f(h, "time") <= start + hold + 1e-9]
        r["bubbles"] = f(end[-1], "bubbles") if end else float("nan")
    series = [(f(h, "time"), f(h, "bubbles")) for h in health]
    return rows, series, pipe


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--breakup", nargs="+", required=True, help="break-up study results folders")
    ap.add_argument("--reference", default="workflow/results/top_decade")
    ap.add_argument("--runs", nargs="+", default=["II", "V"])
    ap.add_argument("--out", default=None, help="figure (default: the first break-up folder's figures/breakup.png)")
    a = ap.parse_args()
    keys = [("shear_stress", "tau (Pa)", "{:.3g}"), ("foam_shear_rate", "foam rate (1/s)", "{:.3g}"),
            ("stress_dimless", "tau<d>/sigma", "{:.3f}"), ("capillary_number", "Ca", "{:.3g}"),
            ("deformation", "a/b-1", "{:.3f}"), ("nematic_order", "S", "{:.2f}")]
    curves = {}
    for run in a.runs:
        ref_dir = os.path.join(a.reference, f"run_{run}")
        found = [(os.path.basename(os.path.normpath(b)), os.path.join(b, f"run_{run}")) for b in a.breakup]
        found = [(n, d) for n, d in found if os.path.exists(os.path.join(d, "pipeline.json"))]
        if not found or not os.path.exists(os.path.join(ref_dir, "final_state.json")):
            print(f"run {run}: no break-up run or no finished run without break-up yet", file=sys.stderr)
            continue
        for name, d in found:
            rows, series, pipe = breakup_rows(d)
            p = pipe["protocol"]
            window, transient = p["holds"][0], p.get("transient", 0.25)
            ref = reference_rows(ref_dir, window, transient)
            curves[(run, name)] = (ref, rows, series)
            print(f"\n### Run {run}, {name} ({len(rows)} of {len(p['rates'])} holds; without break-up: the top-decade "
                  f"run over each hold's {transient * window:.3g}-{window:.3g} s)\n")
            print("| wall rate (1/s) | " + " | ".join(f"{k[1]} without / with" for k in keys) + " | bubbles |")
            print("|---|" + "---|" * len(keys) + "---|")
            for r0, r1 in zip(ref, rows):
                cells = [f"{fmt.format(f(r0, k))} / {fmt.format(f(r1, k))}" for k, _, fmt in keys]
                print(f"| {f(r1, 'wall_shear_rate'):.4g} | " + " | ".join(cells) + f" | {f(r1, 'bubbles'):.0f} |")
    if not curves:
        sys.exit("breakup_compare.py: error: nothing to compare yet")

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(2, 3, figsize=(13, 7.5))
    panels = [("foam_shear_rate", "shear_stress", "foam shear rate (1/s)", "stress (Pa)", True),
              ("capillary_number", "stress_dimless", "Ca", "tau<d>/sigma", True),
              ("stress_dimless", "deformation", "tau<d>/sigma", "a/b - 1", False),
              ("stress_dimless", "nematic_order", "tau<d>/sigma", "S", False)]
    for ax, (kx, ky, lx, ly, log) in zip(axes.flat, panels):
        for (run, name), (ref, rows, _) in curves.items():
            for rs, style, lab in ((ref[:len(rows)], "o-", f"{run} without"), (rows, "s--", f"{run} {name}")):
                pts = [(f(r, kx), f(r, ky)) for r in rs if f(r, kx) > 0 and not math.isnan(f(r, ky))]
                if pts:
                    ax.plot([p[0] for p in pts], [p[1] for p in pts], style, ms=4, label=lab)
        if log:
            ax.set_xscale("log"), ax.set_yscale("log")
        ax.set_xlabel(lx), ax.set_ylabel(ly)
    axes.flat[0].legend(fontsize=7)
    ax = axes.flat[4]
    for (run, name), (_, _, series) in curves.items():
        ax.plot([s[0] for s in series], [s[1] for s in series], label=f"{run} {name}")
    ax.set_xlabel("time (s)"), ax.set_ylabel("bubbles"), ax.legend(fontsize=7)
    ax = axes.flat[5]  # the size distribution at the end (final_state.json) against the start
    drawn = set()
    for b in a.breakup:
        for run in a.runs:
            for label, path in ((f"{run} without", os.path.join(a.reference, f"run_{run}", "final_state.json")),
                                (f"{run} {os.path.basename(os.path.normpath(b))}",
                                 os.path.join(b, f"run_{run}", "final_state.json"))):
                if os.path.exists(path) and label not in drawn:
                    drawn.add(label)
                    with open(path) as fh:
                        radii = [1e3 * x["nominal_radius"] for x in json.load(fh)["bubbles"]]
                    ax.hist(radii, bins=30, range=(0.3, 1.2), histtype="step", label=f"{label} ({len(radii)})")
    ax.set_xlabel("nominal radius at the end (mm)"), ax.set_ylabel("bubbles"), ax.legend(fontsize=7)
    fig.suptitle("Break-up (issue 23): the same runs with and without bubbles that break")
    fig.tight_layout()
    out = a.out or os.path.join(a.breakup[0], "figures", "breakup.png")
    os.makedirs(os.path.dirname(out), exist_ok=True)
    fig.savefig(out, dpi=120)
    print(f"\nfigure: {out}")


if __name__ == "__main__":
    main()
