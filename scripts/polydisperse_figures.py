#!/usr/bin/python3
"""The polydisperse study's comparison (issue 22, docs/polydisperse.md): for each foam of
workflow/config/polydisperse.yaml (and its second seed where it has run), per wall rate: the
flow curve, tau<d>/sigma against Ca, deformation and nematic order, the layering contrast (the
seed's Fig. 3 measure: std/mean of the centroid histogram's bin fractions, layering.csv) and the
swirl measures (summary.csv: rms non-affine speed (m/s), vorticity (1/s),
correlation length over <d>, D2min). Prints one markdown table and draws one figure of six
panels against the foams' measured polydispersity (std/mean of the nominal radii).

Each run's folder may be finished (summary.csv) or not: the holds it has finished are used, and
the table says how many each run has. A measure's seed spread is the two seeds' half difference.

Whether a hold was long enough for the swirl measures (docs/polydisperse.md, "Holds"): each
hold's averaging window (from the previous hold's end, summary.csv's hold_end_time, plus the
protocol's transient fraction of the hold, to its own end) is cut into 8 blocks of swirl.csv's
samples; for each measure the means of the first and the second four blocks are compared with
the standard error of their difference, s / sqrt(2) for s the standard deviation of the 8 block
means (blocks taken as independent). The table's "halves" column gives |m2 - m1| over that error
for the four measures (speed, vorticity, correlation length, D2min) and says "ok" where all four
are at most 2, "longer" where one is not: that hold should be lengthened. How often a stationary
series fails by chance: with independent normal blocks the ratio r is sqrt(7 t^2 / (6 + t^2)) for
t Student's with 6 degrees of freedom (the total sum of squares is the within-halves one plus
2 (m2 - m1)^2), so r > 2 where |t| > sqrt(8): 3.0 % of the time for one measure, 12 % for any of
four independent ones; r never exceeds sqrt(7) = 2.65 (tests/polydisperse_figures_check.py
checks the 3.0 % by drawing). The "drift" column gives, for the measure with the largest ratio,
(m2 - m1) over the window's mean: how much a failed hold's numbers move, beside how much the
foams differ.

A second table gives, per foam and rate where both seeds have the hold, each measure's two-seed
mean and half difference (the seed spread).

  polydisperse_figures.py [--results workflow/results/polydisperse] [--out DIR]
"""
import argparse
import json
import math
import os
import statistics
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "workflow", "scripts"))
from study_csv import read_csv  # noqa: E402

FOAMS = ["uniform_005", "lognormal_020", "lognormal_035", "bidisperse_14"]


def f(r, k):
    try:
        return float(r[k])
    except (KeyError, TypeError, ValueError):
        return float("nan")


def polydispersity(run_dir):
    rows = read_csv(os.path.join(run_dir, "bubble_sizes.csv")) if os.path.exists(
        os.path.join(run_dir, "bubble_sizes.csv")) else []
    radii = [f(r, "nominal_radius") for r in rows]
    radii = [x for x in radii if x > 0]
    return statistics.pstdev(radii) / statistics.mean(radii) if len(radii) > 1 else float("nan")


def contrast_by_rate(run_dir):
    path = os.path.join(run_dir, "layering.csv")
    out = {}
    if not os.path.exists(path):
        return out
    by = {}
    for r in read_csv(path):
        by.setdefault(round(f(r, "wall_shear_rate"), 6), []).append(f(r, "fraction"))
    for rate, fr in by.items():
        m = statistics.mean(fr)
        out[rate] = statistics.pstdev(fr) / m if m > 0 else float("nan")
    return out


SWIRL = ["nonaffine_speed", "nonaffine_vorticity", "correlation_length", "d2min"]


def halves(samples):
    """|m2 - m1| / (s / sqrt(2)) for the 8 blocks of one window's samples (module docstring); 0
    where the series is constant, None with fewer than 8 samples."""
    got = halves_drift(samples)
    return None if got is None else got[0]


