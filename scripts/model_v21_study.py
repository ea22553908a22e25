#!/usr/bin/python3
"""Model version 2.1 measurements (docs/model.md, "Model version 2.1"): the physics kept at
moderate rates, and the budget and redistribution's share at the top rate, for each tension
form. Each case is a shear run of examples/validation/reference.json (60 bubbles in the seed's
gap, seed parameters) with one change; results go to out/model_v21/<case>/ and one line per
case and rate to docs/figures/model_v21.csv. Resumable: a case whose summary.csv exists is not
run again. Usage: /usr/bin/python3 scripts/model_v21_study.py [group ...] [--jobs 2]
Groups: physics (36.7 and 11.6 1/s, strain 5, seeds 1-3, version 2 against 2.1), physics08 (the
same for floor 0.8), floors (36.7 1/s, seed 1, floors 0.8, 0.5, 0.3), top (116 1/s,
0.06 s, the forms side by side; budget measured every step), dt (the budget's residual at
dt = 1, 0.5 and 0.25 us)."""
import argparse
import csv
import json
import os
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SHEAR = os.path.join(ROOT, "build", "shear")
OUT = os.path.join(ROOT, "out", "model_v21")
V2 = {"law": "stretch", "redistribute": {"type": "redistribute", "rate": 2e4, "max_step": 1e-6, "every": 2}}
V21 = {"law": "bounded_material", "redistribute": {"type": "redistribute", "rate": 1e5, "max_step": 5e-6, "every": 1}}
FORMS = {
    "v2": V2,  # version 2: Eq. 1's stretch law, the redistribution of examples/ before 2.1
    "v21": V21,  # version 2.1's default
    "bounded": {"law": "bounded", "redistribute": V21["redistribute"]},  # spec 4c's candidate 1
    "stretch_fast": {"law": "stretch", "redistribute": V21["redistribute"]},  # faster mesh only
    "floor08": {"law": "bounded_material", "floor": 0.8, "redistribute": V21["redistribute"]},
    "floor05": {"law": "bounded_material", "floor": 0.5, "redistribute": V21["redistribute"]},
    "floor03": {"law": "bounded_material", "floor": 0.3, "redistribute": V21["redistribute"]},
}


def case(form, rates, seed=1, strain=None, hold=None, transient=1 / 3, dt=1e-6, budget_every=50):
    with open(os.path.join(ROOT, "examples", "validation", "reference.json")) as f:
        c = json.load(f)
    f = FORMS[form]
    c["forces"][0] = {"type": "surface_tension", "law": f["law"]}
    if "floor" in f:
        c["forces"][0]["floor"] = f["floor"]
    r = dict(f["redistribute"])
    if dt != 1e-6:
        r["max_step"] = r["max_step"] * dt / 1e-6
    c["post_step"] = [r]
    c["integrator"]["dt"] = dt
    c["scene"]["foam"]["seed"] = seed
    c["threads"] = 1
    every = r["every"]  # the budget's measurement must fall on a step the module runs
    c["budget"] = {"every": -(-budget_every // every) * every}
    p = {"rates": list(rates), "transient": transient, "checkpoint_every": 0}
    if strain:
        p["hold_strain"] = strain
    else:
        p["hold"] = hold
    c["protocol"] = p
    scale = int(round(1e-6 / dt))
    for o in c["observables"]:
        o["every"] = o["every"] * scale
    return c


def cases(groups):
    out = {}
    if "floors" in groups:
        for form in ("floor08", "floor05", "floor03"):
            out[f"floors_{form}"] = case(form, (36.7,), seed=1, strain=5)
    if "physics08" in groups:  # the floor that holds run V, against version 2
        for seed in (1, 2, 3):
            out[f"physics_floor08_seed{seed}"] = case("floor08", (36.7, 11.6), seed=seed, strain=5)
    if "physics" in groups:
        for form in ("v2", "v21"):
            for seed in (1, 2, 3):
                out[f"physics_{form}_seed{seed}"] = case(form, (36.7, 11.6), seed=seed, strain=5)
    if "top" in groups:
        for form in FORMS:
            out[f"top_{form}"] = case(form, (116,), hold=0.06, transient=0.5, budget_every=1)
    if "dt" in groups:
        for dt in (1e-6, 5e-7, 2.5e-7):
            out[f"dt_{dt:g}"] = case("v21", (116,), hold=0.03, transient=0.34, dt=dt, budget_every=1)
    return out


def run(name, config):
    d = os.path.join(OUT, name)
    if os.path.exists(os.path.join(d, "summary.csv")):
        return name, 0
    os.makedirs(OUT, exist_ok=True)
    path = os.path.join(OUT, name + ".json")
    with open(path, "w") as f:
        json.dump(config, f, indent=1)
    with open(os.path.join(OUT, name + ".log"), "w") as log:
        rc = subprocess.run([SHEAR, "--config", path, "--out", d, "--overwrite"], stdout=log,
                            stderr=subprocess.STDOUT).returncode
    print(f"{name}: exit {rc}", file=sys.stderr)
    return name, rc


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("groups", nargs="*", default=["physics", "top", "dt"])
    ap.add_argument("--jobs", type=int, default=2)
    a = ap.parse_args()
    todo = cases(a.groups)
    with ThreadPoolExecutor(a.jobs) as pool:
        codes = dict(pool.map(lambda kv: run(*kv), todo.items()))
    rows = []
    for name in sorted(os.listdir(OUT)) if os.path.isdir(OUT) else []:
        s = os.path.join(OUT, name, "summary.csv")
        if not os.path.isfile(s):
            continue
        with open(s) as f:
            lines = [l for l in f if not l.startswith("#")]
        for r in csv.DictReader(lines):
            rows.append({"case": name, **r})
    if rows:
        keys = ["case"] + [k for k in rows[0] if k != "case"]
        with open(os.path.join(ROOT, "docs", "figures", "model_v21.csv"), "w", newline="") as f:
            w = csv.DictWriter(f, keys, extrasaction="ignore")
            w.writeheader()
            w.writerows(rows)
    failed = [n for n, rc in codes.items() if rc != 0]
    if failed:
        print("failed or stopped: " + ", ".join(failed), file=sys.stderr)


if __name__ == "__main__":
    main()
