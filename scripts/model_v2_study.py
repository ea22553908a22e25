#!/usr/bin/env python3
"""Model version 2 measurements (docs/model.md, "Model version 2: measured"): power balance of
each elastic law in steady shear, redistribution on and off over seeds, survival at 116 1/s,
the dense foam's largest stable dt. Each case is a shear run of examples/validation/reference.json
(60 bubbles in the seed's gap) with one change; results go to out/model_v2/<case>/ and one line
per case and rate to docs/figures/model_v2.csv. Resumable: a case whose summary.csv exists is
not run again. Usage: /usr/bin/python3 scripts/model_v2_study.py [group ...] [--jobs 2]
Groups: power, redistribution, survival, stability (default: all)."""
import argparse
import copy
import csv
import json
import os
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SHEAR = os.path.join(ROOT, "build", "shear")
OUT = os.path.join(ROOT, "out", "model_v2")
REDISTRIBUTE = [{"type": "redistribute", "rate": 2e4, "max_step": 1e-6, "every": 2}]


def base():
    with open(os.path.join(ROOT, "examples", "validation", "reference.json")) as f:
        c = json.load(f)
    c["materials"]["mass"] = "initial"
    c["observables"] = [o for o in c["observables"] if o["type"] != "layering"]
    c["threads"] = 1
    return c


def case(name, law="film", redistribute=True, rates=(36.7, 11.6, 3.67), strain=4, dt=1e-6, seed=1,
         hold=None, transient=0.25):
    c = base()
    for f in c["forces"]:
        if f["type"] == "segment_contact":
            f["elastic_law"] = law
        if f["type"] == "wall_contact":
            f["elastic_law"] = "film" if law == "film" else "nearest"
    c["integrator"]["dt"] = dt
    c["scene"]["foam"]["seed"] = seed
    c["protocol"] = {"rates": list(rates), "transient": transient, "checkpoint_every": 0.05}
    if hold:
        c["protocol"]["hold"] = hold
    else:
        c["protocol"]["hold_strain"] = strain
    if redistribute:
        c["post_step"] = copy.deepcopy(REDISTRIBUTE)
    c["output"] = {"dir": os.path.join(OUT, name)}
    c["description"] = f"model v2 study case {name}"
    return name, c


def groups():
    g = {}
    g["power"] = [case("power_film_redist"), case("power_eq4", law="eq4", redistribute=False),
                  case("power_film_plain", redistribute=False, rates=(36.7, 11.6)),
                  case("power_gradient", law="gradient", redistribute=False, dt=5e-7, rates=(36.7, 11.6))]
    g["redistribution"] = [case(f"seed{s}_{'on' if r else 'off'}", redistribute=r, rates=(36.7, 11.6), strain=5, seed=s)
                           for s in (1, 2, 3) for r in (True, False)]
    g["survival"] = [case("survive116_film_redist", rates=(116,), hold=0.3),
                     case("survive116_film_plain", redistribute=False, rates=(116,), hold=0.3),
                     case("survive116_eq4", law="eq4", redistribute=False, rates=(116,), hold=0.3),
                     case("survive116_eq4_redist", law="eq4", rates=(116,), hold=0.3)]
    g["stability"] = [case(f"stable_dt{dt}", rates=(11.6,), hold=0.02, dt=dt * 1e-6) for dt in (1.2, 1.4, 1.6, 1.8)]
    return g


def run(item):
    name, c = item
    d = c["output"]["dir"]
    if os.path.exists(os.path.join(d, "summary.csv")) or os.path.exists(os.path.join(d, "failed.txt")):
        return name, "cached"
    os.makedirs(OUT, exist_ok=True)
    cfg = os.path.join(OUT, name + ".json")
    with open(cfg, "w") as f:
        json.dump(c, f, indent=1)
    t0 = time.time()
    p = subprocess.run([SHEAR, "--config", cfg, "--out", d, "--overwrite"], capture_output=True, text=True)
    wall = time.time() - t0
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, "run.log"), "w") as f:
        f.write(p.stderr + p.stdout)
    with open(os.path.join(d, "wall_seconds.txt"), "w") as f:
        f.write(f"{wall:.1f}\n")
    if p.returncode != 0:
        last = [l for l in (p.stderr + p.stdout).splitlines() if "error" in l.lower()]
        with open(os.path.join(d, "failed.txt"), "w") as f:
            f.write((last[-1] if last else f"exit {p.returncode}") + "\n")
    return name, f"exit {p.returncode} after {wall:.0f} s"


def collect(items):
    rows = []
    for name, c in items:
        d = c["output"]["dir"]
        status = "ok"
        fail = os.path.join(d, "failed.txt")
        if os.path.exists(fail):
            status = open(fail).read().strip()
        summary = os.path.join(d, "summary.csv")
        if os.path.exists(summary):
            lines = [l for l in open(summary) if not l.startswith("#")]
            for r in csv.DictReader(lines):
                r = {"case": name, "status": "ok" if status == "ok" else "stopped later", **r}
                rows.append(r)
        if status != "ok" or not os.path.exists(summary):
            rows.append({"case": name, "status": status})
    keys = []
    for r in rows:
        for k in r:
            if k not in keys:
                keys.append(k)
    path = os.path.join(ROOT, "docs", "figures", "model_v2.csv")
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        w.writerows(rows)
    print("wrote", path)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("groups", nargs="*")
    ap.add_argument("--jobs", type=int, default=2)
    a = ap.parse_args()
    g = groups()
    chosen = a.groups or list(g)
    items = [it for k in chosen for it in g[k]]
    if not os.path.exists(SHEAR):
        sys.exit("build/shear is missing: run scripts/build.sh first")
    with ThreadPoolExecutor(a.jobs) as ex:
        for name, status in ex.map(run, items):
            print(f"{name}: {status}", flush=True)
    collect([it for k in g for it in g[k]])


if __name__ == "__main__":
    main()