def halves_drift(samples):
    """(the halves ratio, (m2 - m1) / mean of the blocks) of one window's samples, or None."""
    if len(samples) < 8:
        return None
    n = len(samples) // 8
    blocks = [statistics.mean(samples[k * n:(k + 1) * n]) for k in range(8)]
    d = statistics.mean(blocks[4:]) - statistics.mean(blocks[:4])
    err = statistics.stdev(blocks) / math.sqrt(2)
    m = statistics.mean(blocks)
    ratio = 0.0 if d == 0 else (abs(d) / err if err > 0 else float("inf"))
    return ratio, (d / m if m != 0 else float("nan"))


def convergence(run_dir, rows):
    """Per summary row, the halves ratios of the swirl measures over its hold's window, or {}."""
    path = os.path.join(run_dir, "swirl.csv")
    if not os.path.exists(path):
        return [{} for _ in rows]
    transient = 0.25
    pj = os.path.join(run_dir, "pipeline.json")
    if os.path.exists(pj):
        transient = json.load(open(pj)).get("protocol", {}).get("transient", transient)
    series = read_csv(path)
    out, start = [], 0.0
    for r in rows:
        end = f(r, "hold_end_time")
        lo = start + transient * (end - start)
        window = [x for x in series if lo <= f(x, "time") <= end]
        out.append({k: halves_drift([f(x, k) for x in window]) for k in SWIRL})
        start = end
    return out


def halves_cell(ratios):
    got = [ratios.get(k) for k in SWIRL]
    if not ratios or any(v is None for v in got):
        return "-"
    got = [v[0] for v in got]
    return ("ok " if all(v <= 2 for v in got) else "longer ") + "/".join(f"{v:.1f}" for v in got)


def drift_cell(ratios):
    """The measure with the largest halves ratio: its name and (m2 - m1) / mean in percent."""
    got = {k: ratios.get(k) for k in SWIRL}
    if not ratios or any(v is None for v in got.values()):
        return "-"
    k = max(SWIRL, key=lambda k: got[k][0])
    return f"{SHORT[k]} {100 * got[k][1]:+.0f} %"


SHORT = {"nonaffine_speed": "speed", "nonaffine_vorticity": "vorticity", "correlation_length": "length",
         "d2min": "D2min"}


def load(results, run):
    d = os.path.join(results, f"run_{run}")
    path = os.path.join(d, "summary.csv")
    if not os.path.exists(path):
        return None
    rows = read_csv(path)
    contrast = contrast_by_rate(d)
    for r, c in zip(rows, convergence(d, rows)):
        r["layering_contrast"] = contrast.get(round(f(r, "wall_shear_rate"), 6), float("nan"))
        r["halves"] = halves_cell(c)
        r["drift"] = drift_cell(c)
    # the relaxed foam's sizes: the relaxation folder has bubble_sizes.csv; the sweep's own may too
    p = polydispersity(d)
    if math.isnan(p):
        p = polydispersity(os.path.join(results, f"relax_{run}"))
    return {"rows": rows, "polydispersity": p}


COLUMNS = [("shear_stress", "tau (Pa)", "{:.3g}"), ("stress_dimless", "tau<d>/sigma", "{:.3f}"),
           ("capillary_number", "Ca", "{:.2g}"), ("deformation", "a/b-1", "{:.3f}"),
           ("nematic_order", "S", "{:.2f}"), ("layering_contrast", "layering contrast", "{:.2f}"),
           ("nonaffine_speed", "non-affine rms (m/s)", "{:.3g}"),
           ("nonaffine_vorticity", "vorticity (1/s)", "{:.3g}"), ("swirl_length", "swirl length / <d>", "{:.3g}"),
           ("d2min", "D2min / <d>^2", "{:.3g}")]


