#!/usr/bin/python3
"""The polydisperse study's comparison (issue 22, docs/polydisperse.md): for each foam of
workflow/config/polydisperse.yaml (and its second seed where it has run), per wall rate: the
flow curve, tau<d>/sigma against Ca, deformation and nematic order, the layering contrast (the
seed's Fig. 3 measure: std/mean of the centroid histogram's bin fractions, layering.csv) and the
swirl measures (summary.csv: rms non-affine speed (m/s), vorticity (1/s),
correlation length over <d>, D2min). Prints one markdown table and draws two figures:
polydisperse.png, six panels against the foams' measured polydispersity (std/mean of the
nominal radii), and polydisperse_flow.png, the flow curve, tau<d>/sigma against Ca and the
deformation per foam, and polydisperse_profiles.png, the mean velocity profiles per rate
(velocity_profile.csv over the walls' speed). The table's "foam/wall rate" is summary.csv's
foam_shear_rate (the bulk's, fitted to the profile) over the wall rate: 1 for an affine shear, 0
for a plug that slips at the walls.

Each run's folder may be finished (summary.csv) or not: the holds it has finished are used, and
the table says how many each run has. A run of the same name in two --results folders is one foam
continued at other rates (polydisperse_scan_low continues polydisperse_scan's foams): its holds
are put together, and a rate that both folders hold is refused. A measure's seed spread is the
two seeds' half difference.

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
mean and half difference (the seed spread). A last list gives, per rate, each foam's layering
contrast in excess of the lognormal 0.35 foam's as a fraction of the uniform foam's excess, and
the polydispersity at which the lognormal line falls through half of it (excess_table()).

  polydisperse_figures.py [--results workflow/results/polydisperse] [--out DIR]
"""
import argparse
import json
import math
import os
import statistics
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "workflow", "scripts"))
from study_csv import derived, read_csv, series_path  # noqa: E402
from dysmal.io import read_rows_growing  # noqa: E402
from dysmal.analysis import halves, halves_drift, layering_contrast  # noqa: E402,F401  (halves: the check imports it from here)

FOAMS = ["uniform_005", "lognormal_020", "lognormal_035", "bidisperse_14"]


def foams_in(results):
    """The main study's foams in their order, then any other run_NAME folder's NAME (a scan's),
    second seeds (NAME_s2) left to their foam."""
    names = sorted(d[4:] for d in os.listdir(results) if d.startswith("run_")) if os.path.isdir(results) else []
    others = [n for n in names if n not in FOAMS and not (n.endswith("_s2") and n[:-3] in names)]
    return FOAMS + [n for n in others if n not in FOAMS]


def foam_of(run):
    return run[:-3] if run.endswith("_s2") else run


def mark(run):
    return "D" if foam_of(run).startswith("bidisperse") else "o"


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


MERGE_BINS = 1  # --merge-bins


def contrast_by_rate(run_dir, merge=None):
    """The layering contrast per rate from layering.csv's histogram, its bins first summed in
    consecutive groups of `merge` (default MERGE_BINS): a box twice as wide in the gap has bins
    twice as wide for the same count, and the contrast depends on the bins' width, so the
    standard box's is compared with it at merge 2."""
    merge = merge or MERGE_BINS
    path = os.path.join(run_dir, "layering.csv")
    out = {}
    if not os.path.exists(path):
        return out
    by = {}
    for r in read_csv(path):
        by.setdefault(round(f(r, "wall_shear_rate"), 6), []).append(f(r, "fraction"))
    for rate, fr in by.items():
        if len(fr) % merge:
            raise ValueError(f"{path}: {len(fr)} bins at {rate} 1/s do not split into groups of {merge}")
        out[rate] = layering_contrast([sum(fr[i:i + merge]) for i in range(0, len(fr), merge)])
    return out


SWIRL = ["nonaffine_speed", "nonaffine_vorticity", "correlation_length", "d2min"]


