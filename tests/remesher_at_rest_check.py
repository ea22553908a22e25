#!/usr/bin/python3
"""scripts/remesher_at_rest.py's pipelines and windows, without running its cases.

1. Every case's pipeline, made from the committed pipelines and states it names, passes
   `shear --check` (a zero wall rate or a budget interval the post-steps do not divide would be
   refused there), keeps the study's forces, integrator (but for a case's own dt) and
   materials, sets the case's rate and hold, and has redistribution as the case says: the
   pipeline's, none, or its rate times the factor.
2. windows() on a made-up case folder: health and swirl series of 600 rows at 1 ms from t = 10 s
   whose columns are known functions of time. The sixths of 10 -> 10.599 s end between rows
   (at 99.83, 199.67, ... rows), so windows 0-4 hold rows 100k .. 100k + 99 and a column linear
   in t has its value at 10 + 0.1k + 0.0495 s as their mean; the last window may or may not
   hold the last row, so it is checked on the constant columns only.
3. scripts/remesher_resolution.py's pipelines: each case's relaxation passes `shear --check`,
   fills the quarter box with 60 bubbles, keeps the study's forces, materials and post-steps,
   relaxes at 5e-7 s and sets the case's foam keys and no other; its rest holds the walls at
   1e-6 1/s for 0.3 s at 1e-6 s from the relaxed state. node_counts() on a made-up
   bubble_sizes.csv.
  remesher_at_rest_check.py SHEAR WORKDIR"""
import gzip
import json
import os
import shutil
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import remesher_at_rest as rar  # noqa: E402
import remesher_resolution as rres  # noqa: E402
from check_report import finish  # noqa: E402


def write_gz(path, header, rows):
    with gzip.open(path, "wt") as f:
        f.write("# dysmal test pipeline_hash=0\n" + ",".join(header) + "\n")
        for r in rows:
            f.write(",".join(repr(x) for x in r) + "\n")


def shear_check(shear, path, config, what, fails):
    """Writes the pipeline to path and has `shear --check` pass it, or records why not."""
    with open(path, "w") as f:
        json.dump(config, f)
    p = subprocess.run([shear, "--check", "--config", path], capture_output=True, text=True)
    if p.returncode != 0:
        fails.append(f"{what}: shear --check exited {p.returncode}: {p.stderr[-400:]}")


