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

from study_csv import read_csv


def run_facts(run_dir):
    """mu, sigma, the bubble count and <d>, from the run's final state or, for a run still under
    way (an interim summary), its relaxed state (the same bubbles: nominal radii change only at
    a break-up)."""
    path = os.path.join(run_dir, "final_state.json")
    if not os.path.exists(path):
        name = os.path.basename(os.path.normpath(run_dir))
        path = os.path.join(os.path.dirname(os.path.normpath(run_dir)), name.replace("run_", "relax_", 1),
                            "relaxed_state.json")
        print(f"summarize.py: {run_dir} has not finished: <d> from {path}, the holds so far", file=sys.stderr)
    with open(path) as f:
        state = json.load(f)
    with open(os.path.join(run_dir, "pipeline.json")) as f:
        pipeline = json.load(f)
    radii = [b["nominal_radius"] for b in state["bubbles"]]
    m = pipeline["materials"]
    return {"viscosity": m["viscosity"], "surface_tension": m["surface_tension"],
            "bubbles": len(radii), "mean_diameter": 2 * sum(radii) / len(radii)}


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
