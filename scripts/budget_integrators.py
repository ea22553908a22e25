#!/usr/bin/python3
"""Whose is the power budget's residual (docs/model.md, "The budget")? The 60-bubble case of
scripts/model_v21_study.py's dt group (examples/validation/reference.json at 116 1/s for 0.03 s,
version 2.1's tension and redistribution, the last 66 % averaged) run with each integrator at
dt = 1 and 0.5 us, and once without redistribution; then the paper's box, run V's 240-bubble
foam from the top decade's final state (workflow/results/top_decade/run_V, its own pipeline and
settings) at 116 1/s for 0.03 s from rest, with each integrator at 1 us (the start of a hold: the
stored energy's rate is not zero there, and the budget counts it). Per case: the wall stress, the walls' power,
redistribution's kinetic and stored parts, the budget's closure and its residual
R = (closure - 1) x walls' power, and the run's steps per second as it ran (one thread; the
machine's other load is not controlled, so these speeds are a guide, not a benchmark).

Writes docs/figures/budget_integrators.csv and prints a markdown table. About 2 min of one core.
  budget_integrators.py [--shear build/shear] [--out out/budget_integrators]
"""
import argparse
import csv
import json
import os
import re
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
from model_v21_study import case  # noqa: E402

CASES = [("euler", 1e-6, True, 60), ("velocity_verlet", 1e-6, True, 60), ("euler", 5e-7, True, 60),
         ("velocity_verlet", 5e-7, True, 60), ("euler", 1e-6, False, 60),
         ("euler", 1e-6, True, 240), ("velocity_verlet", 1e-6, True, 240)]
RUN_V = os.path.join(ROOT, "workflow", "results", "top_decade", "run_V")


def box240(integrator, dt):
    """Run V's pipeline from its final state, 116 1/s for 0.03 s, the budget's observables only."""
    with open(os.path.join(RUN_V, "pipeline.json")) as f:
        c = json.load(f)
    for k in ("preset", "preset_applied"):  # the integrator is set here, not by the preset
        c.pop(k, None)
    c["scene"]["state"] = os.path.join(RUN_V, "final_state.json.gz")
    c["protocol"] = {"rates": [116.0], "holds": [0.03], "transient": 0.34, "checkpoint_every": 0}
    c["observables"] = [o for o in c["observables"] if o["type"] in ("wall_stress", "health")]
    c["integrator"] = {"type": integrator, "dt": dt} if integrator != "euler" else c["integrator"]
    c["threads"] = 1
    c.pop("output", None)
    return c


def config(integrator, dt, redistribute, bubbles):
    if bubbles == 240:
        return box240(integrator, dt)
    c = case("v21", (116,), hold=0.03, transient=0.34, dt=dt, budget_every=50)
    if integrator != "euler":
        c["integrator"] = {"type": integrator, "dt": dt}
    if not redistribute:
        c["post_step"] = []
    return c


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--shear", default=os.path.join(ROOT, "build", "shear"))
    ap.add_argument("--out", default=os.path.join(ROOT, "out", "budget_integrators"))
    a = ap.parse_args()
    if not os.access(a.shear, os.X_OK):
        sys.exit(f"budget_integrators.py: {a.shear}: no shear program (build first: scripts/build.sh)")
    os.makedirs(a.out, exist_ok=True)
    rows = []
    for integrator, dt, red, bubbles in CASES:
        name = f"{bubbles}_{integrator}_{dt * 1e6:g}us" + ("" if red else "_no_redistribution")
        path = os.path.join(a.out, name + ".json")
        with open(path, "w") as f:
            json.dump(config(integrator, dt, red, bubbles), f, indent=1)
        run = subprocess.run([a.shear, "--config", path, "--out", os.path.join(a.out, name), "--overwrite"],
                             capture_output=True, text=True)
        if run.returncode != 0:
            sys.exit(f"budget_integrators.py: {name}: shear exited {run.returncode}:\n{run.stderr[-2000:]}")
        with open(os.path.join(a.out, name, "summary.csv")) as f:
            r = next(csv.DictReader(line for line in f if not line.startswith("#")))
        speed = re.search(r"performance: \d+ steps in [\d.]+ s: ([\d.e+]+) steps/s", run.stdout + run.stderr)
        walls, closure = float(r["power_in"]), float(r["budget_closure"])
        post, kinetic = float(r["power_post_step"]), float(r["power_post_kinetic"])
        rows.append({"bubbles": bubbles, "integrator": integrator, "dt_us": dt * 1e6, "redistribution": red,
                     "shear_stress": float(r["shear_stress"]), "power_in": walls,
                     "power_post_kinetic": kinetic, "power_post_stored": post - kinetic,
                     "budget_closure": closure, "residual": (closure - 1) * walls,
                     "steps_per_s": float(speed.group(1)) if speed else float("nan")})
    out_csv = os.path.join(ROOT, "docs", "figures", "budget_integrators.csv")
    with open(out_csv, "w", newline="") as f:
        w = csv.DictWriter(f, list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    print("| bubbles | integrator | dt (us) | redistribution | stress (Pa) | walls (W) | redistribution kinetic / stored (W) "
          "| closure | residual (W) | steps/s |\n|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['bubbles']} | {r['integrator']} | {r['dt_us']:g} | {'yes' if r['redistribution'] else 'no'} | "
              f"{r['shear_stress']:.4g} | {r['power_in']:.4g} | {r['power_post_kinetic']:.3g} / "
              f"{r['power_post_stored']:.3g} | {r['budget_closure']:.4f} | {r['residual']:.3g} | "
              f"{r['steps_per_s']:.0f} |")
    print(f"written: {out_csv}")


if __name__ == "__main__":
    main()