def first_hold_start(protocol, ends):
    """When the first hold began: its end (summary.csv's first hold_end_time) less its length from
    the protocol (`holds`, or `hold_strain` over the rate within hold_min/hold_max where those are
    set, or `hold`); 0 for a sweep from a relaxed foam, the start state's time for one that goes on
    from a saved state (polydisperse_low, polydisperse_scan_low); 0 where it cannot be told."""
    rates = protocol.get("rates") or []
    if not ends or math.isnan(ends[0]) or not rates:
        return 0.0
    if protocol.get("holds"):
        length = protocol["holds"][0]
    elif protocol.get("hold_strain"):
        length = protocol["hold_strain"] / rates[0]
        if protocol.get("hold_min", 0) > 0:
            length = max(length, protocol["hold_min"])
        if protocol.get("hold_max", 0) > 0:
            length = min(length, protocol["hold_max"])
    elif protocol.get("hold"):
        length = protocol["hold"]
    else:
        return 0.0
    start = ends[0] - length
    return 0.0 if abs(start) < 1e-6 else start


def convergence(run_dir, rows):
    """Per summary row, the halves ratios of the swirl measures over its hold's window, or {}."""
    path = os.path.join(run_dir, "swirl.csv")
    if not series_path(path) and not os.path.exists(os.path.join(run_dir, "derived.json.gz")):
        return [{} for _ in rows]
    transient, protocol = 0.25, {}
    pj = os.path.join(run_dir, "pipeline.json")
    if os.path.exists(pj):
        protocol = json.load(open(pj)).get("protocol", {})
        transient = protocol.get("transient", transient)
    ends = [f(r, "hold_end_time") for r in rows]
    start0 = first_hold_start(protocol, ends)

    def compute(series=None, last=float("inf")):
        # (a series cut short, passed in with its last time, checks only the holds it reaches)
        series = read_csv(path) if series is None else series
        out, start = [], start0
        for end in ends:
            lo = start + transient * (end - start)
            window = [x for x in series if lo <= f(x, "time") <= end]
            # (a series cut short by its running sweep checks only the holds it covers)
            out.append({k: halves_drift([f(x, k) for x in window]) for k in SWIRL} if end <= last else {})
            start = end
        return out

    # (kept in derived.json.gz for when the series is gone: docs/study.md, "What is kept")
    try:
        # (a sweep from t = 0 keeps the key it had before the first hold's start was in it)
        key = f"polydisperse_figures.convergence ends={ends!r} transient={transient!r}"
        if start0:
            key += f" start={start0!r}"
        got = derived(run_dir, key, ["swirl.csv"], compute)
    except EOFError:
        # a compressed series that its running sweep is still writing ends mid-stream: the holds
        # it covers are checked from what it holds so far, and nothing is recorded in the cache
        series, _ = read_rows_growing(series_path(path))
        last = f(series[-1], "time") if series else float("nan")
        print(f"polydisperse_figures.py: {run_dir}: swirl.csv.gz is still being written (a running "
              f"sweep): its holds checked from its rows so far (to t = {last:.4g} s), not recorded",
              file=sys.stderr)
        got = compute(series, last)
    return [{k: (tuple(v) if isinstance(v, list) else v) for k, v in g.items()} for g in got]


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
        r["bulk_fraction"] = f(r, "foam_shear_rate") / f(r, "wall_shear_rate")
    # the relaxed foam's sizes: the relaxation folder has bubble_sizes.csv; the sweep's own may too
    p = polydispersity(d)
    if math.isnan(p):
        p = polydispersity(os.path.join(results, f"relax_{run}"))
    return {"rows": rows, "polydispersity": p, "profile": profile(d)}


def merge(into, more, run, results):
    """Adds a continuation's holds (a study that takes the same foam on to other rates, as
    polydisperse_scan_low does polydisperse_scan's) to the foam's: its rows after the first
    folder's, its profiles beside them; the polydispersity is the first folder's where it has one
    (a continuation from a saved state has no bubble_sizes.csv of its own). A rate both folders
    hold is an error: which of the two holds to show is not for this script to choose."""
    have = {round(f(r, "wall_shear_rate"), 6) for r in into["rows"]}
    both = sorted(have & {round(f(r, "wall_shear_rate"), 6) for r in more["rows"]})
    if both:
        sys.exit(f"polydisperse_figures.py: error: run {run} has the wall rate(s) {both} in two results "
                 f"folders (the second: {results})")
    into["rows"] = into["rows"] + more["rows"]
    into["profile"] = {**into["profile"], **more["profile"]}
    if math.isnan(into["polydispersity"]):
        into["polydispersity"] = more["polydispersity"]


