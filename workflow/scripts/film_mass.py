#!/usr/bin/python3
"""The film-mass sweep's flow curves (workflow/config/film_mass.yaml; docs/study.md, "What sets
the transition"): every run of the sweep, grouped by its films' mass thickness (read from the
run's own pipeline.json) and its foam, beside reference runs of the model's mass at their own
time step (by default the top decade's runs III and IV, dt 1 us), over the sweep's rates (the
reference's holds down to the slowest hold any sweep run has written). Prints Markdown, nothing fitted
by hand:
  1. per run: its mass, foam, time step, holds written, and region D's end as
     dysmal.analysis.transition locates it over the holds above --upper 1/s (the flow curve's
     largest fall of slope where S rises most between neighbouring rates, by more than
     MIN_RISE), or why none is located (no rise of S as large: the run never left D, or never
     entered it);
  2. per wall rate: stress (Pa) and S of every run, one column per run;
  3. per mass and wall rate, over the foams that have the hold: the mean stress and the two
     foams' difference, so that a mass's effect can be set against the foams' own spread.
A run still under way gives the holds it has (its own summary.csv). With --figure, stress and S
against the wall rate: colour by mass, line style by foam.

  film_mass.py [--results workflow/results/film_mass] [--reference workflow/results/top_decade:III,IV]
               [--upper 11.6] [--figure PNG]
"""
import argparse
import json
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "python"))
from dysmal.analysis import MIN_RISE, _f, by_order, d_holds, transition  # noqa: E402
from dysmal.io import read_rows  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from hysteresis import draw_curves  # noqa: E402


def run_info(results, run, label=None):
    """A run's rows and what its pipeline says: mass thickness, time step, and its foam (the run
    file it was made from: the name before its first '_', which is how film_mass.yaml names its
    runs after the top decade's)."""
    folder = os.path.join(results, f"run_{run}")
    path = os.path.join(folder, "summary.csv")
    if not os.path.exists(path):
        return None
    with open(os.path.join(folder, "pipeline.json")) as f:
        p = json.load(f)
    return {"name": label or f"{os.path.basename(os.path.normpath(results))}/{run}", "foam": run.split("_")[0],
            "mass": float(p["materials"]["mass_thickness"]), "dt": float(p["integrator"]["dt"]),
            "rows": read_rows(path)}


def located(rows, upper):
    """(text, transition or None) for a run's holds above `upper`."""
    holds = d_holds(rows, upper)
    if len(holds) < 3:
        return f"{len(holds)} holds above {upper:g} 1/s: too few", None
    t, o = transition(holds), by_order(holds)
    if t is not None:
        return (f"{t['wall_shear_rate']:.4g} 1/s (tau<d>/sigma {t['stress_dimless']:.3f}; S "
                f"{o['order_above']:.3f} -> {o['order_below']:.3f} from {o['wall_rate_above']:.4g} to "
                f"{o['wall_rate_below']:.4g} 1/s)"), t
    if o is None:
        return "none: S never rises as the rate falls", None
    return (f"none: S's largest rise is {o['rise']:+.3f} ({o['wall_rate_above']:.4g} -> "
            f"{o['wall_rate_below']:.4g} 1/s), or the slope's fall is elsewhere; S from {min(_f(r, 'nematic_order') for r in holds):.3f} "
            f"to {max(_f(r, 'nematic_order') for r in holds):.3f}"), None