def main():
    shear, work = sys.argv[1], sys.argv[2]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    fails = []
    for name, (pipeline, state), rate, hold, red, dt in rar.CASES:
        c = rar.config(pipeline, state, rate, hold, red, dt)
        with open(pipeline) as f:
            study = json.load(f)
        shear_check(shear, os.path.join(work, name + ".json"), c, name, fails)
        if dt is not None:  # the case's own time step, and nothing else of the integrator changed
            if c["integrator"]["dt"] != dt:
                fails.append(f"{name}: dt {c['integrator']['dt']!r}, the case's {dt!r}")
            study["integrator"]["dt"] = dt
        for key in ("forces", "integrator", "materials"):
            if c[key] != study[key]:
                fails.append(f"{name}: {key} differs from the study's pipeline")
        if c["protocol"]["rates"] != [rate] or c["protocol"]["holds"] != [hold]:
            fails.append(f"{name}: protocol {c['protocol']}")
        if c["scene"]["state"] != state:
            fails.append(f"{name}: starts from {c['scene']['state']}")
        mine = [s for s in c["post_step"] if s["type"] == "redistribute"]
        theirs = [s for s in study["post_step"] if s["type"] == "redistribute"]
        if red == 0:
            ok = not mine
        elif red is None:
            ok = mine == theirs
        else:
            ok = len(mine) == 1 and abs(mine[0]["rate"] - red * theirs[0]["rate"]) < 1e-9 * theirs[0]["rate"]
        if not ok:
            fails.append(f"{name}: redistribution {mine} for {red!r} (the study's {theirs})")
    # windows(): post-step 2e-8 + 1e-7 (t - 10), films constant 3e-7, non-affine speed
    # 4e-4 + 1e-3 (t - 10), correlation length constant 5e-4 m
    case = os.path.join(work, "made_up")
    os.makedirs(case)
    ts = [10.0 + 0.001 * k for k in range(600)]
    write_gz(os.path.join(case, "health.csv.gz"),
             ["step", "time", "power_post_step", "power_dissipated", "power_stored", "power_in"],
             [(k, t, 2e-8 + 1e-7 * (t - 10), 3e-7, -1e-8, 0.0) for k, t in enumerate(ts)])
    write_gz(os.path.join(case, "swirl.csv.gz"),
             ["step", "time", "nonaffine_speed", "nonaffine_vorticity", "correlation_length", "d2min"],
             [(k, t, 4e-4 + 1e-3 * (t - 10), 0.0, 5e-4, 0.0) for k, t in enumerate(ts)])
    rows = rar.windows(case, "made_up", 1e-6, 0.25)
    if len(rows) != rar.WINDOWS:
        fails.append(f"windows: {len(rows)} rows")
    for k, r in enumerate(rows):
        mid = 0.1 * k + 0.0495
        checks = [("t_from", 0.599 / 6 * k), ("t_to", 0.599 / 6 * (k + 1)), ("power_dissipated", 3e-7),
                  ("correlation_length", 5e-4)]
        if k < rar.WINDOWS - 1:
            checks += [("power_post_step", 2e-8 + 1e-7 * mid), ("nonaffine_speed", 4e-4 + 1e-3 * mid)]
        for key, want in checks:
            if abs(r[key] - want) > 1e-9 * max(abs(want), 1e-12) + 1e-18:
                fails.append(f"window {k}: {key} {r[key]!r}, by hand {want!r}")
        if r["redistribution"] != "x0.25":
            fails.append(f"window {k}: redistribution {r['redistribution']!r}")
    # remesher_resolution.py
    for name, pipeline, foam in rres.CASES:
        with open(pipeline) as f:
            study = json.load(f)
        relax = rres.foam_pipeline(pipeline, foam)
        shear_check(shear, os.path.join(work, name + "_relax.json"), relax, f"resolution {name}", fails)
        for key in ("forces", "materials", "post_step"):
            if relax[key] != study[key]:
                fails.append(f"resolution {name}: {key} differs from the study's pipeline")
        want = dict(study["scene"]["foam"], count=60, **foam)
        if relax["scene"]["foam"] != want or relax["scene"]["box"] != dict(study["scene"]["box"], length_x=0.0235,
                                                                           height_y=0.008625):
            fails.append(f"resolution {name}: scene {relax['scene']}")
        if relax["integrator"] != dict(study["integrator"], dt=5e-7):
            fails.append(f"resolution {name}: relaxation's integrator {relax['integrator']}")
        rest = rres.rest_pipeline(relax, "/x/relaxed_state.json")
        if (rest["integrator"]["dt"] != 1e-6 or rest["protocol"]["rates"] != [1e-6] or rest["protocol"]["holds"] != [0.3]
                or rest["scene"] != {"box": relax["scene"]["box"], "state": "/x/relaxed_state.json"}):
            fails.append(f"resolution {name}: rest {rest['integrator']} {rest['protocol']} {rest['scene']}")
    sizes = os.path.join(work, "sizes")
    os.makedirs(sizes)
    with open(os.path.join(sizes, "bubble_sizes.csv"), "w") as f:
        f.write("# dysmal bubble_sizes, pipeline 0\nbubble,nominal_radius,nodes\n")
        for k, n in enumerate([16, 40, 23, 68, 24, 41, 31]):
            f.write(f"{k},0.001,{n}\n")
    counts = rres.node_counts(sizes)
    if counts != {"nodes_min": 16, "nodes_median": 31, "nodes_max": 68, "bubbles_under_24_nodes": 2}:
        fails.append(f"node_counts: {counts}")
    finish(fails, f"remesher_at_rest: {len(rar.CASES)} pipelines pass shear --check as the cases say; "
                  f"{rar.WINDOWS} windows' means as by hand; remesher_resolution: {len(rres.CASES)} cases' "
                  f"pipelines as the cases say, node counts as by hand", work)


if __name__ == "__main__":
    main()