def profile(run_dir):
    """velocity_profile.csv as {rate: [(y / H, vx / (rate H / 2))]} over the gap H between the
    walls (pipeline.json's scene.box.height_y): -1 and +1 move with the walls; {} without it."""
    vp, pj = os.path.join(run_dir, "velocity_profile.csv"), os.path.join(run_dir, "pipeline.json")
    if not (os.path.exists(vp) and os.path.exists(pj)):
        return {}
    h = json.load(open(pj)).get("scene", {}).get("box", {}).get("height_y")
    if not h:
        return {}
    out = {}
    for r in read_csv(vp):
        rate, v = f(r, "wall_shear_rate"), f(r, "vx_mean")
        if not math.isnan(v):
            out.setdefault(round(rate, 6), []).append((f(r, "y") / h, v / (rate * h / 2)))
    return out


COLUMNS = [("shear_stress", "tau (Pa)", "{:.3g}"), ("stress_dimless", "tau<d>/sigma", "{:.3f}"),
           ("capillary_number", "Ca", "{:.2g}"), ("deformation", "a/b-1", "{:.3f}"),
           ("nematic_order", "S", "{:.2f}"), ("layering_contrast", "layering contrast", "{:.2f}"),
           ("bulk_fraction", "foam/wall rate", "{:.2f}"),
           ("nonaffine_speed", "non-affine rms (m/s)", "{:.3g}"),
           ("nonaffine_vorticity", "vorticity (1/s)", "{:.3g}"), ("swirl_length", "swirl length / <d>", "{:.3g}"),
           ("d2min", "D2min / <d>^2", "{:.3g}")]


def seed_table(data):
    """(foam, mean polydispersity, rate, cells) for every foam and rate that both seeds have."""
    out = []
    for foam in sorted({foam_of(run) for run in data}):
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


def excess_table(data, low="uniform_005", high="lognormal_035"):
    """Per wall rate that both reference foams' first seeds hold: [(rate, [(run, polydispersity,
    fraction)], half-way)], where a foam's fraction is its layering contrast's excess over the
    `high` foam's, over the `low` foam's excess (1 at `low`, 0 at `high`), for every first-seed foam
    that has the rate, in order of polydispersity; half-way is the polydispersity where the
    lognormal and uniform foams' fractions (the figure's joined line, the bidisperse foam left out)
    first fall through 0.5, by linear interpolation between the two foams either side, given with
    those two foams' polydispersities ((half, p0, p1); None where they do not)."""
    out = []
    if low not in data or high not in data:
        return out
    def by_rate(run):
        return {round(f(r, "wall_shear_rate"), 6): f(r, "layering_contrast") for r in data[run]["rows"]}
    lo, hi = by_rate(low), by_rate(high)
    for rate in sorted(set(lo) & set(hi), reverse=True):
        span = lo[rate] - hi[rate]
        if not span or math.isnan(span):
            continue
        foams = []
        for run, d in data.items():
            c = by_rate(run).get(rate)
            if run.endswith("_s2") or c is None or math.isnan(c):
                continue
            foams.append((run, d["polydispersity"], (c - hi[rate]) / span))
        foams.sort(key=lambda x: x[1])
        line = [(p, x) for run, p, x in foams if mark(run) == "o"]
        half = None
        for (p0, x0), (p1, x1) in zip(line, line[1:]):
            if x0 >= 0.5 > x1:
                half = (p0 + (p1 - p0) * (x0 - 0.5) / (x0 - x1), p0, p1)
                break
        out.append((rate, foams, half))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--results", action="append", default=None,
                    help="a study's results folder; repeat to add another's foams, e.g. the scan's "
                         "(default workflow/results/polydisperse)")
    ap.add_argument("--out", default=None, help="folder for the figures (default: the first RESULTS/figures)")
    ap.add_argument("--merge-bins", type=int, default=1,
                    help="sum the layering histogram's bins in groups of this many before the contrast "
                         "(2: the paper's box at the bin width of a box twice as wide in the gap)")
    a = ap.parse_args()
    if a.merge_bins < 1:
        ap.error("--merge-bins must be at least 1")
    global MERGE_BINS
    MERGE_BINS = a.merge_bins
    data = {}
    a.results = a.results or ["workflow/results/polydisperse"]
    for results in a.results:
        for foam in foams_in(results):
            for run in (foam, foam + "_s2"):
                got = load(results, run)
                if got:
                    if run in data:
                        merge(data[run], got, run, results)
                    else:
                        data[run] = got
    if not data:
        sys.exit(f"polydisperse_figures.py: error: no run of {', '.join(a.results)} has a summary.csv yet")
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

    excess = excess_table(data)
    if excess:
        print("\nLayering contrast's excess over lognormal_035's, as a fraction of uniform_005's (first seeds; "
              "half-way: where the lognormal line falls through 0.5)\n")
        for rate, foams, half in excess:
            cells = ", ".join(f"{run} ({p:.3f}) {x:.2f}" for run, p, x in foams)
            print(f"- {rate:.3g} 1/s: {cells}; half-way at "
                  + (f"{half[0]:.3f} (between {half[1]:.3f} and {half[2]:.3f})" if half else "-"))

    out = a.out or os.path.join(a.results[0], "figures")
    os.makedirs(out, exist_ok=True)
    for path in draw(data, out):
        print(f"figure: {path}")


