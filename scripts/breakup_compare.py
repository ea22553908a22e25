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
from flow_curve import by_order, by_slope, transition  # noqa: E402
from study_csv import MissingSeries, derived, open_text, read_csv, series_path  # noqa: E402
from dysmal.analysis import layering_contrast  # noqa: E402  (study_csv puts python/ on the path)
from dysmal.io import read_snapshot  # noqa: E402


def f(r, k):
    try:
        return float(r[k])
    except (KeyError, TypeError, ValueError):
        return float("nan")


def mean_in(rows, key, t0, t1):
    xs = [f(r, key) for r in rows if t0 <= f(r, "time") <= t1]
    xs = [x for x in xs if not math.isnan(x)]
    return statistics.mean(xs) if xs else float("nan")


def schedule(pipeline, start=0.0):
    """(rate, hold start, hold length) of each hold of a sweep pipeline's protocol, the first
    starting at `start` (a sweep from a saved state goes on from that state's time)."""
    p = pipeline["protocol"]
    out, t = [], start
    for rate, hold in zip(p["rates"], p["holds"]):
        out.append((rate, t, hold))
        t += hold
    return out


def sweep_start(rows, pipeline):
    """The time at which a sweep's first hold began, from its summary's first hold_end_time (0
    for a sweep from a relaxed foam; the state's time for one from a saved state)."""
    if not rows or "hold_end_time" not in rows[0]:
        return 0.0
    start = f(rows[0], "hold_end_time") - pipeline["protocol"]["holds"][0]
    return 0.0 if abs(start) < 1e-9 else start


def same_rate(a, b):
    """Two wall rates of the same hold (the configs' rates agree to the digit; 1 ppm for the
    printing)."""
    return abs(a - b) < 1e-6 * b


def by_rate(ref, rows):
    """The rows of the run without break-up at each break-up hold's wall rate, in the break-up
    sweep's order (which need not be the reference's: a sweep upwards), NaN where it has none."""
    out = []
    for r1 in rows:
        rate = f(r1, "wall_shear_rate")
        match = [r0 for r0 in ref if same_rate(f(r0, "wall_shear_rate"), rate)]
        out.append(match[0] if match else {k: float("nan") for k in r1})
    return out


def reference_rows(ref_dir, window, transient):
    """The run without break-up, averaged over each hold's first `window` s less `transient`
    of it, as the break-up sweep's summary averages its own holds. Where that window is each
    of the reference's whole holds with its own transient (a break-up sweep of the reference's
    hold lengths), the reference's summary.csv and layering.csv are those averages already and
    are read as they are: no series needed."""
    with open(os.path.join(ref_dir, "pipeline.json")) as fh:
        pipe = json.load(fh)
    own = pipe["protocol"]
    if abs(transient - own.get("transient", 0.25)) < 1e-12 and all(window >= h - 1e-12 for h in own["holds"]):
        rows = read_csv(os.path.join(ref_dir, "summary.csv"))
        hold_contrasts(ref_dir, rows)
        return rows
    with open_text(os.path.join(ref_dir, "final_state.json")) as fh:
        state = json.load(fh)
    d = 2 * statistics.mean(b["nominal_radius"] for b in state["bubbles"])
    sigma, mu = pipe["materials"]["surface_tension"], pipe["materials"]["viscosity"]

    def compute():
        ws = read_csv(os.path.join(ref_dir, "wall_stress.csv"))
        fr = read_csv(os.path.join(ref_dir, "foam_shear_rate.csv"))
        de = read_csv(os.path.join(ref_dir, "deformation.csv"))
        lay = read_csv(os.path.join(ref_dir, "layering_series.csv")) if has_layers else []
        rows = []
        for rate, start, hold in schedule(pipe):
            t0, t1 = start + transient * window, start + min(window, hold)
            tau = mean_in(ws, "stress_mean", t0, t1)
            g = mean_in(fr, "foam_shear_rate", t0, t1)
            rows.append({"wall_shear_rate": rate, "shear_stress": tau, "foam_shear_rate": g,
                         "stress_dimless": tau * d / sigma, "capillary_number": mu * g * d / sigma,
                         "deformation": mean_in(de, "deformation", t0, t1),
                         "nematic_order": mean_in(de, "nematic_order", t0, t1),
                         "layering_contrast": contrast([r for r in lay if t0 < f(r, "time") <= t1 + 1e-9])})
        return rows

    # (a run without series_every has no layering series; a finished study keeps neither, and
    # derived.json.gz says which it was)
    has_layers = os.path.exists(os.path.join(ref_dir, "layering_series.csv")) or \
        os.path.exists(os.path.join(ref_dir, "layering_series.csv.gz"))
    needs = ["wall_stress.csv", "foam_shear_rate.csv", "deformation.csv"] + (["layering_series.csv"] if has_layers else [])
    return derived(ref_dir, f"breakup_compare.reference_rows window={window!r} transient={transient!r}", needs, compute)


