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
     tau<d>/sigma per run, and S per rate.

  compare.py --results workflow/results/reduced [--layering-run V]
"""
import argparse
import math
import os
import statistics

from study_csv import read_csv


def f(r, k):
    return float(r[k])


def interp_log(xs, ys, x):
    """ln-ln interpolation of y(x) on points sorted by x; None outside their range."""
    pts = sorted((a, b) for a, b in zip(xs, ys) if a > 0 and b > 0)
    for (x0, y0), (x1, y1) in zip(pts, pts[1:]):
        if x0 <= x <= x1 and x1 > x0:
            t = (math.log(x) - math.log(x0)) / (math.log(x1) - math.log(x0))
            return math.exp(math.log(y0) + t * (math.log(y1) - math.log(y0)))
    return None


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--results", required=True)
    ap.add_argument("--layering-run", default="V")
    a = ap.parse_args()
    rows = read_csv(os.path.join(a.results, "study_summary.csv"))
    runs = {}
    for r in rows:
        runs.setdefault(r["run"], []).append(r)

    print("### 1. Collapse: tau<d>/sigma across runs at equal Ca\n")
    print("| Ca | runs covering it | mean tau<d>/sigma | spread (max/min - 1) |")
    print("|---|---|---|---|")
    cas = sorted(f(r, "capillary_number") for r in rows if f(r, "capillary_number") > 0)
    lo, hi = cas[0], cas[-1]
    k = 0
    while True:
        ca = lo * 10 ** (k / 2)
        if ca > hi:
            break
        k += 1
        vals = {}
        for name, rs in runs.items():
            v = interp_log([f(r, "capillary_number") for r in rs], [f(r, "stress_dimless") for r in rs], ca)
            if v is not None:
                vals[name] = v
        if len(vals) >= 2:
            print(f"| {ca:.3g} | {' '.join(sorted(vals))} | {statistics.mean(vals.values()):.3g} | "
                  f"{max(vals.values()) / min(vals.values()) - 1:.0%} |")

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
            m = statistics.mean(fr)
            print(f"| {rate:.3g} | {statistics.pstdev(fr) / m:.2f} | {tau.get(round(rate, 6), float('nan')):.3g} |")

    print("\n### 5. Deformation and nematic order against tau<d>/sigma\n")
    print("| run | tau<d>/sigma range | a/b-1 range | least-squares a/b-1 = c0 + c1 tau<d>/sigma | S from high to low stress |")
    print("|---|---|---|---|---|")
    for name, rs in runs.items():
        x = [f(r, "stress_dimless") for r in rs]
        y = [f(r, "deformation") for r in rs]
        mx, my = statistics.mean(x), statistics.mean(y)
        c1 = sum((u - mx) * (v - my) for u, v in zip(x, y)) / sum((u - mx) ** 2 for u in x)
        c0 = my - c1 * mx
        s = " ".join(f"{f(r, 'nematic_order'):.2f}" for r in rs)
        print(f"| {name} | {min(x):.3g} - {max(x):.3g} | {min(y):.3f} - {max(y):.3f} | {c0:.3f} + {c1:.3f} x | {s} |")


if __name__ == "__main__":
    main()
