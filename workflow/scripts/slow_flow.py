#!/usr/bin/python3
"""The paper's regions A and B in a study summary, by stated rules (docs/study.md, "The lower
decade"): per run, and for all runs together in the dimensionless form,

- the Herschel-Bulkley fit tau = tau_y + K gamma^n to the holds at or below --upper 1/s (the wall
  rate where B is taken to end), against the FOAM's shear rate: slip at the walls is left out by
  using the rate the bulk actually shears at, so tau_y is the stress at which the bulk stops;
  with 95 % intervals from a seeded bootstrap over the holds (and, for all runs together, over
  the runs: dysmal.analysis.bootstrap). Plugs (the bulk shearing at less than 1 % of the walls'
  rate: a solid sliding on its wall films, whose stress is the films' friction) are left out of
  the fit and listed;
- the sensitivity to where B ends: the same fit with the upper rate one and two rate steps lower;
- the largest change of the nematic order S between neighbouring holds below --upper (the
  paper's abrupt change at the A/B transition), its size and where;
- the holds that are not steady by the summary's halves test (they are fitted, and named).

  slow_flow.py --summary workflow/results/lower_decade/study_summary_21.csv [--upper 11.6] [--draws 1000]
"""
import argparse
import csv
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "python"))
from dysmal.analysis import bootstrap, herschel_bulkley, largest_order_change  # noqa: E402
# A plug (the bulk shearing at under 1 % of the walls' rate): its stress is the walls' films'
# friction on a sliding solid, not the foam's flow, so it is left out of the fit.
from dysmal.analysis import is_plug as plug  # noqa: E402


def fit_points(pts):
    return herschel_bulkley([p[0] for p in pts], [p[1] for p in pts])


def fmt_ci(ci, key, digits=3):
    whole, lo, hi = ci[key]
    return f"{whole:.{digits}g} [{lo:.{digits}g}, {hi:.{digits}g}]"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--summary", required=True)
    ap.add_argument("--upper", type=float, default=11.6, help="the highest wall rate of A + B (1/s)")
    ap.add_argument("--draws", type=int, default=1000)
    a = ap.parse_args()
    with open(a.summary) as f:
        rows = list(csv.DictReader(f))
    runs = {}
    for r in rows:
        runs.setdefault(r["run"], []).append(r)
    walls = sorted({float(r["wall_shear_rate"]) for r in rows}, reverse=True)
    below = [w for w in walls if w <= a.upper * (1 + 1e-9)]
    uppers = below[:3]  # B ending at the given rate, then one and two rate steps lower
    print(f"# {a.summary}: {len(runs)} runs; A + B = the holds at or below {a.upper:g} 1/s "
          f"({len(below)} rates); fits against the foam's shear rate, 95 % bootstrap intervals ({a.draws} draws)")
    print("| run | upper wall rate (1/s) | holds fitted | tau_y (Pa) | K | n | rms | plugs left out | not steady |")
    print("|---|---|---|---|---|---|---|---|---|")
    groups_dimless = {u: [] for u in uppers}
    for run, rs in runs.items():
        for u in uppers:
            sel = [r for r in rs if float(r["wall_shear_rate"]) <= u * (1 + 1e-9)]
            pts = [(float(r["foam_shear_rate"]), float(r["shear_stress"])) for r in sel if not plug(r)]
            plugs = [r["wall_shear_rate"] for r in sel if plug(r)]
            unsteady = [r["wall_shear_rate"] for r in sel if r.get("steady") == "no"]
            # (three parameters: a fit needs four holds at least to have a residual)
            ci, _ = bootstrap([pts], fit_points, draws=a.draws) if len(pts) >= 4 else (None, 0)
            cells = ([fmt_ci(ci, "tau_y"), fmt_ci(ci, "K"), fmt_ci(ci, "n"), f"{ci['rms'][0]:.2g}"]
                     if ci else ["-"] * 4)
            print(f"| {run} | {u:.4g} | {len(pts)} | " + " | ".join(cells)
                  + f" | {', '.join(plugs) or '-'} | {', '.join(unsteady) or '-'} |")
            groups_dimless[u].append([(float(r["capillary_number"]), float(r["stress_dimless"])) for r in sel
                                      if not plug(r) and float(r["capillary_number"]) > 0])
    print()
    print("All runs together, tau<d>/sigma = tau_y' + K' Ca^n (bootstrap over runs and holds):")
    print("| upper wall rate (1/s) | points | tau_y<d>/sigma | K' | n | rms |")
    print("|---|---|---|---|---|---|")
    for u in uppers:
        groups = [g for g in groups_dimless[u] if g]
        ci, _ = bootstrap(groups, fit_points, draws=a.draws)
        if ci:
            print(f"| {u:.4g} | {sum(map(len, groups))} | {fmt_ci(ci, 'tau_y')} | {fmt_ci(ci, 'K')} | "
                  f"{fmt_ci(ci, 'n')} | {ci['rms'][0]:.2g} |")
    print()
    print("The largest change of S between neighbouring holds at or below the upper rate:")
    print("| run | between (1/s) | S | change |")
    print("|---|---|---|---|")
    for run, rs in runs.items():
        c = largest_order_change(rs, a.upper)
        if c:
            print(f"| {run} | {c['wall_rate_above']:.4g} -> {c['wall_rate_below']:.4g} | "
                  f"{c['order_above']:.3f} -> {c['order_below']:.3f} | {c['change']:+.3f} |")


if __name__ == "__main__":
    main()
