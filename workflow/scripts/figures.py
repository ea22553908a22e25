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
  regions.csv           with --then: where the rules below place the A/B, B/C and C/D boundaries,
                        per run and the median (Ca and foam rate), B/C with its 95 % interval

The transition of a run is located two ways (flow_curve.py): on its flow curve, where the log-log
slope d ln tau / d ln gamma_foam falls most between neighbouring segments as the rate rises (the
seed's abrupt change of dtau/dgamma, with the drop in effective viscosity), and on its nematic
order, the neighbouring pair of rates across which S rises most as the rate falls (the foam
ordering). Both look at the holds above --upper (11.6 1/s) only: below it a jam or a plug
changes the slope and S more than region D's end does. Both go to transitions.csv; a run has a
transition where they agree to one rate step (flow_curve.transition), and only those are marked
and enter the median below. With 2-s holds at 10 rates per decade each resolves the transition
to one rate step (a factor 1.26).

Figs. 2a and 2b draw the paper's kind of guide curves, tau = a + b gamma^n for n = 1/2, 1 and 2
(on 2b in tau<d>/sigma and Ca; 2b only with --then, as the paper), chosen, not fitted: a is
half the study's lowest stress (a yield-like offset), and b puts each curve through the median
of the runs' stresses at an anchor rate: n = 1/2 at the median of the runs' lowest sheared foam
rates (a point counts as sheared where the foam rate is at least a tenth of the wall rate; below
that the foam slides at the walls), n = 1 at the median transition, n = 2 at the highest rates.
Plugs (the bulk shearing at under 1 % of the wall rate: dysmal.analysis.is_plug) are left off
both flow curves: their foam rate is not the rate their stress belongs to. The region labels C
and D are placed either side of the median transition. With --then (a study that goes on from
this one below its rates: the lower decade, whose joined summary --summary is) the labels A-D
are placed by the rules of dysmal.analysis.regions: A/B at the largest change of S below
--upper (the median over the runs where it exceeds MIN_RISE), B/C where the Herschel-Bulkley fit
of A + B rises above C's straight line (all runs, dimensionless; its interval by a bootstrap over
runs and holds), C/D at the median transition; on 2a (SI units) each boundary is the median of
the runs' foam rates at it. Fig. 3 then joins the run's layering maps of both studies in time,
and Fig. 4 adds the end of the 1.16 1/s hold.

  figures.py --results workflow/results/reduced --summary .../study_summary.csv --layering-run V --out .../figures
  figures.py --results workflow/results/top_decade --then workflow/results/lower_decade \
             --summary workflow/results/lower_decade/study_summary_21.csv --layering-run VI --snapshot-run V --out ...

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

from flow_curve import by_order, by_slope, d_holds, transition  # noqa: E402
from dysmal.analysis import is_plug, regions  # noqa: E402  (study_csv puts python/ on the path)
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


def guides(ax, runs, transitions, x="foam_shear_rate", y="shear_stress", bounds=None):
    """The paper's kind of guide curves tau = a + b gamma^n (n = 1/2, 1, 2; chosen as the module
    docstring says) on columns x, y, and the region labels: C / D either side of the median
    transition, and with `bounds` (dysmal.analysis.regions) A, B, C and D between the boundaries
    its rules place."""
    pts = [(float(r[x]), float(r[y])) for rows in runs.values() for r in rows
           if float(r[x]) > 0 and float(r[y]) > 0 and not is_plug(r)]
    if len(pts) < 3:
        return
    rates = sorted(p[0] for p in pts)
    lo, hi = rates[0], rates[-1]
    sheared = [min(float(r[x]) for r in rows
                   if float(r["foam_shear_rate"]) >= 0.1 * float(r["wall_shear_rate"]))
               for rows in runs.values()
               if any(float(r["foam_shear_rate"]) >= 0.1 * float(r["wall_shear_rate"]) for r in rows)]
    g_lo = median(sheared) if sheared else lo
    a = 0.5 * min(p[1] for p in pts)
    g_t = median([t[x] for t in transitions.values()]) if transitions else math.sqrt(lo * hi)

    def stress_near(g):  # the median over runs of each run's value at its point nearest g
        near = []
        for rows in runs.values():
            ok = [r for r in rows if float(r[x]) > 0 and not is_plug(r)]
            if ok:
                r = min(ok, key=lambda r: abs(math.log(float(r[x]) / g)))
                near.append(float(r[y]))
        return median(near)

    for n, anchor, style in ((0.5, g_lo, ":"), (1.0, g_t, "--"), (2.0, hi, "-.")):
        b = max(stress_near(anchor) - a, 1e-12) / anchor ** n
        gs = [lo * (hi / lo) ** (i / 60) for i in range(61)]
        ax.plot(gs, [a + b * g ** n for g in gs], color="0.4", ls=style, lw=0.9,
                label=f"guide: {a:.2g} + b {'gamma' if x == 'foam_shear_rate' else 'Ca'}^{n:g}")
    top = max(p[1] for p in pts) * 1.15 if ax.get_yscale() == "log" else ax.get_ylim()[1]
    edges = [(key, bounds[key][x]) for key in ("AB", "BC", "CD") if bounds and key in bounds and bounds[key].get(x)]
    if not bounds and transitions:
        edges = [("CD", g_t)]
    names = {"AB": ("A", "B"), "BC": ("B", "C"), "CD": ("C", "D")}
    for i, (key, at) in enumerate(edges):
        ax.axvline(at, color="0.6", lw=0.6)
        below, above = names[key]
        ax.text(at * 1.08, top, above, fontsize=12, va="top")
        if i == 0:
            ax.text(at / 1.35, top, below, fontsize=12, va="top", ha="right")