def reference_profile(ref_dir, t0, t1):
    """The run without break-up's centroid histogram across the gap, summed over (t0, t1]: [y, sum]
    pairs, or None without a layering series."""
    def compute():
        prof = {}
        for x in read_csv(os.path.join(ref_dir, "layering_series.csv")):
            if t0 < f(x, "time") <= t1 + 1e-9:
                prof[round(f(x, "y"), 9)] = prof.get(round(f(x, "y"), 9), 0.0) + f(x, "fraction")
        return [[y, v] for y, v in prof.items()]
    try:
        return derived(ref_dir, f"breakup_compare.profile t0={t0!r} t1={t1!r}", ["layering_series.csv"], compute)
    except MissingSeries as e:
        print(f"breakup_compare.py: warning: no profile without break-up drawn: {e}", file=sys.stderr)
        return None


def contrast(rows):
    """The layering contrast of a centroid histogram (as compare.py's section 4 and docs/study.md):
    the standard deviation of the bin fractions over their mean, 0 for a uniform gap, about 0.7-0.9
    in the seed's region D and 1.4-1.7 for the layered foam (docs/study.md). `rows` are y, fraction
    rows of one or more histograms; those with the same y are summed (each histogram of the series
    already averages the samples of its stretch, and the stretches are equally long)."""
    by_y = {}
    for r in rows:
        by_y[round(f(r, "y"), 9)] = by_y.get(round(f(r, "y"), 9), 0.0) + f(r, "fraction")
    return layering_contrast(by_y.values())


def hold_contrasts(run_dir, rows):
    """Sets each summary row's layering_contrast from the run's per-hold histograms
    (layering.csv), NaN where the run has none for that rate."""
    lay_path = os.path.join(run_dir, "layering.csv")
    lay = read_csv(lay_path) if os.path.exists(lay_path) else []
    for r in rows:
        rate = f(r, "wall_shear_rate")
        r["layering_contrast"] = contrast([x for x in lay if same_rate(f(x, "wall_shear_rate"), rate)])


def breakup_rows(run_dir):
    rows = read_csv(os.path.join(run_dir, "summary.csv")) if os.path.exists(
        os.path.join(run_dir, "summary.csv")) else []
    with open(os.path.join(run_dir, "pipeline.json")) as fh:
        pipe = json.load(fh)
    start = sweep_start(rows, pipe)
    sched = schedule(pipe, start)

    def compute():
        health = read_csv(os.path.join(run_dir, "health.csv"))
        ends = []
        for rate, start, hold in sched:
            end = [h for h in health if f(h, "time") <= start + hold + 1e-9]
            ends.append(f(end[-1], "bubbles") if end else float("nan"))
        return {"hold_end_bubbles": ends, "series": [[f(h, "time"), f(h, "bubbles")] for h in health]}

    # (the key of a sweep from t = 0 is the one its record was first written under)
    key = "breakup_compare.bubbles" + (f" start={start!r}" if start else "")
    counts = derived(run_dir, key, ["health.csv"], compute)
    for r, n in zip(rows, counts["hold_end_bubbles"]):
        r["bubbles"] = n
    hold_contrasts(run_dir, rows)
    series = [tuple(x) for x in counts["series"]]
    return rows, series, pipe


