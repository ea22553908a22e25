#!/usr/bin/python3
"""The numbers docs/study.md sets beside the seed paper's claims, computed from a study's
summary and layering files (prints Markdown tables; nothing here is fitted by hand):
  1. the collapse: spread of tau<d>/sigma across runs at equal Ca (log-interpolated), low to high Ca;
  2. the flow regimes: local slope d ln tau / d ln gamma_foam and effective viscosity tau/gamma_foam
     between consecutive rates, per run;
  3. runs III and IV (another initial configuration): relative stress difference per rate;
  4. layering per rate (run V by default): the contrast of the centroid histogram, the standard
     deviation of the bin fractions over their mean (0 for a uniform gap; larger for layers);
  5. deformation and nematic order against tau<d>/sigma: a least-squares line of a/b - 1 on
     tau<d>/sigma per run, and S per rate; then its slope below and at/above each run's transition;
  6. the transition per run, located two ways (flow_curve.py: where the flow curve's log-log slope
     falls most as the rate rises, and the nematic order's largest rise as the rate falls), with
     tau<d>/sigma, Ca, the slopes and the effective viscosity there, and whether the two agree to
     one rate step (a located transition, flow_curve.transition); then the spread of tau<d>/sigma
     across runs at equal Ca below, across and above the located transitions;
  7. the flow pattern per run and rate: the foam rate over the wall rate (above 1: the rows at
     the walls move with them and the interior shears faster; below: the foam slips at the walls)
     and the velocity profile's alternation index (flow_curve.alternation: 0 for a straight
     profile, about 2 for rows that slide over each other as wholes; not given where the foam rate
     is under a quarter of the wall rate, a plug whose increments are noise).

  compare.py --results workflow/results/reduced [--summary CSV] [--layering-run V]
"""
import argparse
import math
import os
import statistics

from flow_curve import alternation, by_order, by_slope, d_holds, spread, transition
from dysmal.analysis import regions  # noqa: E402  (flow_curve puts python/ on the path)
from study_csv import read_csv
from dysmal.analysis import layering_contrast  # (study_csv puts python/ on the path)


def f(r, k):
    return float(r[k])


def line_fit(rs):
    """The least-squares line a/b - 1 = c0 + c1 tau<d>/sigma over rows rs: (c0, c1), or None with
    fewer than two distinct tau<d>/sigma."""
    x = [f(r, "stress_dimless") for r in rs]
    y = [f(r, "deformation") for r in rs]
    if len(rs) < 2:
        return None
    mx, my = statistics.mean(x), statistics.mean(y)
    sxx = sum((u - mx) ** 2 for u in x)
    if not sxx > 0:
        return None
    c1 = sum((u - mx) * (v - my) for u, v in zip(x, y)) / sxx
    return my - c1 * mx, c1


