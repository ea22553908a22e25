#!/usr/bin/python3
"""Region D over several trajectories of one material (docs/study.md, "What sets region D"):
prints Markdown tables, nothing fitted by hand.
  1. per trajectory: the located transition out of D (dysmal.analysis.transition over the holds
     from the top rate down to --lowest): its wall rate, tau<d>/sigma and Ca, the S pair and its
     rise, tau<d>/sigma at the last hold in D; whether those holds passed the halves test;
  2. per material: those values' mean, standard deviation and range over its trajectories, the
     95 % interval of the mean (Student's t) and whether it holds the paper's tau<d>/sigma = 0.5;
  3. per material: D's branch tau = a + b gamma_foam^n fitted to every trajectory's holds in D
     together (dysmal.analysis.d_branch), with a 95 % bootstrap interval over trajectories and
     holds (from the draws with at least 3 distinct rates: their count is printed);
  4. the collapse with error bars: at equal Ca, each material's mean tau<d>/sigma over its
     trajectories (ln-ln interpolated) with its standard deviation, and the two materials'
     difference against its standard error; in C (below every trajectory's transition Ca) and in
     D (above every one's);
  5. per trajectory with its series (or their record in derived.json.gz): the time at which the
     first hold's S falls into D (50-sample mean below 0.9, as scripts/d_onset.py), and with
     --figure a plot of S(t) over the first hold, 10-ms means.

A trajectory is MATERIAL=RESULTS:RUN (the run's own RESULTS/run_RUN/summary.csv, so that a study
still under way gives its holds so far; the halves test is read from RESULTS/study_summary.csv
where there is one). Without --trajectory, the region-D study's six: runs III, IV and IV_s3 of
material IV (2 mu0, 2 sigma0; foam seeds 1, 2, 3), V, V_s2 and V_s3 of material V (2 mu0, sigma0).

  region_d.py [--trajectory IV=workflow/results/top_decade:III ...] [--lowest 29.1] [--figure PNG]
"""
import argparse
import json
import math
import os
import sys

from study_csv import MissingSeries, derived, read_csv
from dysmal.analysis import (by_order, d_branch, d_holds, interp_loglog, mean_spread,  # noqa: E402
                             running_onset, transition, _f)

DEFAULT = ["IV=workflow/results/top_decade:III", "IV=workflow/results/top_decade:IV",
           "IV=workflow/results/region_d:IV_s3", "V=workflow/results/top_decade:V",
           "V=workflow/results/region_d:V_s2", "V=workflow/results/region_d:V_s3"]
PAPER = 0.5  # the seed paper's tau<d>/sigma at the transition out of D
# Student's t at 97.5 % by degrees of freedom (the 95 % interval of a mean of n = dof + 1 values)
T975 = {1: 12.706, 2: 4.303, 3: 3.182, 4: 2.776, 5: 2.571, 6: 2.447, 7: 2.365, 8: 2.306, 9: 2.262}
N_MAX = 3.0  # herschel_bulkley's search range for n ends here: a fit at it is not resolved
BIN = 0.01   # s: the S(t) record's bins


def parse(spec):
    material, rest = spec.split("=", 1)
    results, run = rest.rsplit(":", 1)
    return material, results, run


def load(results, run, lowest):
    """The trajectory's holds at and above `lowest` 1/s, each with its halves test ('steady') where
    the study summary has it; None where the run has no summary yet."""
    path = os.path.join(results, f"run_{run}", "summary.csv")
    if not os.path.exists(path):
        return None
    rows = [r for r in read_csv(path) if _f(r, "wall_shear_rate") >= lowest * (1 - 1e-9)]
    study = os.path.join(results, "study_summary.csv")
    if os.path.exists(study):
        steady = {round(_f(r, "wall_shear_rate"), 6): r.get("steady", "") for r in read_csv(study) if r["run"] == run}
        for r in rows:
            r["steady"] = steady.get(round(_f(r, "wall_shear_rate"), 6), "")
    return rows