def generations(ref_state, state):
    """At the end of a finished break-up run: how many bubbles are of the original size and how
    many are daughters of one or two splits, by nominal radius over the unbroken foam's mean
    (a split shares the area, so a daughter of an even split has 1/sqrt(2) = 0.71 of its
    parent's radius: classes above 0.85, 0.6-0.85 and below 0.6)."""
    if not series_path(state):
        return
    with open_text(ref_state) as fh:
        r0 = statistics.mean(b["nominal_radius"] for b in json.load(fh)["bubbles"])
    with open_text(state) as fh:
        q = [b["nominal_radius"] / r0 for b in json.load(fh)["bubbles"]]
    print(f"\nAt the end: {len(q)} bubbles, {sum(x > 0.85 for x in q)} of the original size (R/R0 > 0.85), "
          f"{sum(0.6 <= x <= 0.85 for x in q)} of one split (0.6-0.85), {sum(x < 0.6 for x in q)} of two or more "
          f"(< 0.6); mean R/R0 {statistics.mean(q):.3f}.")


def shoelace(xs, ys):
    """The area of a closed polygon (a bubble's outline in a state file)."""
    n = len(xs)
    return abs(sum(xs[i] * ys[(i + 1) % n] - xs[(i + 1) % n] * ys[i] for i in range(n))) / 2


def outline_capillary(xs, ys, radius, sigma):
    """A bubble's break-up measure, tau_b R_b / sigma (docs/breakup.md, "The criterion";
    poststep/Breakup.cc computes the same for the engine): tau_b the shear magnitude of
    T = (sigma / A) sum_k d_k d_k^T / l_k over the outline's segments d_k. Checked by hand against
    the documented ellipses: aspects 1.2, 1.5, 2, 3 at R = 1 mm, sigma = 14 mN/m give 1.92, 4.27,
    7.32 and 11.73 Pa against 1.9, 4.3, 7.3 and 11.7."""
    n, area, txx, tyy, txy = len(xs), 0.0, 0.0, 0.0, 0.0
    for i in range(n):
        j = (i + 1) % n
        dx, dy = xs[j] - xs[i], ys[j] - ys[i]
        l = math.hypot(dx, dy)
        area += xs[i] * ys[j] - xs[j] * ys[i]
        txx, tyy, txy = txx + dx * dx / l, tyy + dy * dy / l, txy + dx * dy / l
    return sigma / (abs(area) / 2) * math.hypot((txx - tyy) / 2, txy) * radius / sigma


def vtp_outlines(path):
    """The bubbles' outlines (x list, y list) of a snapshot .vtp, in bubble order."""
    snap = read_snapshot(path)
    return [([float(v) for v in snap.points[ring, 0]], [float(v) for v in snap.points[ring, 1]])
            for ring in snap.polygons]


