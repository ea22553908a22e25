#!/usr/bin/python3
"""The study's figures (docs/study.md), from a finished study's CSV files and snapshots, laid out
as the seed paper's:
  fig2a_flow_curves     shear stress against foam shear rate, the six runs, SI units (Fig. 2a)
  fig2b_dimensionless   tau <d>/sigma against Ca = mu gamma_foam <d>/sigma (Fig. 2b)
  fig3_layering         layering map over time for one run, wall shear rate and stress below (Fig. 3)
  fig4_snapshots        the foam with each bubble's fitted ellipse at the end of a high and a
                        moderate rate's hold (Fig. 4)
  fig5a_deformation     mean a/b - 1 against tau <d>/sigma (Fig. 5a)
  fig5b_nematic_order   nematic order S against tau <d>/sigma (Fig. 5b)
  transitions.csv       each run's two locators of the transition and whether they agree

The transition of a run is located two ways (flow_curve.py): on its flow curve, where the log-log
slope d ln tau / d ln gamma_foam falls most between neighbouring segments as the rate rises (the
seed's abrupt change of dtau/dgamma, with the drop in effective viscosity), and on its nematic
order, the neighbouring pair of rates across which S rises most as the rate falls (the foam
ordering). Both go to transitions.csv; a run has a transition where they agree to one rate step
(flow_curve.transition), and only those are marked and enter the median below. With 2-s holds at
10 rates per decade each resolves the transition to one rate step (a factor 1.26).

Fig. 2a draws the paper's kind of guide curves, tau = a + b gamma^n for n = 1/2, 1 and 2,
chosen, not fitted: a is half the study's lowest stress (a yield-like offset), and b puts each
curve through the median of the runs' stresses at an anchor rate: n = 1/2 at the median of the
runs' lowest sheared foam rates (a point counts as sheared where the foam rate is at least a
tenth of the wall rate; below that the foam slides at the walls as a plug, and its foam rate is
not the rate the stress belongs to), n = 1 at the median transition, n = 2 at the highest rates.
The region labels C and D are placed either side of the median transition; A and B lie below the
top decade and are not located here.

  figures.py --results workflow/results/reduced --summary .../study_summary.csv --layering-run V --out .../figures

Fig. 4's ellipses are computed here from the snapshot polygons (the ellipse with the polygon's
second moments of area, spec section 6), independently of the engine's deformation observable;
the script checks the two agree (to 1e-6) and fails if they do not.
"""
import argparse
import math
import os
import sys
import xml.etree.ElementTree as ET

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Ellipse  # noqa: E402

from flow_curve import by_order, by_slope, transition  # noqa: E402
from study_csv import DERIVED, derived, read_csv, series_path  # noqa: E402
from dysmal.io import read_snapshot  # noqa: E402  (study_csv puts python/ on the path)

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))
from shape import ellipse_of  # noqa: E402  (the engine's ellipse fit, one for every script)

MARKERS = {"I": "o", "II": "s", "III": "^", "IV": "v", "V": "D", "VI": "P"}


def by_run(rows):
    runs = {}
    for r in rows:
        runs.setdefault(r["run"], []).append(r)
    return runs


def label(run, rows):
    r = rows[0]
    return f"{run}: mu = {float(r['viscosity']) * 1e3:.1f} mPa s, sigma = {float(r['surface_tension']) * 1e3:.0f} mN/m"