def curves(runs, x, y, xlabel, ylabel, title, path, xlog=True, ylog=True, transitions=None, xlim=None,
           bounds=None, plugs=False):
    """One curve per run of column y against column x of the study summary; with plugs=False the
    plugs (dysmal.analysis.is_plug: a solid sliding on its wall films, whose foam rate is not the
    rate its stress belongs to) are left off and counted on stderr."""
    fig, ax = plt.subplots(figsize=(6, 4.5))
    for run, rows in runs.items():
        left = [r for r in rows if plugs or not is_plug(r)]
        if len(left) < len(rows):
            print(f"figures.py: {os.path.basename(path)}: run {run}: {len(rows) - len(left)} plug(s) (foam rate under "
                  f"1 % of the wall rate) left off", file=sys.stderr)
        rows = left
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
        guides(ax, runs, transitions, x, y, bounds)
    if xlim:  # the paper's range, widened where a run goes beyond it (run V reaches 0.73)
        top = max([float(r[x]) for rows in runs.values() for r in rows] + [0.0])
        ax.set_xlim(xlim[0], max(xlim[1], 1.03 * top))
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title, fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    # (the region labels sit along the top: the legend goes below them where they are drawn)
    ax.legend(fontsize=7, loc="lower right" if bounds else "best")
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)


def layering_map(results, run):
    """One study's layering map over time for a run, and its wall stress over 10 ms (computed from
    the series, or read from the run's derived.json.gz once they are gone)."""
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
    return derived(d, "figures.fig3", ["layering_series.csv", "wall_stress.csv"], compute)


def fig3(studies, run, summary_rows, path):
    """The layering map of one run over every study in `studies` (a study and those that go on
    from it, in time order), the wall rate and the stress below."""
    maps = [layering_map(results, run) for results in studies]
    for m in maps[1:]:
        if m["ys"] != maps[0]["ys"]:
            sys.exit(f"figures.py: error: run {run}: the studies' layering bins differ, so one map cannot hold them")
    # A study that goes on from another starts at the end of one of its holds (the lower decade
    # at t = 22 s, where the top decade went on with its own short holds): each study's map and
    # stress end where the next one's begin.
    for m, later in zip(maps, maps[1:]):
        cut, scut = later["times"][0], later["stress_time"][0]
        keep = [i for i, t in enumerate(m["times"]) if t < cut]
        m["times"], m["grid"] = [m["times"][i] for i in keep], [[row[i] for i in keep] for row in m["grid"]]
        skeep = [i for i, t in enumerate(m["stress_time"]) if t < scut]
        m["stress_time"], m["stress_10ms"] = [m["stress_time"][i] for i in skeep], [m["stress_10ms"][i] for i in skeep]
    times = [t for m in maps for t in m["times"]]
    ys = maps[0]["ys"]
    grid = [[v for m in maps for v in m["grid"][k]] for k in range(len(ys))]
    st = [t for m in maps for t in m["stress_time"]]
    smooth = [v for m in maps for v in m["stress_10ms"]]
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


def snapshot_near(studies, run, time):
    best = None
    for results in studies:
        d = os.path.join(results, f"run_{run}")
        if not os.path.exists(os.path.join(d, "snapshots.pvd")):
            continue
        for ds in ET.parse(os.path.join(d, "snapshots.pvd")).getroot().iter("DataSet"):
            t = float(ds.get("timestep"))
            f = series_path(os.path.join(d, ds.get("file")))
            if f and (best is None or abs(t - time) < abs(best[0] - time)):
                best = (t, f)
    return best


def fig4(studies, run, summary_rows, path, want=(116.0, 11.6)):
    picks = []
    for rate in want:
        row = min(summary_rows, key=lambda r: abs(math.log(float(r["wall_shear_rate"]) / rate)))
        snap = snapshot_near(studies, run, float(row["hold_end_time"]))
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


