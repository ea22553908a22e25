#!/usr/bin/python3
"""Does outline redistribution move a foam whose walls are stopped (docs/model.md, "The
remesher at rest")? Each case continues a committed final state with the study's own pipeline,
the walls at 1e-6 1/s (the shear driver takes no zero rate: a wall moves 2e-8 m in 0.1 s), once
with the pipeline's redistribution and once without it, and compares the power that
redistribution puts in, the films' dissipation, the stored energy's rate and the swirl
observable's non-affine rms speed and correlation length, in six equal windows of the hold.
With the walls at rest a foam can only relax: every power but redistribution's must fall, and
any motion that stays is made by the post-step. Two cases hold the study's own 0.5 1/s from the
same state, with and without redistribution, so that the sheared plug's numbers stand beside
the resting foam's.

Cases (states and pipelines in git):
  lognormal_035 after its 0.5 1/s hold (workflow/results/polydisperse_low/run_lognormal_035),
    at rest with and without redistribution for 0.3 s, with redistribution at a quarter of its
    rate for 0.1 s, and sheared at 0.5 and at 1.16 1/s for 0.1 s with and without it;
  lognormal_035 after its 2.5 1/s hold, where it flows (workflow/results/polydisperse/
    run_lognormal_035), sheared on at 2.5 1/s for 0.2 s with and without redistribution;
  uniform_005 after its 2.5 1/s hold, a plug there (workflow/results/polydisperse/run_uniform_005),
    at rest with and without redistribution for 0.1 s;
  lognormal_035 after its 0.5 1/s hold at rest again, at half the time step (5e-7 s) for 0.1 s:
    is what redistribution puts in an error of the step?
About 11 min of one core (6 with --jobs 2). Writes docs/figures/remesher_at_rest.csv (one row
per case and window) and prints a markdown table.
  remesher_at_rest.py [--shear build/shear] [--out out/remesher_at_rest] [--jobs 2] [--overwrite | --reuse]
(--reuse reads the cases already run in --out instead of running them again.)
"""
import argparse
import concurrent.futures
import csv
import json
import os
import statistics
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "python"))
from dysmal.io import read_rows  # noqa: E402  (pure Python: no build needed)

RESULTS = os.path.join(ROOT, "workflow", "results")
LOGNORMAL = (os.path.join(RESULTS, "polydisperse_low", "pipelines", "run_lognormal_035_sweep.json"),
             os.path.join(RESULTS, "polydisperse_low", "run_lognormal_035", "final_state.json.gz"))
FLOWING = (os.path.join(RESULTS, "polydisperse", "pipelines", "run_lognormal_035_sweep.json"),
           os.path.join(RESULTS, "polydisperse", "run_lognormal_035", "final_state.json.gz"))
UNIFORM = (os.path.join(RESULTS, "polydisperse", "pipelines", "run_uniform_005_sweep.json"),
           os.path.join(RESULTS, "polydisperse", "run_uniform_005", "final_state.json.gz"))
REST = 1e-6  # 1/s
# name, (pipeline, state), wall rate, hold (s), redistribution: None (the pipeline's), 0 (none) or
# the factor on its rate; and the time step (s), None for the pipeline's
CASES = [("lognormal_035_rest", LOGNORMAL, REST, 0.3, None, None),
         ("lognormal_035_rest_no_redistribution", LOGNORMAL, REST, 0.3, 0, None),
         ("lognormal_035_rest_quarter_rate", LOGNORMAL, REST, 0.1, 0.25, None),
         ("lognormal_035_sheared_0.5", LOGNORMAL, 0.5, 0.1, None, None),
         ("lognormal_035_sheared_0.5_no_redistribution", LOGNORMAL, 0.5, 0.1, 0, None),
         ("lognormal_035_sheared_1.16", LOGNORMAL, 1.16, 0.1, None, None),
         ("lognormal_035_sheared_1.16_no_redistribution", LOGNORMAL, 1.16, 0.1, 0, None),
         ("lognormal_035_sheared_2.5", FLOWING, 2.4991442404369844, 0.2, None, None),
         ("lognormal_035_sheared_2.5_no_redistribution", FLOWING, 2.4991442404369844, 0.2, 0, None),
         ("uniform_005_rest", UNIFORM, REST, 0.1, None, None),
         ("uniform_005_rest_no_redistribution", UNIFORM, REST, 0.1, 0, None),
         ("lognormal_035_rest_half_dt", LOGNORMAL, REST, 0.1, None, 5e-7)]
WINDOWS = 6
KEEP = ("wall_stress", "health", "swirl")  # the observables these numbers need