def fit_slope(rs):
    """The slope of line_fit over rows rs, with their count."""
    fit = line_fit(rs)
    return f"{fit[1]:.2f} ({len(rs)})" if fit else f"- ({len(rs)})"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--results", required=True)
    ap.add_argument("--summary", default=None, help="the study summary (default RESULTS/study_summary.csv)")
    ap.add_argument("--layering-run", default="V")
    ap.add_argument("--upper", type=float, default=11.6,
                    help="the highest wall rate of regions A + B (1/s); region D's end is looked for above it")
    ap.add_argument("--regions", action="store_true",
                    help="section 8: the regions A-D placed by dysmal.analysis.regions (a summary that "
                         "reaches the lower decade: the joined one)")
    a = ap.parse_args()
    rows = read_csv(a.summary or os.path.join(a.results, "study_summary.csv"))
    runs = {}
    for r in rows:
        runs.setdefault(r["run"], []).append(r)

    print("### 1. Collapse: tau<d>/sigma across runs at equal Ca\n")
    print("| Ca | runs covering it | mean tau<d>/sigma | spread (max/min - 1) |")
    print("|---|---|---|---|")
    cas = sorted(f(r, "capillary_number") for r in rows if f(r, "capillary_number") > 0)
    grid = [cas[0] * 10 ** (k / 2) for k in range(200) if cas[0] * 10 ** (k / 2) <= cas[-1]]
    for ca, vals, sp, _ in spread(runs, {}, grid=grid):
        print(f"| {ca:.3g} | {' '.join(sorted(vals))} | {statistics.mean(vals.values()):.3g} | {sp:.0%} |")

    print("\n### 2. Flow regimes: local slope and effective viscosity between consecutive rates\n")
    print("| run | wall rates (1/s) | gamma_foam (1/s) | tau (Pa) | d ln tau / d ln gamma_foam | tau/gamma_foam (Pa s) |")
    print("|---|---|---|---|---|---|")
    for name, rs in runs.items():
        for r0, r1 in zip(rs, rs[1:]):
            g0, g1, t0, t1 = f(r0, "foam_shear_rate"), f(r1, "foam_shear_rate"), f(r0, "shear_stress"), f(r1, "shear_stress")
            slope = (math.log(t1 / t0) / math.log(g1 / g0)) if g0 > 0 and g1 > 0 and g0 != g1 else float("nan")
            print(f"| {name} | {f(r0, 'wall_shear_rate'):.3g} -> {f(r1, 'wall_shear_rate'):.3g} | {g0:.3g} -> {g1:.3g} | "
                  f"{t0:.3g} -> {t1:.3g} | {slope:.2f} | {t0 / g0:.3g} -> {t1 / g1:.3g} |")

    if "III" in runs and "IV" in runs:
        print("\n### 3. Runs III and IV (same mu and sigma, another initial configuration)\n")
        print("| wall rate (1/s) | tau III (Pa) | tau IV (Pa) | IV/III - 1 | a/b-1 III | a/b-1 IV | S III | S IV |")
        print("|---|---|---|---|---|---|---|---|")
        for r3, r4 in zip(runs["III"], runs["IV"]):
            print(f"| {f(r3, 'wall_shear_rate'):.3g} | {f(r3, 'shear_stress'):.3g} | {f(r4, 'shear_stress'):.3g} | "
                  f"{f(r4, 'shear_stress') / f(r3, 'shear_stress') - 1:+.1%} | {f(r3, 'deformation'):.3f} | "
                  f"{f(r4, 'deformation'):.3f} | {f(r3, 'nematic_order'):.2f} | {f(r4, 'nematic_order'):.2f} |")

    lay_path = os.path.join(a.results, f"run_{a.layering_run}", "layering.csv")
    if os.path.exists(lay_path):
        print(f"\n### 4. Layering, run {a.layering_run}: contrast of the centroid histogram per rate\n")
        print("| wall rate (1/s) | contrast (std/mean of bin fractions) | tau (Pa) |")
        print("|---|---|---|")
        by_rate = {}
        for r in read_csv(lay_path):
            by_rate.setdefault(f(r, "wall_shear_rate"), []).append(f(r, "fraction"))
        tau = {round(f(r, "wall_shear_rate"), 6): f(r, "shear_stress") for r in runs.get(a.layering_run, [])}
        for rate, fr in by_rate.items():
            print(f"| {rate:.3g} | {layering_contrast(fr):.2f} | {tau.get(round(rate, 6), float('nan')):.3g} |")

    print("\n### 5. Deformation and nematic order against tau<d>/sigma\n")
    print("| run | tau<d>/sigma range | a/b-1 range | least-squares a/b-1 = c0 + c1 tau<d>/sigma | S from high to low stress |")
    print("|---|---|---|---|---|")
    for name, rs in runs.items():
        x = [f(r, "stress_dimless") for r in rs]
        y = [f(r, "deformation") for r in rs]
        c0, c1 = line_fit(rs)
        s = " ".join(f"{f(r, 'nematic_order'):.2f}" for r in rs)
        print(f"| {name} | {min(x):.3g} - {max(x):.3g} | {min(y):.3f} - {max(y):.3f} | {c0:.3f} + {c1:.3f} x | {s} |")

    print("\n| run | d(a/b-1)/d(tau<d>/sigma) below the transition (points) | at and above it (points) |")
    print("|---|---|---|")
    for name, rs in runs.items():
        t = transition(d_holds(rs, a.upper))
        if not t:
            print(f"| {name} | no transition located | |")
            continue
        below = [r for r in rs if 0 < f(r, "foam_shear_rate") < t["foam_shear_rate"]]
        above = [r for r in rs if f(r, "foam_shear_rate") >= t["foam_shear_rate"]]
        print(f"| {name} | {fit_slope(below)} | {fit_slope(above)} |")

    print("\n### 6. The transition, located two ways, and the spread of the curves either side\n")
    print("| run | flow curve: wall rate (1/s) | tau<d>/sigma | Ca | slope below / above | "
          "tau/gamma_foam below / above (Pa s) | nematic order: wall rates (1/s) | S above -> below | "
          "tau<d>/sigma (last in D) | located (both at one step) |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    transitions = {}
    for name, rs in runs.items():
        t, o = by_slope(d_holds(rs, a.upper)), by_order(d_holds(rs, a.upper))
        transitions[name] = transition(d_holds(rs, a.upper))
        ts = (f"{t['wall_shear_rate']:.4g} | {t['stress_dimless']:.3f} | {t['capillary_number']:.3g} | "
              f"{t['slope_below']:.2f} / {t['slope_above']:.2f} | {t['viscosity_below']:.3g} / {t['viscosity_above']:.3g}"
              if t else "- | - | - | - | -")
        os_ = (f"{o['wall_rate_above']:.4g} -> {o['wall_rate_below']:.4g} | {o['order_above']:.2f} -> "
               f"{o['order_below']:.2f} | {o['stress_dimless']:.3f}" if o else "- | - | -")
        print(f"| {name} | {ts} | {os_} | {'yes' if transitions[name] else 'no'} |")
    print("\n| Ca | where (against the covering runs' transitions) | runs | mean tau<d>/sigma | spread (max/min - 1) |")
    print("|---|---|---|---|---|")
    for ca, vals, sp, where in spread(runs, transitions):
        print(f"| {ca:.3g} | {where} | {' '.join(sorted(vals))} | {statistics.mean(vals.values()):.3g} | {sp:.0%} |")

    print("\n### 7. Flow pattern: foam rate / wall rate, and the velocity profile's alternation index\n")
    rates = sorted({round(f(r, "wall_shear_rate"), 6) for r in rows}, reverse=True)
    print("| run | " + " | ".join(f"{x:.3g}" for x in rates) + " |")
    print("|---|" + "---|" * len(rates))
    for name, rs in runs.items():
        ratio = {round(f(r, "wall_shear_rate"), 6): f(r, "foam_shear_rate") / f(r, "wall_shear_rate") for r in rs}
        alt = {}
        path = os.path.join(a.results, f"run_{name}", "velocity_profile.csv")
        if os.path.exists(path):
            prof = {}
            for r in read_csv(path):
                prof.setdefault(round(f(r, "wall_shear_rate"), 6), []).append((f(r, "y"), f(r, "vx_mean")))
            alt = {rate: alternation([v for _, v in sorted(p)]) for rate, p in prof.items()}
        cells = []
        for x in rates:
            q, al = ratio.get(x), alt.get(x)
            # where the interior hardly shears (a plug sliding at the walls) the increments are
            # noise and the index means nothing: left out below a quarter of the wall rate
            cells.append("-" if q is None else f"{q:.2f} / {al:.2f}" if al is not None and q >= 0.25
                         else f"{q:.2f} / -")
        print(f"| {name} | " + " | ".join(cells) + " |")

    if a.regions:
        regions_section(runs, {n: t for n, t in transitions.items() if t}, a.upper)


def regions_section(runs, transitions, upper):
    """Section 8: the boundaries of the paper's regions by the rules of dysmal.analysis.regions."""
    b = regions(runs, transitions, upper)
    print(f"\n### 8. Regions A-D by the stated rules (dysmal.analysis.regions; A + B at or below {upper:g} 1/s)\n")
    print("| boundary | rule | per run: foam rate (1/s), Ca | median Ca | interval |")
    print("|---|---|---|---|---|")
    rules = {"AB": "largest rise of S as the rate falls, from a flowing hold below the upper rate, if > MIN_RISE: that hold",
             "BC": "A + B's Herschel-Bulkley fit rises above C's line (all runs, dimensionless)",
             "CD": "the located transition"}
    for key in ("AB", "BC", "CD"):
        x = b.get(key)
        if not x:
            print(f"| {key[0]}/{key[1]} | {rules[key]} | not placed | - | - |")
            continue
        per = "; ".join(f"{n} {g:.3g}, {ca:.3g}" for n, (g, ca) in sorted(x["runs"].items()))
        iv = f"[{x['interval'][0]:.3g}, {x['interval'][1]:.3g}] (bootstrap)" if "interval" in x else \
            f"runs {min(v[1] for v in x['runs'].values()):.3g}-{max(v[1] for v in x['runs'].values()):.3g}"
        print(f"| {key[0]}/{key[1]} | {rules[key]} | {per} | {x['capillary_number']:.3g} | {iv} |")
    if "BC" in b:
        ft = b["BC"]["fit"]
        print(f"\nA + B: tau<d>/sigma = {ft['ab_tau_y']:.3g} + {ft['ab_K']:.3g} Ca^{ft['ab_n']:.3g} (rms {ft['ab_rms']:.2g}); "
              f"C: {ft['c_a']:.3g} + {ft['c_b']:.3g} Ca (rms {ft['c_rms']:.2g}).")


if __name__ == "__main__":
    main()