def foam_seed(results, run):
    """The foam's seed, from the study's relaxation pipeline (kept in git; the relax folders are
    not always)."""
    for path in (os.path.join(results, "pipelines", f"run_{run}_relax.json"),
                 os.path.join(results, f"relax_{run}", "pipeline.json")):
        try:
            with open(path) as f:
                return json.load(f)["scene"]["foam"]["seed"]
        except (OSError, KeyError, TypeError, ValueError):
            continue
    return "?"


def order_record(run_dir, t_end):
    """S(t) over the first hold (0, t_end] in BIN-s means: [(bin centre, mean S)], from the run's
    deformation series while it is there, else from its derived.json.gz; None if neither."""
    def compute():
        bins = {}
        for x in read_csv(os.path.join(run_dir, "deformation.csv")):
            t = float(x["time"])
            if t <= t_end:
                bins.setdefault(int(t / BIN), []).append(float(x["nematic_order"]))
        return [[(k + 0.5) * BIN, sum(v) / len(v)] for k, v in sorted(bins.items())]

    try:
        return derived(run_dir, f"region_d.order_record t_end={t_end!r} bin={BIN!r}", ["deformation.csv"], compute)
    except MissingSeries:
        return None


def onset_time(run_dir, t_end):
    def compute():
        s = [(float(x["time"]), float(x["nematic_order"])) for x in read_csv(os.path.join(run_dir, "deformation.csv"))
             if 0.02 <= float(x["time"]) <= t_end]
        return running_onset(s)
    try:
        return derived(run_dir, f"d_onset.onset t_end={t_end!r} window=50 level=0.9", ["deformation.csv"], compute)
    except MissingSeries:
        return "not kept"