def write_regions(bounds, path):
    """regions.csv: each boundary the rules place (dysmal.analysis.regions), per run and the median."""
    with open(path, "w") as f:
        f.write("boundary,run,foam_shear_rate,capillary_number,ca_low,ca_high\n")
        for key in ("AB", "BC", "CD"):
            b = bounds.get(key)
            if not b:
                print(f"figures.py: boundary {key[0]}/{key[1]}: not placed by its rule", file=sys.stderr)
                continue
            lo, hi = b.get("interval", ("", ""))
            for run, (g, ca) in sorted(b["runs"].items()):
                f.write(f"{key[0]}/{key[1]},{run},{g:.6g},{ca:.6g},,\n")
            g = b.get("foam_shear_rate")
            f.write(f"{key[0]}/{key[1]},median,{'' if g is None else format(g, '.6g')},{b['capillary_number']:.6g},"
                    f"{'' if lo == '' else format(lo, '.6g')},{'' if hi == '' else format(hi, '.6g')}\n")
            print(f"figures.py: boundary {key[0]}/{key[1]} at Ca {b['capillary_number']:.3g}"
                  + (f" [{lo:.3g}, {hi:.3g}]" if lo != "" else f" (runs {min(v[1] for v in b['runs'].values()):.3g}"
                     f"-{max(v[1] for v in b['runs'].values()):.3g})"))
        if "BC" in bounds:
            ft = bounds["BC"]["fit"]
            f.write(f"# B/C: A + B's fit tau<d>/sigma = {ft['ab_tau_y']:.4g} + {ft['ab_K']:.4g} Ca^{ft['ab_n']:.4g} "
                    f"(rms {ft['ab_rms']:.2g}), C's line {ft['c_a']:.4g} + {ft['c_b']:.4g} Ca (rms {ft['c_rms']:.2g})\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--results", required=True)
    ap.add_argument("--summary", required=True)
    ap.add_argument("--layering-run", default="V")
    ap.add_argument("--snapshot-run", default="II")
    ap.add_argument("--then", action="append", default=[], metavar="RESULTS",
                    help="a study that goes on from --results (the lower decade): its runs' layering "
                         "series and snapshots continue the first's (the summary is the joined one)")
    ap.add_argument("--upper", type=float, default=11.6,
                    help="the highest wall rate of regions A + B (1/s); region D's end is located above it")
    ap.add_argument("--draws", type=int, default=1000, help="bootstrap draws for the B/C boundary")
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    rows = read_csv(a.summary)
    runs = by_run(rows)
    studies = [a.results] + a.then

    def above(rs):  # the holds where region D's end is looked for
        return d_holds(rs, a.upper)
    transitions = {run: t for run, t in ((run, transition(above(rs))) for run, rs in runs.items()) if t}
    slowest = min(float(r["wall_shear_rate"]) for r in rows)
    # A and B are placed where the summary holds their rates (the top decade alone reaches 1.16
    # 1/s in short holds only: docs/study.md, "The lower decade")
    bounds = regions(runs, transitions, a.upper, a.draws) if a.then else None
    with open(os.path.join(a.out, "transitions.csv"), "w") as f:
        # by_slope's point (the flow curve), by_order's pair (the nematic order's rise), and whether
        # they agree (a located transition); an empty field where a locator found nothing
        f.write("run,located,wall_shear_rate,foam_shear_rate,stress_dimless,capillary_number,slope_below,"
                "slope_above,viscosity_below,viscosity_above,order_wall_rate_above,order_wall_rate_below,"
                "order_rise,order_stress_dimless\n")
        for run, rs in runs.items():
            t, o = by_slope(above(rs)) or {}, by_order(above(rs)) or {}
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
           transitions=transitions, bounds=bounds)
    curves(runs, "capillary_number", "stress_dimless", "Ca = mu gamma <d> / sigma", "tau <d> / sigma",
           "Dimensionless flow curves (cf. Fig. 2b)", os.path.join(a.out, "fig2b_dimensionless.png"),
           transitions=transitions if a.then else None, bounds=bounds)
    if bounds is not None:
        write_regions(bounds, os.path.join(a.out, "regions.csv"))
    layering_run = a.layering_run if a.layering_run in runs else next(iter(runs))
    fig3(studies, layering_run, runs[layering_run], os.path.join(a.out, "fig3_layering.png"))
    snapshot_run = a.snapshot_run if a.snapshot_run in runs else next(iter(runs))
    want = (116.0, 11.6, 1.16) if a.then and slowest <= 1.16 * (1 + 1e-9) else (116.0, 11.6)
    fig4(studies, snapshot_run, runs[snapshot_run], os.path.join(a.out, "fig4_snapshots.png"), want)
    curves(runs, "stress_dimless", "deformation", "tau <d> / sigma", "mean a/b - 1",
           "Bubble deformation (cf. Fig. 5a)", os.path.join(a.out, "fig5a_deformation.png"), xlog=False, ylog=False,
           xlim=(0, 0.64), plugs=True)
    curves(runs, "stress_dimless", "nematic_order", "tau <d> / sigma", "nematic order S",
           "Nematic order (cf. Fig. 5b)", os.path.join(a.out, "fig5b_nematic_order.png"), xlog=False, ylog=False,
           xlim=(0, 0.64), plugs=True)
    print(f"figures in {a.out}")


if __name__ == "__main__":
    main()
