#!/usr/bin/python3
"""Gathers the runs' summary.csv files of a study into one table (workflow/Snakefile's rule
summary): one row per run and rate, with the run's name, viscosity, surface tension, foam seed,
bubble count and mean nominal diameter in front of the run's own columns.

  summarize.py --results workflow/results/reduced --runs I II III IV V VI --out study_summary.csv
"""
import argparse
import csv
import json
import math
import os
import sys

from study_csv import derived, open_text, read_csv, series_path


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
        for r in summary:
            if columns is None:
                columns = ["run", "viscosity", "surface_tension", "bubbles", "mean_diameter"] + list(r.keys())
            elif set(r.keys()) != set(columns[5:]):
                # the same columns, in any order (a summary's order is its pipeline's observables')
                sys.exit(f"summarize.py: error: {run_dir}/summary.csv has other columns than the runs before it: "
                         f"{sorted(set(r.keys()) ^ set(columns[5:]))}")
            row = {"run": run, **facts, **r}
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
        w = csv.DictWriter(f, fieldnames=columns)
        w.writeheader()
        w.writerows(rows)
    print(f"{a.out}: {len(rows)} rows from {len(a.runs)} runs")


if __name__ == "__main__":
    main()