def median(values):
    v = sorted(values)
    return v[len(v) // 2] if len(v) % 2 else 0.5 * (v[len(v) // 2 - 1] + v[len(v) // 2])


def guides(ax, runs, transitions):
    """Fig. 2a's guide curves tau = a + b gamma^n (n = 1/2, 1, 2; chosen as the module docstring
    says) and the C / D labels either side of the median transition."""
    pts = [(float(r["foam_shear_rate"]), float(r["shear_stress"])) for rows in runs.values() for r in rows
           if float(r["foam_shear_rate"]) > 0 and float(r["shear_stress"]) > 0]
    if len(pts) < 3:
        return
    rates = sorted(p[0] for p in pts)
    lo, hi = rates[0], rates[-1]
    sheared = [min(float(r["foam_shear_rate"]) for r in rows
                   if float(r["foam_shear_rate"]) >= 0.1 * float(r["wall_shear_rate"]))
               for rows in runs.values()
               if any(float(r["foam_shear_rate"]) >= 0.1 * float(r["wall_shear_rate"]) for r in rows)]
    g_lo = median(sheared) if sheared else lo
    a = 0.5 * min(p[1] for p in pts)
    g_t = median([t["foam_shear_rate"] for t in transitions.values()]) if transitions else math.sqrt(lo * hi)

    def stress_near(g):  # the median over runs of each run's stress at its rate nearest g
        near = []
        for rows in runs.values():
            ok = [r for r in rows if float(r["foam_shear_rate"]) > 0]
            if ok:
                r = min(ok, key=lambda r: abs(math.log(float(r["foam_shear_rate"]) / g)))
                near.append(float(r["shear_stress"]))
        return median(near)

    for n, anchor, style in ((0.5, g_lo, ":"), (1.0, g_t, "--"), (2.0, hi, "-.")):
        b = max(stress_near(anchor) - a, 1e-12) / anchor ** n
        gs = [lo * (hi / lo) ** (i / 60) for i in range(61)]
        ax.plot(gs, [a + b * g ** n for g in gs], color="0.4", ls=style, lw=0.9,
                label=f"guide: tau = {a:.2g} + b gamma^{n:g}")
    if transitions:
        y = ax.get_ylim()[1] if ax.get_yscale() != "log" else max(p[1] for p in pts) * 1.15
        ax.axvline(g_t, color="0.6", lw=0.6)
        ax.text(g_t * 1.08, y, "D", fontsize=12, va="top")
        ax.text(g_t / 1.35, y, "C", fontsize=12, va="top")


def curves(runs, x, y, xlabel, ylabel, title, path, xlog=True, ylog=True, transitions=None, xlim=None):
    """One curve per run of column y against column x of the study summary."""
    fig, ax = plt.subplots(figsize=(6, 4.5))
    for run, rows in runs.items():
        pts = [(float(r[x]), float(r[y])) for r in rows]
        # A log axis cannot show a non-positive value (run V's foam rate at 1.16 1/s is one: the
        # foam slips at the walls): leave the point out, say so, and do not draw a line to it.
        keep = [(px, py) for px, py in pts if (px > 0 or not xlog) and (py > 0 or not ylog)]
        if len(keep) < len(pts):
            print(f"figures.py: {os.path.basename(path)}: run {run}: {len(pts) - len(keep)} point(s) with "
                  f"non-positive {x} or {y} left off the log axes", file=sys.stderr)
        if not keep:
            continue
        ax.plot([p[0] for p in keep], [p[1] for p in keep], marker=MARKERS.get(run, "o"), ms=5, lw=1,
                label=label(run, rows))
    if xlog:
        ax.set_xscale("log")
    if ylog:
        ax.set_yscale("log")
    if transitions is not None:
        guides(ax, runs, transitions)
    if xlim:  # the paper's range, widened where a run goes beyond it (run V reaches 0.73)
        top = max([float(r[x]) for rows in runs.values() for r in rows] + [0.0])
        ax.set_xlim(xlim[0], max(xlim[1], 1.03 * top))
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title, fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)