def onset_table(ref_root, runs):
    """The runs without break-up at their hold-end snapshots: how many bubbles pass each of the
    study's criteria there (the snapshot's shapes with the bubbles' nominal radii)."""
    print("\n### Without break-up: tau_b R / sigma at the hold-end snapshots\n")
    print("| run | t (s) | wall rate (1/s) | hold's tau R / sigma | median | 99th percentile | largest | "
          "above 0.4 | above 0.6 |")
    print("|---|---|---|---|---|---|---|---|---|")
    for run in runs:
        d = os.path.join(ref_root, f"run_{run}")
        if not series_path(os.path.join(d, "final_state.json")):
            continue
        with open_text(os.path.join(d, "final_state.json")) as fh:
            radii = [b["nominal_radius"] for b in json.load(fh)["bubbles"]]
        with open(os.path.join(d, "pipeline.json")) as fh:
            pipe = json.load(fh)
        sigma = pipe["materials"]["surface_tension"]
        if not all(os.path.exists(os.path.join(d, x)) for x in ("summary.csv", "snapshots.pvd")):
            continue
        summary = read_csv(os.path.join(d, "summary.csv"))
        for line in open(os.path.join(d, "snapshots.pvd")):
            if "<DataSet" not in line:
                continue
            t = float(line.split('timestep="')[1].split('"')[0])
            hold = [h for h in schedule(pipe) if h[1] < t <= h[1] + h[2] + 1e-9]
            rate = hold[0][0] if hold else float("nan")
            tau = [f(r, "shear_stress") for r in summary if same_rate(f(r, "wall_shear_rate"), rate)]
            outl = vtp_outlines(os.path.join(d, line.split('file="')[1].split('"')[0]))
            c = sorted(outline_capillary(x, y, r, sigma) for (x, y), r in zip(outl, radii))
            tr = tau[0] * statistics.mean(radii) / sigma if tau else float("nan")
            print(f"| {run} | {t:.4g} | {rate:.4g} | {tr:.3f} | {c[len(c) // 2]:.3f} | {c[int(0.99 * len(c))]:.3f} | "
                  f"{c[-1]:.3f} | {sum(x > 0.4 for x in c)} | {sum(x > 0.6 for x in c)} |")


