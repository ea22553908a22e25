#!/usr/bin/python3
"""Gathers the runs' summary.csv files of a study into one table (workflow/Snakefile's rule
summary): one row per run and rate, with the run's name, viscosity, surface tension, foam seed,
bubble count and mean nominal diameter in front of the run's own columns, and each hold's
steadiness after them (STEADY below).

  summarize.py --results workflow/results/reduced --runs I II III IV V VI --out study_summary.csv
"""
import argparse
import csv
import json
import math
import os
import sys

from study_csv import MissingSeries, derived, open_text, read_csv, series_path
from dysmal.analysis import halves_drift  # (study_csv puts python/ on the path)

# Steadiness, one rule for every hold of every study (docs/study.md, "Steady holds"): each hold's
# window (after its transient) of four series is cut into 8 blocks; halves_Q is |m2 - m1| over
# the standard error of that difference (m1, m2 the means of the first and last four blocks),
# drift_Q is (m2 - m1) over the window's mean. A converged window has halves <= 2 in 97 % of
# cases per quantity (docs/polydisperse.md, "How often a converged hold fails by chance");
# steady is "yes" where all four are.
STEADY = {"stress": ("wall_stress.csv", "stress_mean"), "foam_rate": ("foam_shear_rate.csv", "foam_shear_rate"),
          "S": ("deformation.csv", "nematic_order"), "deformation": ("deformation.csv", "deformation")}
HALVES_LIMIT = 2.0
STEADY_COLUMNS = [c for q in STEADY for c in (f"halves_{q}", f"drift_{q}")] + ["steady"]


def run_facts(run_dir):
    """mu, sigma, the bubble count and <d>, from the run's final state or, for a run still under
    way (an interim summary), its relaxed state (the same bubbles: nominal radii change only at
    a break-up)."""
    path = os.path.join(run_dir, "final_state.json")
    if series_path(path) is None:
        name = os.path.basename(os.path.normpath(run_dir))
        path = os.path.join(os.path.dirname(os.path.normpath(run_dir)), name.replace("run_", "relax_", 1),
                            "relaxed_state.json")
        print(f"summarize.py: {run_dir} has not finished: <d> from {path}, the holds so far", file=sys.stderr)
    with open_text(path) as f:
        state = json.load(f)
    with open(os.path.join(run_dir, "pipeline.json")) as f:
        pipeline = json.load(f)
    radii = [b["nominal_radius"] for b in state["bubbles"]]
    m = pipeline["materials"]
    return {"viscosity": m["viscosity"], "surface_tension": m["surface_tension"],
            "bubbles": len(radii), "mean_diameter": 2 * sum(radii) / len(radii)}


def breaks(run_dir):
    """Whether the run's pipeline has the breakup post-step (its bubbles, and so <d>, change)."""
    with open(os.path.join(run_dir, "pipeline.json")) as f:
        return any(p.get("type") == "breakup" for p in json.load(f).get("post_step", []))


def per_hold(run, run_dir, facts, rows):
    """A run with break-up: each hold's summary measures <d> over the bubbles present at its
    window's last sample (docs/breakup.md), which the final state gives only for the last hold.
    Each row gets that hold's <d>, read back from its stress_dimless, and its bubble count at the
    hold's end (health.csv). Checked: the same <d> from capillary_number (mu gamma <d> / sigma),
    <d> never growing from hold to hold (a split only shrinks it), and the last hold's equal to the
    final state's."""
    ends = [float(r["hold_end_time"]) for r in rows]

    def compute():
        health = read_csv(os.path.join(run_dir, "health.csv"))
        out = []
        for end in ends:
            at = [h for h in health if float(h["time"]) <= end + 1e-9]
            out.append(int(float(at[-1]["bubbles"])) if at else None)
        return out

    counts = derived(run_dir, f"summarize.hold_end_bubbles ends={ends!r}", ["health.csv"], compute)
    prev = math.inf
    for r, n in zip(rows, counts):
        tau, sigma, mu = float(r["shear_stress"]), r["surface_tension"], r["viscosity"]
        d = float(r["stress_dimless"]) * sigma / tau
        g, ca = float(r["foam_shear_rate"]), float(r["capillary_number"])
        if not math.isclose(mu * g * d / sigma, ca, rel_tol=1e-6):
            sys.exit(f"summarize.py: error: run {run} rate {r['wall_shear_rate']}: capillary_number {ca} is not "
                     f"mu gamma <d> / sigma = {mu * g * d / sigma:.6g} with the <d> of its stress_dimless")
        if d > prev * (1 + 1e-8):  # (summary.csv writes 10 digits, so read back <d> carries 1e-10)
            sys.exit(f"summarize.py: error: run {run} rate {r['wall_shear_rate']}: <d> {d:.6g} grew from {prev:.6g}")
        prev = d
        r["mean_diameter"], r["bubbles"] = d, n if n is not None else facts["bubbles"]
    if rows and not math.isclose(rows[-1]["mean_diameter"], facts["mean_diameter"], rel_tol=1e-6):
        sys.exit(f"summarize.py: error: run {run}: the last hold's <d> {rows[-1]['mean_diameter']:.6g} is not the "
                 f"final state's {facts['mean_diameter']:.6g}")