def fig3(results, run, summary_rows, path):
    d = os.path.join(results, f"run_{run}")

    def compute():
        rows = read_csv(os.path.join(d, "layering_series.csv"))
        times = sorted({float(r["time"]) for r in rows})
        ys = sorted({float(r["y"]) for r in rows})
        ti = {t: i for i, t in enumerate(times)}
        yi = {y: i for i, y in enumerate(ys)}
        grid = [[0.0] * len(times) for _ in ys]
        for r in rows:
            grid[yi[float(r["y"])]][ti[float(r["time"])]] = float(r["fraction"])
        stress = read_csv(os.path.join(d, "wall_stress.csv"))
        st = [float(r["time"]) for r in stress]
        sv = [float(r["stress_mean"]) for r in stress]
        # a running mean over 10 ms, so the stress below the map reads at the map's resolution
        window = max(1, int(round(0.01 / max(st[1] - st[0], 1e-12)))) if len(st) > 1 else 1
        smooth, acc = [], 0.0
        for i, v in enumerate(sv):
            acc += v
            if i >= window:
                acc -= sv[i - window]
            smooth.append(acc / min(i + 1, window))
        return {"times": times, "ys": ys, "grid": grid, "stress_time": st, "stress_10ms": smooth}

    if not series_path(os.path.join(d, "layering_series.csv")) and not os.path.exists(os.path.join(d, DERIVED)):
        sys.exit(f"figures.py: error: {d}/layering_series.csv is missing: Fig. 3 needs the layering observable's series_every")
    m = derived(d, "figures.fig3", ["layering_series.csv", "wall_stress.csv"], compute)
    times, ys, grid, st, smooth = m["times"], m["ys"], m["grid"], m["stress_time"], m["stress_10ms"]
    rates = [(float(r["hold_end_time"]), float(r["wall_shear_rate"])) for r in summary_rows]
    fig, axes = plt.subplots(3, 1, figsize=(8, 7), sharex=True, gridspec_kw={"height_ratios": [3, 1, 1]})
    dt = times[1] - times[0] if len(times) > 1 else 0.01
    axes[0].imshow(grid, aspect="auto", origin="lower", cmap="viridis",
                   extent=[times[0] - dt, times[-1], ys[0] * 1e3 - (ys[1] - ys[0]) * 5e2, ys[-1] * 1e3 + (ys[1] - ys[0]) * 5e2])
    axes[0].set_ylabel("centroid y (mm)")
    axes[0].set_title(f"run {run}: fraction of bubble centroids per bin over each {dt * 1e3:.0f} ms", fontsize=10)
    start = 0.0
    for end, rate in rates:
        axes[1].plot([start, end], [rate, rate], color="k")
        start = end
    axes[1].set_yscale("log")
    axes[1].set_ylabel("wall rate (1/s)")
    axes[2].plot(st, smooth, lw=0.7)
    axes[2].set_yscale("log")
    axes[2].set_ylabel("stress (Pa)")
    axes[2].set_xlabel("time (s)")
    for ax in axes:
        for end, _ in rates:
            ax.axvline(end, color="w" if ax is axes[0] else "0.7", lw=0.5)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)


def read_vtp(path):
    """Points, the polygons (lists of point indices) and the per-cell arrays of a snapshot (the
    package's reader, dysmal.io.read_snapshot; cells in VTK's order, the walls' lines first)."""
    snap = read_snapshot(path)
    points = [(float(x), float(y)) for x, y in snap.points]
    rings = [[int(i) for i in ring] for ring in snap.polygons]
    cell = {k: [float(v) for v in a] for k, a in snap.cell.items()}
    return points, rings, cell


def snapshot_near(results, run, time):
    d = os.path.join(results, f"run_{run}")
    best = None
    for ds in ET.parse(os.path.join(d, "snapshots.pvd")).getroot().iter("DataSet"):
        t = float(ds.get("timestep"))
        f = series_path(os.path.join(d, ds.get("file")))
        if f and (best is None or abs(t - time) < abs(best[0] - time)):
            best = (t, f)
    return best