def snapshot_radii(run_dir):
    """(time, area-equivalent radii in mm) of each snapshot of a run (its .vtp files, listed in
    snapshots.pvd: the bubbles' areas are the `area` cell array, the two walls' zero)."""
    pvd = os.path.join(run_dir, "snapshots.pvd")
    if not os.path.exists(pvd):
        return []
    out = []
    for line in open(pvd):
        if "<DataSet" not in line:
            continue
        t = float(line.split('timestep="')[1].split('"')[0])
        snap = read_snapshot(os.path.join(run_dir, line.split('file="')[1].split('"')[0]))
        out.append((t, [1e3 * math.sqrt(float(x) / math.pi) for x in snap.cell["area"] if float(x) > 0]))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--breakup", nargs="+", required=True, help="break-up study results folders")
    ap.add_argument("--reference", default="workflow/results/top_decade")
    ap.add_argument("--runs", nargs="+", default=["II", "V"])
    ap.add_argument("--out", default=None, help="figure (default: the first break-up folder's figures/breakup.png)")
    a = ap.parse_args()
    keys = [("shear_stress", "tau (Pa)", "{:.3g}"), ("foam_shear_rate", "foam rate (1/s)", "{:.3g}"),
            ("stress_dimless", "tau<d>/sigma", "{:.3f}"), ("capillary_number", "Ca", "{:.3g}"),
            ("deformation", "a/b-1", "{:.3f}"), ("nematic_order", "S", "{:.2f}"),
            ("layering_contrast", "layering contrast", "{:.2f}")]
    curves, profiles = {}, {}
    for run in a.runs:
        ref_dir = os.path.join(a.reference, f"run_{run}")
        found = [(os.path.basename(os.path.normpath(b)), os.path.join(b, f"run_{run}")) for b in a.breakup]
        found = [(n, d) for n, d in found if os.path.exists(os.path.join(d, "pipeline.json"))]
        if not found or not series_path(os.path.join(ref_dir, "final_state.json")):
            print(f"run {run}: no break-up run or no finished run without break-up yet", file=sys.stderr)
            continue
        for name, d in found:
            rows, series, pipe = breakup_rows(d)
            p = pipe["protocol"]
            window, transient = p["holds"][0], p.get("transient", 0.25)
            ref = by_rate(reference_rows(ref_dir, window, transient), rows)
            curves[(run, name)] = (ref, rows, series)
            profiles[(run, name)] = (ref_dir, d, pipe)
            print(f"\n### Run {run}, {name} ({len(rows)} of {len(p['rates'])} holds; without break-up: "
                  f"{os.path.basename(os.path.normpath(a.reference))}'s run over each hold's "
                  f"{transient * window:.3g}-{window:.3g} s)\n")
            print("| wall rate (1/s) | " + " | ".join(f"{k[1]} without / with" for k in keys) + " | bubbles |")
            print("|---|" + "---|" * len(keys) + "---|")
            for r0, r1 in zip(ref, rows):
                cells = [f"{fmt.format(f(r0, k))} / {fmt.format(f(r1, k))}" for k, _, fmt in keys]
                print(f"| {f(r1, 'wall_shear_rate'):.4g} | " + " | ".join(cells) + f" | {f(r1, 'bubbles'):.0f} |")
            generations(os.path.join(ref_dir, "final_state.json"), os.path.join(d, "final_state.json"))
    if not curves:
        sys.exit("breakup_compare.py: error: nothing to compare yet")
    onset_table(a.reference, a.runs)

    # The transition out of region D, located as docs/study.md locates it (flow_curve.transition:
    # the flow curve's largest slope fall and S's largest rise as the rate falls, agreeing to one
    # rate step, with a rise above MIN_RISE), with and without break-up over the same holds.
    print("\n### The transition, located as in docs/study.md (flow_curve.transition)\n")
    print("| run | | located at wall rate (1/s) | tau<d>/sigma there | largest slope fall: wall rate, slopes "
          "below / above | largest rise of S: wall rates, rise |")
    print("|---|---|---|---|---|---|")
    seen = set()
    for (run, name), (ref, rows, _) in curves.items():
        for label, rs in (("without", ref), (name, rows)):
            holds = (run, label, tuple(f(r, "wall_shear_rate") for r in rs))
            if holds in seen:  # the run without break-up once per run and set of holds
                continue
            seen.add(holds)
            rs = [r for r in rs if not math.isnan(f(r, "shear_stress"))]
            t, sl, o = transition(rs), by_slope(rs), by_order(rs)
            at = f"{t['wall_shear_rate']:.4g}" if t else "none"
            dl = f"{t['stress_dimless']:.3f}" if t else "-"
            s1 = (f"{sl['wall_shear_rate']:.4g}, {sl['slope_below']:.2f} / {sl['slope_above']:.2f}" if sl else "-")
            s2 = (f"{o['wall_rate_above']:.4g} -> {o['wall_rate_below']:.4g}, {o['rise']:+.3f}" if o else "-")
            print(f"| {run} | {label} | {at} | {dl} | {s1} | {s2} |")

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(3, 3, figsize=(13, 11))
    colours = {}

    def colour(label):
        return colours.setdefault(label, f"C{len(colours) % 10}")

    def draw(ax, xs, ys, style, label, drawn):
        """One curve, in its label's colour, once per panel (the run without break-up is the
        same against every break-up folder)."""
        if label in drawn:
            return
        drawn.add(label)
        ax.plot(xs, ys, style, ms=4, color=colour(label), label=label)
    panels = [("foam_shear_rate", "shear_stress", "foam shear rate (1/s)", "stress (Pa)", True),
              ("capillary_number", "stress_dimless", "Ca", "tau<d>/sigma", True),
              ("stress_dimless", "deformation", "tau<d>/sigma", "a/b - 1", False),
              ("stress_dimless", "nematic_order", "tau<d>/sigma", "S", False)]
    for ax, (kx, ky, lx, ly, log) in zip(axes.flat, panels):
        drawn = set()
        for (run, name), (ref, rows, _) in curves.items():
            for rs, style, lab in ((ref, "o-", f"{run} without"), (rows, "s--", f"{run} {name}")):
                pts = [(f(r, kx), f(r, ky)) for r in rs if f(r, kx) > 0 and not math.isnan(f(r, ky))]
                if pts:
                    draw(ax, [p[0] for p in pts], [p[1] for p in pts], style, lab, drawn)
        if log:
            ax.set_xscale("log"), ax.set_yscale("log")
        ax.set_xlabel(lx), ax.set_ylabel(ly)
    axes.flat[0].legend(fontsize=7)
    ax = axes.flat[4]
    for (run, name), (_, _, series) in curves.items():
        ax.plot([s[0] for s in series], [s[1] for s in series], color=colour(f"{run} {name}"), label=f"{run} {name}")
    ax.set_xlabel("time (s)"), ax.set_ylabel("bubbles"), ax.legend(fontsize=7)
    ax = axes.flat[5]  # the size distribution: at the start, the end of the first hold and the end
    drawn = set()
    for run in a.runs:
        path = os.path.join(a.reference, f"run_{run}", "final_state.json")
        if series_path(path):
            with open_text(path) as fh:
                radii = [1e3 * (math.sqrt(shoelace(x["x"], x["y"]) / math.pi) if "x" in x else x["nominal_radius"])
                         for x in json.load(fh)["bubbles"]]
            ax.hist(radii, bins=45, range=(0.3, 1.2), histtype="step", label=f"{run} without ({len(radii)})")
    for b in a.breakup:
        name = os.path.basename(os.path.normpath(b))
        for run in a.runs:
            for t, radii in snapshot_radii(os.path.join(b, f"run_{run}")):
                ax.hist(radii, bins=45, range=(0.3, 1.2), histtype="step", ls="--" if t < 1 else "-",
                        label=f"{run} {name} t = {t:.3g} s ({len(radii)})")
    ax.set_xlabel("area-equivalent radius (mm)"), ax.set_ylabel("bubbles"), ax.legend(fontsize=6)
    ax, drawn = axes.flat[6], set()
    for (run, name), (ref, rows, _) in curves.items():
        for rs, style, lab in ((ref, "o-", f"{run} without"), (rows, "s--", f"{run} {name}")):
            draw(ax, [f(r, "wall_shear_rate") for r in rs], [f(r, "layering_contrast") for r in rs], style, lab,
                 drawn)
    ax.set_xscale("log"), ax.set_xlabel("wall shear rate (1/s)"), ax.set_ylabel("layering contrast")
    ax.legend(fontsize=7)
    # The centroid histograms across the gap at the lowest rate each break-up run has finished
    for ax, run in zip(axes.flat[7:], a.runs):
        drawn = set()
        for (r_, name), (ref_dir, d, pipe) in profiles.items():
            if r_ != run or not curves[(r_, name)][1]:
                continue
            rows = curves[(r_, name)][1]
            rate = f(rows[-1], "wall_shear_rate")
            start, hold = schedule(pipe, sweep_start(rows, pipe))[len(rows) - 1][1:]
            p = pipe["protocol"]
            t0, t1 = start + p.get("transient", 0.25) * hold, start + hold
            ref_sched = schedule(json.load(open(os.path.join(ref_dir, "pipeline.json"))))
            rs0 = [x for x in ref_sched if same_rate(x[0], rate)]
            prof = reference_profile(ref_dir, rs0[0][1] + (t0 - start), rs0[0][1] + (t1 - start)) if rs0 else None
            if prof:
                tot = sum(v for _, v in prof)
                draw(ax, [1e3 * y for y, _ in prof], [v / tot for _, v in prof], "-", f"{run} without", drawn)
            lay = [x for x in (read_csv(os.path.join(d, "layering.csv")) if os.path.exists(os.path.join(d, "layering.csv")) else [])
                   if same_rate(f(x, "wall_shear_rate"), rate)]
            draw(ax, [1e3 * f(x, "y") for x in lay], [f(x, "fraction") for x in lay], "--", f"{run} {name}", drawn)
            ax.set_title(f"run {run}: centroids across the gap at {rate:.3g} 1/s", fontsize=9)
        ax.set_xlabel("y (mm)"), ax.set_ylabel("fraction of centroids"), ax.legend(fontsize=7)
    fig.suptitle("Break-up (issue 23): the same runs with and without bubbles that break")
    fig.tight_layout()
    out = a.out or os.path.join(a.breakup[0], "figures", "breakup.png")
    os.makedirs(os.path.dirname(out), exist_ok=True)
    fig.savefig(out, dpi=120)
    print(f"\nfigure: {out}")


if __name__ == "__main__":
    main()