def config(pipeline, state, rate, hold, redistribution, dt=None):
    with open(pipeline) as f:
        c = json.load(f)
    if dt is not None:
        c["integrator"]["dt"] = dt
    c["scene"]["state"] = state
    c["protocol"] = {"rates": [rate], "holds": [hold], "transient": 0.25, "checkpoint_every": 0}
    c["observables"] = [o for o in c["observables"] if o["type"] in KEEP]
    c["threads"] = 1
    if redistribution == 0:
        c["post_step"] = [p for p in c["post_step"] if p["type"] != "redistribute"]
    elif redistribution is not None:
        for p in c["post_step"]:
            if p["type"] == "redistribute":
                p["rate"] *= redistribution
    c["output"] = {"compress": True, "precision": 9}
    return c


def run(a, case):
    name, (pipeline, state), rate, hold, red, dt = case
    if a.reuse and os.path.isfile(os.path.join(a.out, name, "summary.csv")):
        return windows(os.path.join(a.out, name), name, rate, red)
    path = os.path.join(a.out, name + ".json")
    with open(path, "w") as f:
        json.dump(config(pipeline, state, rate, hold, red, dt), f, indent=1)
    cmd = [a.shear, "--config", path, "--out", os.path.join(a.out, name)] + (["--overwrite"] if a.overwrite else [])
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"remesher_at_rest.py: {name}: shear exited {p.returncode}:\n{p.stderr[-2000:]}")
    return windows(os.path.join(a.out, name), name, rate, red)


def windows(folder, name, rate, red):
    health = read_rows(os.path.join(folder, "health.csv.gz"))
    swirl = read_rows(os.path.join(folder, "swirl.csv.gz"))
    t0, t1 = float(health[0]["time"]), float(health[-1]["time"])
    w = (t1 - t0) / WINDOWS
    out = []
    for k in range(WINDOWS):
        a, b = t0 + k * w, t0 + (k + 1) * w

        def mean(rows, key):
            return statistics.mean(float(r[key]) for r in rows if a <= float(r["time"]) < b)
        out.append({"case": name, "wall_rate": rate,
                    "redistribution": "pipeline's" if red is None else ("none" if red == 0 else f"x{red:g}"),
                    "t_from": a - t0, "t_to": b - t0,
                    "power_post_step": mean(health, "power_post_step"),
                    "power_dissipated": mean(health, "power_dissipated"),
                    "power_stored": mean(health, "power_stored"),
                    "power_in": mean(health, "power_in"),
                    "nonaffine_speed": mean(swirl, "nonaffine_speed"),
                    "correlation_length": mean(swirl, "correlation_length")})
    return out


def arguments(prog, doc, out_name):
    """The command line both remesher scripts take (this one and remesher_resolution.py)."""
    ap = argparse.ArgumentParser(prog=prog, description=doc.split("\n\n")[0])
    ap.add_argument("--shear", default=os.path.join(ROOT, "build", "shear"))
    ap.add_argument("--out", default=os.path.join(ROOT, "out", out_name))
    ap.add_argument("--jobs", type=int, default=1)
    how = ap.add_mutually_exclusive_group()
    how.add_argument("--overwrite", action="store_true", help="rerun into case folders that exist")
    how.add_argument("--reuse", action="store_true", help="read the cases that --out holds, run the others")
    a = ap.parse_args()
    if not os.access(a.shear, os.X_OK):
        sys.exit(f"{prog}: {a.shear}: no shear program (build first: scripts/build.sh)")
    return a


def run_cases(a, run_one, cases, csv_name):
    """Runs the cases (--jobs at a time), writes their rows to docs/figures/CSV_NAME, returns them."""
    os.makedirs(a.out, exist_ok=True)
    with concurrent.futures.ThreadPoolExecutor(max(1, a.jobs)) as pool:
        rows = [r for rs in pool.map(lambda c: run_one(a, c), cases) for r in rs]
    out_csv = os.path.join(ROOT, "docs", "figures", csv_name)
    with open(out_csv, "w", newline="") as f:
        w = csv.DictWriter(f, list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    return rows, out_csv


def main():
    a = arguments("remesher_at_rest.py", __doc__, "remesher_at_rest")
    for _, (pipeline, state), *_ in CASES:
        for f in (pipeline, state):
            if not os.path.isfile(f):
                sys.exit(f"remesher_at_rest.py: {f}: missing (a committed file of the polydisperse studies)")
    rows, out_csv = run_cases(a, run, CASES, "remesher_at_rest.csv")
    print("| case | window (s) | redistribution (W) | films (W) | stored (W) | walls (W) | non-affine rms (mm/s) "
          "| correlation length (mm) |\n|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['case']} | {r['t_from']:.3f}-{r['t_to']:.3f} | {r['power_post_step']:.3g} | "
              f"{r['power_dissipated']:.3g} | {r['power_stored']:.3g} | {r['power_in']:.3g} | "
              f"{r['nonaffine_speed'] * 1e3:.3f} | {r['correlation_length'] * 1e3:.3f} |")
    print(f"written: {out_csv}")


if __name__ == "__main__":
    main()