def seed_table(data):
    """(foam, mean polydispersity, rate, cells) for every foam and rate that both seeds have."""
    out = []
    for foam in FOAMS:
        a, b = data.get(foam), data.get(foam + "_s2")
        if not a or not b:
            continue
        rb = {round(f(r, "wall_shear_rate"), 6): r for r in b["rows"]}
        for ra in a["rows"]:
            rate = round(f(ra, "wall_shear_rate"), 6)
            if rate not in rb:
                continue
            cells = []
            for k, _, fmt in COLUMNS:
                x, y = f(ra, k), f(rb[rate], k)
                cells.append(fmt.format((x + y) / 2) + " +- " + fmt.format(abs(x - y) / 2))
            out.append((foam, (a["polydispersity"] + b["polydispersity"]) / 2, rate, cells))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--results", default="workflow/results/polydisperse")
    ap.add_argument("--out", default=None, help="folder for polydisperse.png (default RESULTS/figures)")
    a = ap.parse_args()
    data = {}
    for foam in FOAMS:
        for run in (foam, foam + "_s2"):
            got = load(a.results, run)
            if got:
                data[run] = got
    if not data:
        sys.exit(f"polydisperse_figures.py: error: no run of {a.results} has a summary.csv yet")
    print("| run | polydispersity | holds | wall rate (1/s) | " + " | ".join(c[1] for c in COLUMNS)
          + " | halves (speed/vorticity/length/D2min) | drift |")
    print("|---|---|---|---|" + "---|" * (len(COLUMNS) + 2))
    for run, d in data.items():
        for r in d["rows"]:
            cells = [fmt.format(f(r, k)) for k, _, fmt in COLUMNS]
            print(f"| {run} | {d['polydispersity']:.3f} | {len(d['rows'])} | {f(r, 'wall_shear_rate'):.3g} | "
                  + " | ".join(cells) + f" | {r['halves']} | {r['drift']} |")
    seeds = seed_table(data)
    if seeds:
        print("\nTwo seeds: mean +- half difference\n")
        print("| foam | polydispersity | wall rate (1/s) | " + " | ".join(c[1] for c in COLUMNS) + " |")
        print("|---|---|---|" + "---|" * len(COLUMNS))
        for foam, p, rate, cells in seeds:
            print(f"| {foam} | {p:.3f} | {rate:.3g} | " + " | ".join(cells) + " |")

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    panels = [("shear_stress", "stress (Pa)"), ("layering_contrast", "layering contrast"),
              ("nonaffine_speed", "non-affine rms speed (m/s)"), ("swirl_length", "swirl length / <d>"),
              ("d2min", "D2min / <d>^2"), ("nematic_order", "nematic order S")]
    rates = sorted({round(f(r, "wall_shear_rate"), 6) for d in data.values() for r in d["rows"]}, reverse=True)
    fig, axes = plt.subplots(2, 3, figsize=(12, 7))
    for ax, (key, label) in zip(axes.flat, panels):
        for rate in rates:
            pts = []
            for run, d in data.items():
                for r in d["rows"]:
                    if round(f(r, "wall_shear_rate"), 6) == rate and not math.isnan(f(r, key)):
                        pts.append((d["polydispersity"], f(r, key), run.endswith("_s2")))
            if not pts:
                continue
            pts.sort()
            line, = ax.plot([p[0] for p in pts if not p[2]], [p[1] for p in pts if not p[2]], "o-",
                            label=f"{rate:.3g} 1/s")
            ax.plot([p[0] for p in pts if p[2]], [p[1] for p in pts if p[2]], "s", mfc="none",
                    color=line.get_color())
        ax.set_xlabel("polydispersity (std/mean of R)")
        ax.set_ylabel(label)
    axes.flat[0].legend(fontsize=8, title="wall rate (open: seed 2)")
    fig.suptitle("Polydisperse foams (issue 22): bidisperse foam at its measured polydispersity")
    fig.tight_layout()
    out = a.out or os.path.join(a.results, "figures")
    os.makedirs(out, exist_ok=True)
    path = os.path.join(out, "polydisperse.png")
    fig.savefig(path, dpi=120)
    print(f"\nfigure: {path}")


if __name__ == "__main__":
    main()