def positive(values):
    """Whether a log axis can show these: some finite value above zero."""
    return any(v > 0 and math.isfinite(v) for v in values)


def draw(data, out):
    """polydisperse.png: the structure and swirl measures against polydispersity, one colour per
    rate, the uniform and lognormal foams joined, the bidisperse foam a diamond, seed 2 open;
    polydisperse_flow.png: per foam, the flow curve, tau<d>/sigma against Ca, and the deformation
    and non-affine speed (over the walls' relative speed) against the wall rate."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import matplotlib.ticker  # noqa: F401
    panels = [("layering_contrast", "layering contrast"), ("nematic_order", "nematic order S"),
              ("deformation", "deformation a/b - 1"), ("nonaffine_speed", "non-affine rms speed (m/s)"),
              ("swirl_length", "swirl length / <d>"), ("d2min", "D2min / <d>^2")]
    rates = sorted({round(f(r, "wall_shear_rate"), 6) for d in data.values() for r in d["rows"]}, reverse=True)
    fig, axes = plt.subplots(2, 3, figsize=(12, 7))
    for ax, (key, label) in zip(axes.flat, panels):
        for ci, rate in enumerate(rates):
            colour = f"C{ci}"
            pts = []
            for run, d in data.items():
                for r in d["rows"]:
                    if round(f(r, "wall_shear_rate"), 6) == rate and not math.isnan(f(r, key)):
                        pts.append((d["polydispersity"], f(r, key), run))
            joined = sorted((p, v) for p, v, run in pts if not run.endswith("_s2") and mark(run) == "o")
            ax.plot([p for p, v in joined], [v for p, v in joined], "-", color=colour,
                    label=f"{rate:.3g} 1/s")
            for p, v, run in pts:
                ax.plot([p], [v], mark(run), color=colour,
                        mfc="none" if run.endswith("_s2") else colour)
        ax.set_xlabel("polydispersity (std/mean of R)")
        ax.set_ylabel(label)
    axes.flat[0].legend(fontsize=8, title="wall rate; diamond: bidisperse\nopen: seed 2", title_fontsize=8)
    fig.suptitle("Polydisperse foams (issue 22), 240 bubbles, run II's parameters")
    fig.tight_layout()
    paths = [os.path.join(out, "polydisperse.png")]
    fig.savefig(paths[0], dpi=120)
    plt.close(fig)

    fig, axes = plt.subplots(1, 3, figsize=(13, 4))
    foams = sorted({foam_of(run) for run in data}, key=lambda n: data.get(n, data.get(n + "_s2"))["polydispersity"])
    for fi, foam in enumerate(foams):
        for run in (foam, foam + "_s2"):
            d = data.get(run)
            if not d:
                continue
            rows = d["rows"]
            style = dict(color=f"C{fi}", marker=mark(foam), mfc="none" if run.endswith("_s2") else f"C{fi}")
            lab = None if run.endswith("_s2") else f"{foam} ({d['polydispersity']:.2f})"
            rate = [f(r, "wall_shear_rate") for r in rows]
            axes[0].plot(rate, [f(r, "shear_stress") for r in rows], "-", label=lab, **style)
            axes[1].plot([f(r, "capillary_number") for r in rows], [f(r, "stress_dimless") for r in rows], "-",
                         **style)
            axes[2].plot(rate, [f(r, "deformation") for r in rows], "-", **style)
    for ax in axes[:2]:
        if any(positive(line.get_xdata()) and positive(line.get_ydata()) for line in ax.get_lines()):
            ax.set_xscale("log")
            ax.set_yscale("log")
    axes[0].set_xlabel("wall shear rate (1/s)")
    axes[0].set_ylabel("wall stress (Pa)")
    axes[1].set_xlabel("Ca = mu gamma_foam <d> / sigma")
    axes[1].set_ylabel("tau <d> / sigma")
    if any(positive(line.get_xdata()) for line in axes[2].get_lines()):
        axes[2].set_xscale("log")
    axes[2].set_xlabel("wall shear rate (1/s)")
    axes[2].set_ylabel("deformation a/b - 1")
    # A hold whose bulk does not flow (the seed's foam at 2.5 1/s) has Ca <= 0, which a log axis
    # cannot show: say so on the panel rather than drop it silently.
    hidden = [f"{run} {f(r, 'wall_shear_rate'):.3g} 1/s" for run, d in data.items() for r in d["rows"]
              if not f(r, "capillary_number") > 0] if axes[1].get_xscale() == "log" else []
    if hidden:
        axes[1].text(0.02, 0.98, "not drawn, Ca <= 0 (bulk at rest):\n" + "\n".join(hidden),
                     transform=axes[1].transAxes, fontsize=8, va="top")
    plain = matplotlib.ticker.FuncFormatter(lambda v, _: f"{v:g}")
    for ax in axes:
        for axis, scale, lim in ((ax.xaxis, ax.get_xscale(), ax.get_xlim()), (ax.yaxis, ax.get_yscale(), ax.get_ylim())):
            if scale == "log":
                axis.set_major_formatter(plain)
                # minor ticks labelled only within a decade, where there is no major tick to read;
                # there, finer ones than 2..9, so that a span such as 0.8-1.8 has labels above 1
                if lim[1] < 10 * lim[0]:
                    axis.set_minor_locator(matplotlib.ticker.LogLocator(
                        subs=(1.2, 1.4, 1.6, 1.8, 2, 2.5, 3, 4, 5, 6, 7, 8, 9)))
                    axis.set_minor_formatter(plain)
                else:
                    axis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    axes[0].legend(fontsize=8, title="foam (polydispersity); open: seed 2", title_fontsize=8)
    fig.tight_layout()
    paths.append(os.path.join(out, "polydisperse_flow.png"))
    fig.savefig(paths[1], dpi=120)
    plt.close(fig)

    fig, axes = plt.subplots(1, len(rates), figsize=(4 * len(rates), 4.2), squeeze=False)
    for ax, rate in zip(axes[0], rates):
        for fi, foam in enumerate(foams):
            for run in (foam, foam + "_s2"):
                pts = data.get(run, {}).get("profile", {}).get(rate)
                if pts:
                    ax.plot([v for y, v in pts], [y for y, v in pts], "-", marker=mark(foam), ms=3, color=f"C{fi}",
                            mfc="none" if run.endswith("_s2") else f"C{fi}",
                            label=None if run.endswith("_s2") else f"{foam} ({data[run]['polydispersity']:.2f})")
        ax.plot([-1, 1], [0, 1], ":", color="0.5", label="affine")
        ax.set_xlim(-1.05, 1.05)
        ax.set_xlabel("vx / (rate H / 2)")
        ax.set_ylabel("y / H")
        ax.set_title(f"{rate:.3g} 1/s", fontsize=10)
    axes[0][0].legend(fontsize=7)
    fig.suptitle("Mean velocity profiles: the walls move at -1 and +1", fontsize=10)
    fig.tight_layout()
    paths.append(os.path.join(out, "polydisperse_profiles.png"))
    fig.savefig(paths[2], dpi=120)
    plt.close(fig)
    return paths


if __name__ == "__main__":
    main()