def hold_lengths(protocol, rows):
    """Each summary row's hold (s): the protocol's first, then the time between hold ends (a
    sweep goes from one hold to the next without a break)."""
    ends = [float(r["hold_end_time"]) for r in rows]
    rate = float(rows[0]["wall_shear_rate"])
    if "holds" in protocol:
        first = float(protocol["holds"][0])
    elif "hold_strain" in protocol:
        first = float(protocol["hold_strain"]) / rate
        if protocol.get("hold_min"):
            first = max(first, float(protocol["hold_min"]))
        if protocol.get("hold_max"):
            first = min(first, float(protocol["hold_max"]))
    else:
        first = float(protocol.get("hold", 2.0))
    return [first] + [b - a for a, b in zip(ends, ends[1:])]


def steadiness(run_dir, rows):
    """Per summary row, {column: value} of STEADY_COLUMNS (blank where the series are gone and
    the run's derived.json.gz has no record of them: a study finished before this rule)."""
    with open(os.path.join(run_dir, "pipeline.json")) as f:
        protocol = json.load(f)["protocol"]
    transient = float(protocol.get("transient", 0.25))
    ends = [float(r["hold_end_time"]) for r in rows]
    holds = hold_lengths(protocol, rows)

    def compute():
        files = {n: read_csv(os.path.join(run_dir, n)) for n in {n for n, _ in STEADY.values()}}
        got = {}
        for q, (name, column) in STEADY.items():
            series = [(float(r["time"]), float(r[column])) for r in files[name]]
            got[q] = []
            for end, hold in zip(ends, holds):
                lo = end - hold * (1 - transient)
                got[q].append(halves_drift([v for t, v in series if lo < t <= end + 1e-9]))
        return got
    try:
        got = derived(run_dir, f"summarize.halves blocks=8 transient={transient!r} ends={ends!r}",
                      sorted({n for n, _ in STEADY.values()}), compute)
    except MissingSeries:
        print(f"summarize.py: {run_dir}: no series and no record of their halves: the steadiness columns "
              f"are left blank", file=sys.stderr)
        return [{c: "" for c in STEADY_COLUMNS} for _ in rows]
    out = []
    for i in range(len(rows)):
        cells, steady = {}, True
        for q in STEADY:
            v = got[q][i]
            if v is None:
                cells[f"halves_{q}"] = cells[f"drift_{q}"] = ""
                steady = False
                continue
            cells[f"halves_{q}"], cells[f"drift_{q}"] = f"{v[0]:.3g}", f"{v[1]:.3g}"
            steady = steady and v[0] <= HALVES_LIMIT
        cells["steady"] = "yes" if steady else "no"
        out.append(cells)
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--results", required=True)
    ap.add_argument("--runs", nargs="+", required=True)
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    rows, columns = [], None
    for run in a.runs:
        run_dir = os.path.join(a.results, f"run_{run}")
        summary = read_csv(os.path.join(run_dir, "summary.csv"))
        if not summary:
            sys.exit(f"summarize.py: error: {run_dir}/summary.csv has no rows")
        facts = run_facts(run_dir)
        steady = steadiness(run_dir, summary)
        for r, cells in zip(summary, steady):
            if columns is None:
                columns = ["run", "viscosity", "surface_tension", "bubbles", "mean_diameter"] + list(r.keys())
            elif set(r.keys()) != set(columns[5:]):
                # the same columns, in any order (a summary's order is its pipeline's observables')
                sys.exit(f"summarize.py: error: {run_dir}/summary.csv has other columns than the runs before it: "
                         f"{sorted(set(r.keys()) ^ set(columns[5:]))}")
            row = {"run": run, **facts, **r, **cells}
            rows.append(row)
        if breaks(run_dir):
            per_hold(run, run_dir, facts, [x for x in rows if x["run"] == run])
    # Check the dimensionless columns against the facts (an independent recomputation).
    for r in rows:
        tau, d, sigma = float(r["shear_stress"]), r["mean_diameter"], r["surface_tension"]
        if not math.isclose(tau * d / sigma, float(r["stress_dimless"]), rel_tol=1e-6):
            sys.exit(f"summarize.py: error: run {r['run']} rate {r['wall_shear_rate']}: stress_dimless "
                     f"{r['stress_dimless']} is not tau d / sigma = {tau * d / sigma:.6g}")
    with open(a.out, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=columns + STEADY_COLUMNS)
        w.writeheader()
        w.writerows(rows)
    print(f"{a.out}: {len(rows)} rows from {len(a.runs)} runs")


if __name__ == "__main__":
    main()