def fmt(m, sd, n, digits=3):
    if n == 0:
        return "-"
    if n == 1 or math.isnan(sd):
        return f"{m:.{digits}f} (one)"
    return f"{m:.{digits}f} ± {sd:.{digits}f}"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--trajectory", action="append", default=None, metavar="MATERIAL=RESULTS:RUN")
    ap.add_argument("--lowest", type=float, default=29.13788260551113,
                    help="the slowest hold used, 1/s (default: the region-D study's last rate, so that every "
                    "trajectory is located over the same rates)")
    ap.add_argument("--draws", type=int, default=1000)
    ap.add_argument("--figure", default=None, help="write S(t) over each trajectory's first hold here (PNG)")
    a = ap.parse_args()
    if a.figure and os.path.exists(a.figure):
        sys.exit(f"error: {a.figure} exists; remove it or name another file")

    trajectories = []  # (material, name, results, run, rows)
    for spec in a.trajectory or DEFAULT:
        try:
            material, results, run = parse(spec)
        except ValueError:
            sys.exit(f"error: --trajectory {spec!r}: expected MATERIAL=RESULTS:RUN")
        if not os.path.isdir(results):
            sys.exit(f"error: --trajectory {spec!r}: no folder {results}")
        trajectories.append((material, f"{os.path.basename(results.rstrip('/'))}/{run}", results, run,
                             load(results, run, a.lowest)))

    print(f"## Region D over trajectories (holds from the top rate down to {a.lowest:.4g} 1/s)\n")
    print("### 1. The transition per trajectory\n")
    print("| material | trajectory | foam seed | holds | transition: wall rate (1/s) | tau<d>/sigma | Ca | "
          "S pair: wall rates (1/s), S | rise | tau<d>/sigma last in D | halves test at the pair |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    located = {}  # material -> [(name, transition, order pair)]
    for material, name, results, run, rows in trajectories:
        seed = foam_seed(results, run)
        if rows is None:
            print(f"| {material} | {name} | {seed} | not run yet | | | | | | | |")
            continue
        holds = d_holds(rows, 0.0)
        t, o = transition(holds), by_order(holds)
        if t is None:
            pair = f"{o['wall_rate_above']:.4g} -> {o['wall_rate_below']:.4g}" if o else ""
            rise = f"{o['rise']:+.3f}" if o else ""
            print(f"| {material} | {name} | {seed} | {len(rows)} | none located | | | {pair} | {rise} | | |")
            continue
        pair = [r for r in rows if min(abs(_f(r, "wall_shear_rate") - o[k]) for k in ("wall_rate_above", "wall_rate_below"))
                < 1e-6 * o["wall_rate_above"]]
        located.setdefault(material, []).append((name, t, o, rows))
        print(f"| {material} | {name} | {seed} | {len(rows)} | {t['wall_shear_rate']:.4g} | {t['stress_dimless']:.3f} | "
              f"{t['capillary_number']:.4f} | {o['wall_rate_above']:.4g} -> {o['wall_rate_below']:.4g}, "
              f"{o['order_above']:.3f} -> {o['order_below']:.3f} | {o['rise']:+.3f} | {o['stress_dimless']:.3f} | "
              f"{' / '.join(r.get('steady') or '?' for r in pair)} |")

    print("\n### 2. Per material: mean ± standard deviation over trajectories\n")
    print("| material | trajectories located | transition's tau<d>/sigma | [min, max] | Ca | wall rate (1/s) | "
          "tau<d>/sigma last in D | its mean's 95 % interval (t) | holds the paper's 0.5 |")
    print("|---|---|---|---|---|---|---|---|---|")
    for material in sorted({m for m, *_ in trajectories}):
        got = located.get(material, [])
        total = sum(1 for m, *rest in trajectories if m == material and rest[-1] is not None)
        tau = [t["stress_dimless"] for _, t, _, _ in got]
        last = [o["stress_dimless"] for _, _, o, _ in got]
        m, sd, se, n = mean_spread(tau)
        ml, sdl, sel, nl = mean_spread(last)
        mc, sdc, _, _ = mean_spread([t["capillary_number"] for _, t, _, _ in got])
        mw, sdw, _, _ = mean_spread([t["wall_shear_rate"] for _, t, _, _ in got])
        if 1 < nl <= 10:
            lo_, hi_ = ml - T975[nl - 1] * sel, ml + T975[nl - 1] * sel
            ival, holds = f"[{lo_:.3f}, {hi_:.3f}]", "yes" if lo_ <= PAPER <= hi_ else "no"
        else:
            ival, holds = "-", "-"
        rng = f"[{min(tau):.3f}, {max(tau):.3f}]" if tau else "-"
        print(f"| {material} | {len(got)} of {total} | {fmt(m, sd, n)} | {rng} | {fmt(mc, sdc, n, 4)} | "
              f"{fmt(mw, sdw, n, 1)} | {fmt(ml, sdl, nl)} | {ival} | {holds} |")

    print("\n### 3. D's branch per material: tau = a + b gamma_foam^n over the trajectories' holds in D\n")
    print("(The holds at and above each trajectory's last hold in D; one fit to them all, a >= 0; "
          f"95 % intervals from {a.draws} bootstrap draws over trajectories and holds.)\n")
    print("| material | holds in D (per trajectory) | a (Pa) | b | n | rms |")
    print("|---|---|---|---|---|---|")
    for material in sorted(located):
        groups = []
        for _, _, o, rows in located[material]:
            groups.append([(_f(r, "foam_shear_rate"), _f(r, "shear_stress")) for r in rows
                           if _f(r, "wall_shear_rate") >= o["wall_rate_above"] * (1 - 1e-9)])
        ci, ok = d_branch(groups, draws=a.draws)
        counts = " + ".join(str(len(g)) for g in groups)
        if ci is None:
            print(f"| {material} | {counts} | fewer than 3 rates: no fit | | | |")
            continue
        cell = {k: f"{v[0]:.3g} [{v[1]:.3g}, {v[2]:.3g}]" for k, v in ci.items()}
        if ci["n"][0] >= N_MAX * (1 - 1e-6):
            cell["n"] += f" (at the search's end, {N_MAX:g}: not resolved)"

        print(f"| {material} | {counts} ({ok} draws fitted) | {cell['tau_y']} | {cell['K']} | {cell['n']} | "
              f"{ci['rms'][0]:.3f} |")

    print("\n### 4. The collapse with error bars: tau<d>/sigma at equal Ca, per material over its trajectories\n")
    mats = sorted(located)
    if len(mats) >= 2:
        m1, m2 = mats[0], mats[1]
        cat = [t["capillary_number"] for g in located.values() for _, t, _, _ in g]
        cas = [_f(r, "capillary_number") for g in located.values() for *_, rows in g for r in rows]
        lo, hi = min(cas), max(cas)
        grid = [10 ** (k / 8) for k in range(math.floor(math.log10(lo) * 8), math.ceil(math.log10(hi) * 8) + 1)]
        print(f"| Ca | where | {m1}: mean ± sd (n) | {m2}: mean ± sd (n) | {m2} - {m1} | its SE | difference / SE |")
        print("|---|---|---|---|---|---|---|")
        for ca in grid:
            vals = {}
            for m in (m1, m2):
                v = [interp_loglog([_f(r, "capillary_number") for r in rows], [_f(r, "stress_dimless") for r in rows], ca)
                     for _, _, _, rows in located[m]]
                vals[m] = [x for x in v if x is not None]
            if len(vals[m1]) < 2 or len(vals[m2]) < 2:
                continue
            where = "C" if all(ca < c for c in cat) else "D" if all(ca > c for c in cat) else "across"
            (a1, s1, e1, n1), (a2, s2, e2, n2) = mean_spread(vals[m1]), mean_spread(vals[m2])
            se = math.hypot(e1, e2)
            print(f"| {ca:.4f} | {where} | {a1:.3f} ± {s1:.3f} ({n1}) | {a2:.3f} ± {s2:.3f} ({n2}) | "
                  f"{a2 - a1:+.3f} ({(a2 / a1 - 1) * 100:+.1f} %) | {se:.3f} | {(a2 - a1) / se:+.1f} |")
    else:
        print("(fewer than two materials with a located transition)")

    print("\n### 5. The first hold: when S falls into D\n")
    print("| material | trajectory | first hold (1/s, s) | onset of D (S's 50-sample mean below 0.9) |")
    print("|---|---|---|---|")
    records = []
    for material, name, results, run, rows in trajectories:
        if not rows:
            continue
        run_dir = os.path.join(results, f"run_{run}")
        end = _f(rows[0], "hold_end_time")
        on = onset_time(run_dir, end)
        on_s = f"{on:.3f} s" if isinstance(on, float) else (f"none in {end:g} s" if on is None else on)
        print(f"| {material} | {name} | {_f(rows[0], 'wall_shear_rate'):.4g}, {end:g} | {on_s} |")
        rec = order_record(run_dir, end)
        if rec:
            records.append((material, name, rec))
    if a.figure:
        if not records:
            sys.exit("error: --figure: no trajectory has its S(t) series or their record")
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(7, 4))
        styles = {m: s for m, s in zip(sorted({m for m, _, _ in records}), ("-", "--", ":", "-."))}
        for material, name, rec in records:
            ax.plot([p[0] for p in rec], [p[1] for p in rec], styles[material], lw=1, label=f"{name} ({material})")
        ax.axhline(0.9, color="grey", lw=0.5)
        ax.set_xlabel("time in the first hold (s)")
        ax.set_ylabel(f"nematic order S ({BIN * 1000:g}-ms means)")
        ax.legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(a.figure, dpi=120)
        print(f"\n(figure: {a.figure})")


if __name__ == "__main__":
    main()