def fig4(results, run, summary_rows, path, want=(116.0, 11.6)):
    picks = []
    for rate in want:
        row = min(summary_rows, key=lambda r: abs(math.log(float(r["wall_shear_rate"]) / rate)))
        snap = snapshot_near(results, run, float(row["hold_end_time"]))
        if snap is None or abs(snap[0] - float(row["hold_end_time"])) > 1e-6:
            sys.exit(f"figures.py: error: run {run} has no snapshot at the end of its {row['wall_shear_rate']} 1/s "
                     f"hold (t = {row['hold_end_time']} s): set the snapshots' every to divide the holds")
        picks.append((row, snap))
    fig, axes = plt.subplots(len(picks), 1, figsize=(9, 3.6 * len(picks)))
    for ax, (row, (t, f)) in zip(axes, picks):
        points, rings, cell = read_vtp(f)
        ratios = []
        # VTK orders cells verts, lines (the two walls), polys: the bubbles' values come last.
        skip = len(cell.get("deformation", [])) - len(rings)
        for k, ring in enumerate(rings):
            poly = [points[i] for i in ring]
            (cx, cy), a, b, theta = ellipse_of([p[0] for p in poly], [p[1] for p in poly])
            ratios.append(a / b - 1)
            if "deformation" in cell and abs(cell["deformation"][skip + k] - (a / b - 1)) > 1e-6 * max(1.0, a / b):
                sys.exit(f"figures.py: error: {f} bubble {k}: the engine's deformation {cell['deformation'][skip + k]:.9g} "
                         f"differs from this script's {a / b - 1:.9g}")
            xs = [p[0] * 1e3 for p in poly] + [poly[0][0] * 1e3]
            ys = [p[1] * 1e3 for p in poly] + [poly[0][1] * 1e3]
            ax.fill(xs, ys, color="0.88", lw=0)
            ax.plot(xs, ys, color="0.55", lw=0.4)
            ax.add_patch(Ellipse((cx * 1e3, cy * 1e3), 2 * a * 1e3, 2 * b * 1e3, angle=math.degrees(theta),
                                 fill=False, color="tab:red", lw=0.8))
        ax.set_aspect("equal")
        ax.set_title(f"run {run}, end of the {float(row['wall_shear_rate']):.3g} 1/s hold (t = {t:g} s): "
                     f"stress {float(row['shear_stress']):.3g} Pa, mean a/b - 1 = {sum(ratios) / len(ratios):.3f}, "
                     f"S = {float(row['nematic_order']):.2f}", fontsize=9)
        ax.set_xlabel("x (mm)")
        ax.set_ylabel("y (mm)")
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--results", required=True)
    ap.add_argument("--summary", required=True)
    ap.add_argument("--layering-run", default="V")
    ap.add_argument("--snapshot-run", default="II")
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    rows = read_csv(a.summary)
    runs = by_run(rows)
    transitions = {run: t for run, t in ((run, transition(rs)) for run, rs in runs.items()) if t}
    with open(os.path.join(a.out, "transitions.csv"), "w") as f:
        # by_slope's point (the flow curve), by_order's pair (the nematic order's rise), and whether
        # they agree (a located transition); an empty field where a locator found nothing
        f.write("run,located,wall_shear_rate,foam_shear_rate,stress_dimless,capillary_number,slope_below,"
                "slope_above,viscosity_below,viscosity_above,order_wall_rate_above,order_wall_rate_below,"
                "order_rise,order_stress_dimless\n")
        for run, rs in runs.items():
            t, o = by_slope(rs) or {}, by_order(rs) or {}
            g = lambda d, k, fmt: format(d[k], fmt) if k in d else ""
            f.write(",".join([run, "yes" if run in transitions else "no", g(t, "wall_shear_rate", ".6g"),
                              g(t, "foam_shear_rate", ".6g"), g(t, "stress_dimless", ".4f"),
                              g(t, "capillary_number", ".4g"), g(t, "slope_below", ".3f"), g(t, "slope_above", ".3f"),
                              g(t, "viscosity_below", ".4g"), g(t, "viscosity_above", ".4g"),
                              g(o, "wall_rate_above", ".6g"), g(o, "wall_rate_below", ".6g"), g(o, "rise", ".3f"),
                              g(o, "stress_dimless", ".4f")]) + "\n")
            if run in transitions:
                print(f"figures.py: run {run}: transition at foam rate {t['foam_shear_rate']:.4g} 1/s "
                      f"(wall {t['wall_shear_rate']:.4g}), tau <d>/sigma {t['stress_dimless']:.3f}, "
                      f"log-log slope {t['slope_below']:.2f} below, {t['slope_above']:.2f} above")
            else:
                print(f"figures.py: run {run}: no transition located (the flow curve's kink and the rise of S "
                      f"are not at one rate step)")
    curves(runs, "foam_shear_rate", "shear_stress", "foam shear rate (1/s)", "wall shear stress (Pa)",
           "Flow curves (cf. the seed's Fig. 2a)", os.path.join(a.out, "fig2a_flow_curves.png"),
           transitions=transitions)
    curves(runs, "capillary_number", "stress_dimless", "Ca = mu gamma <d> / sigma", "tau <d> / sigma",
           "Dimensionless flow curves (cf. Fig. 2b)", os.path.join(a.out, "fig2b_dimensionless.png"))
    layering_run = a.layering_run if a.layering_run in runs else next(iter(runs))
    fig3(a.results, layering_run, runs[layering_run], os.path.join(a.out, "fig3_layering.png"))
    snapshot_run = a.snapshot_run if a.snapshot_run in runs else next(iter(runs))
    fig4(a.results, snapshot_run, runs[snapshot_run], os.path.join(a.out, "fig4_snapshots.png"))
    curves(runs, "stress_dimless", "deformation", "tau <d> / sigma", "mean a/b - 1",
           "Bubble deformation (cf. Fig. 5a)", os.path.join(a.out, "fig5a_deformation.png"), xlog=False, ylog=False,
           xlim=(0, 0.64))
    curves(runs, "stress_dimless", "nematic_order", "tau <d> / sigma", "nematic order S",
           "Nematic order (cf. Fig. 5b)", os.path.join(a.out, "fig5b_nematic_order.png"), xlog=False, ylog=False,
           xlim=(0, 0.64))
    print(f"figures in {a.out}")


if __name__ == "__main__":
    main()