def key(r):
    return round(_f(r, "wall_shear_rate"), 6)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--results", default="workflow/results/film_mass")
    ap.add_argument("--reference", default="workflow/results/top_decade:III,IV",
                    help="RESULTS:RUN,RUN: runs of the model's mass at their own time step ('' for none)")
    ap.add_argument("--upper", type=float, default=11.6)
    ap.add_argument("--figure")
    a = ap.parse_args()
    runs = []
    names = sorted(d[4:] for d in os.listdir(a.results) if d.startswith("run_"))
    for n in names:
        info = run_info(a.results, n)
        if info:
            runs.append(info)
    if not runs:
        sys.exit(f"film_mass.py: no run in {a.results} has a summary.csv")
    # the reference is compared over the sweep's rates: its holds down to the slowest a sweep's run has
    lowest = min(_f(x, "wall_shear_rate") for r in runs for x in r["rows"])
    if a.reference:
        ref_results, ref_runs = a.reference.rsplit(":", 1)
        for n in ref_runs.split(","):
            info = run_info(ref_results, n)
            if info is None:
                sys.exit(f"film_mass.py: {ref_results}/run_{n}/summary.csv does not exist")
            # the reference's sweep down only (a study may add holds after it)
            rows, k = info["rows"], 1
            while k < len(rows) and _f(rows[k], "wall_shear_rate") < _f(rows[k - 1], "wall_shear_rate"):
                k += 1
            info["rows"] = [x for x in rows[:k] if _f(x, "wall_shear_rate") >= lowest * (1 - 1e-9)]
            runs.append(info)
    runs.sort(key=lambda r: (r["mass"], -r["dt"], r["foam"]))
    print(f"## The film-mass sweep: {a.results}" + (f" with {a.reference}" if a.reference else "") + "\n")
    print(f"### 1. Region D's end per run (dysmal.analysis.transition over the holds above {a.upper:g} 1/s; "
          f"MIN_RISE {MIN_RISE})\n")
    print("| run | mass thickness (m) | foam | dt (us) | holds | D's end |")
    print("|---|---|---|---|---|---|")
    for r in runs:
        text, _ = located(r["rows"], a.upper)
        print(f"| {r['name']} | {r['mass']:.3g} | {r['foam']} | {r['dt'] * 1e6:.3g} | {len(r['rows'])} | {text} |")
    rates = sorted({key(x) for r in runs for x in r["rows"]}, reverse=True)
    by = [{key(x): x for x in r["rows"]} for r in runs]
    print("\n### 2. Stress (Pa) / S per wall rate\n")
    print("| wall rate (1/s) | " + " | ".join(r["name"] for r in runs) + " |")
    print("|---|" + "---|" * len(runs))
    for k in rates:
        cells = [f"{_f(b[k], 'shear_stress'):.4g} / {_f(b[k], 'nematic_order'):.3f}" if k in b else "-" for b in by]
        print(f"| {k:.4g} | " + " | ".join(cells) + " |")
    print("\n### 3. Per mass and time step: mean stress over the foams, and the foams' difference\n")
    groups = {}
    for r, b in zip(runs, by):
        groups.setdefault((r["mass"], r["dt"]), []).append((r, b))
    print("| wall rate (1/s) | " + " | ".join(f"{m:.3g} m, {dt * 1e6:.3g} us: mean (Pa), difference"
                                          for m, dt in groups) + " |")
    print("|---|" + "---|" * len(groups))
    for k in rates:
        cells = []
        for g in groups.values():
            have = [(r["foam"], b[k]) for r, b in g if k in b]
            if not have:
                cells.append("-")
                continue
            s = [_f(x, "shear_stress") for _, x in have]
            mean = sum(s) / len(s)
            diff = (f"{have[0][0]} - {have[1][0]} {100 * (s[0] - s[1]) / mean:+.1f} %" if len(s) == 2 else
                    f"one foam ({have[0][0]})")
            cells.append(f"{mean:.4g}, {diff}")
        print(f"| {k:.4g} | " + " | ".join(cells) + " |")
    missing = [f"{os.path.basename(a.results)}/{n}" for n in names if run_info(a.results, n) is None]
    if missing:
        print(f"\nNo summary yet: {', '.join(missing)}.")
    if a.figure:
        draw(a.figure, runs)


def draw(path, runs):
    colours = {m: f"C{i}" for i, m in enumerate(sorted({r["mass"] for r in runs}))}
    styles, curves = {}, []
    for r in runs:
        style = styles.setdefault((r["foam"], r["dt"]), ["-o", "--s", ":^", "-.v"][len(styles) % 4])
        curves.append((r["rows"], style, {"color": colours[r["mass"]],
                                          "label": f"h {r['mass']:.2g} m, foam {r['foam']}, dt {r['dt'] * 1e6:.2g} us"}))
    draw_curves(path, curves, figsize=(10, 3.8), legend_size=7)


if __name__ == "__main__":
    main()
