#!/usr/bin/python3
"""Does the power outline redistribution puts into a resting polydisperse foam fall as its
outlines get more nodes (docs/model.md, "The remesher at rest")? A quarter of the polydisperse
study's box (23.5 x 8.625 mm, 60 bubbles, the same mean size and packing) is filled from the
study's own pipeline (examples/polydisperse/), with the node counts of the case, relaxed at the
study's relaxation step (5e-7 s, `--relax-only`), and then held at rest (the walls at 1e-6 1/s)
for 0.3 s at the sweeps' 1e-6 s with the pipeline's redistribution (1e5 1/s, at most 5 um a
step). The same foam seed gives the same radii in every lognormal case; only the node counts
differ.

Cases:
  lognormal_035                 the study's: nodes 40 at the mean radius, in proportion to R, at least 12;
  lognormal_035_min32           the same, at least 32 nodes (only the smallest bubbles change);
  lognormal_035_all40           40 nodes on every bubble (nodes_by_size off);
  lognormal_035_nodes80         80 nodes at the mean radius, in proportion to R;
  uniform_005                   the seed's foam (+-5 %), 40 nodes.
About 8 min of one core (5 with --jobs 2). Writes docs/figures/remesher_resolution.csv (one row per
case and window: the six windows of remesher_at_rest.py) and prints a markdown table whose
averages leave out the first window (the foam still settles after its relaxation).
  remesher_resolution.py [--shear build/shear] [--out out/remesher_resolution] [--jobs 2] [--overwrite | --reuse]
"""
import json
import os
import statistics
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "python"))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
from dysmal.io import read_rows  # noqa: E402  (pure Python: no build needed)
import remesher_at_rest as rar  # noqa: E402

LOGNORMAL = os.path.join(ROOT, "examples", "polydisperse", "lognormal_035.json")
UNIFORM = os.path.join(ROOT, "examples", "polydisperse", "uniform_005.json")
BOX = {"length_x": 0.0235, "height_y": 0.008625}  # a quarter of the study's 47 x 17.25 mm
COUNT = 60
RELAX_DT = 5e-7  # the polydisperse studies' relax_dt (workflow/config/polydisperse.yaml)
HOLD = 0.3
# name, pipeline, what the case sets in scene.foam (None removes the key)
CASES = [("lognormal_035", LOGNORMAL, {}),
         ("lognormal_035_min32", LOGNORMAL, {"min_nodes": 32}),
         ("lognormal_035_all40", LOGNORMAL, {"nodes_by_size": False}),
         ("lognormal_035_nodes80", LOGNORMAL, {"nodes": 80}),
         ("uniform_005", UNIFORM, {})]


def foam_pipeline(pipeline, foam):
    """The study's pipeline in the quarter box, with the case's foam keys, relaxed at RELAX_DT."""
    with open(pipeline) as f:
        c = json.load(f)
    c["scene"]["box"].update(BOX)
    c["scene"]["foam"]["count"] = COUNT
    for k, v in foam.items():
        if v is None:
            c["scene"]["foam"].pop(k, None)
        else:
            c["scene"]["foam"][k] = v
    c["integrator"]["dt"] = RELAX_DT
    c["threads"] = 1
    c["observables"] = [{"type": "health", "every": 5000}]
    c["output"] = {"compress": True, "precision": 9}
    return c


def rest_pipeline(relax, state):
    """From the relaxed state, the walls at rest for HOLD at the sweeps' 1e-6 s."""
    c = json.loads(json.dumps(relax))
    c["scene"] = {"box": c["scene"]["box"], "state": state}
    c["integrator"]["dt"] = 1e-6
    c["protocol"] = {"rates": [rar.REST], "holds": [HOLD], "transient": 0.25, "checkpoint_every": 0}
    c["observables"] = [{"type": "health", "every": 5000}, {"type": "swirl", "every": 1000, "lag": 20},
                        {"type": "wall_stress", "every": 1000}]
    return c


def node_counts(folder):
    rows = read_rows(os.path.join(folder, "bubble_sizes.csv"))
    n = sorted(int(r["nodes"]) for r in rows)
    return {"nodes_min": n[0], "nodes_median": n[len(n) // 2], "nodes_max": n[-1],
            "bubbles_under_24_nodes": sum(k < 24 for k in n)}


def shear(a, config, out, extra=()):
    path = out + ".json"
    with open(path, "w") as f:
        json.dump(config, f, indent=1)
    cmd = [a.shear, "--config", path, "--out", out, *extra] + (["--overwrite"] if a.overwrite else [])
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"remesher_resolution.py: {out}: shear exited {p.returncode}:\n{p.stderr[-2000:]}")


def run(a, case):
    name, pipeline, foam = case
    relax_dir = os.path.join(a.out, name + "_relax")
    rest_dir = os.path.join(a.out, name + "_rest")
    relax = foam_pipeline(pipeline, foam)
    if not (a.reuse and os.path.isfile(os.path.join(rest_dir, "summary.csv"))):
        shear(a, relax, relax_dir, ["--relax-only"])
        shear(a, rest_pipeline(relax, os.path.abspath(os.path.join(relax_dir, "relaxed_state.json"))), rest_dir)
    counts = node_counts(relax_dir)
    return [dict(r, **counts) for r in rar.windows(rest_dir, name, rar.REST, None)]


def main():
    a = rar.arguments("remesher_resolution.py", __doc__, "remesher_resolution")
    rows, out_csv = rar.run_cases(a, run, CASES, "remesher_resolution.csv")
    print("| case | nodes min / median / max | bubbles under 24 nodes | redistribution (W), windows 2-6: mean "
          "(range) | films (W) | non-affine rms (mm/s) |\n|---|---|---|---|---|---|")
    for name, *_ in CASES:
        rs = [r for r in rows if r["case"] == name][1:]
        red = [r["power_post_step"] for r in rs]
        print(f"| {name} | {rs[0]['nodes_min']} / {rs[0]['nodes_median']} / {rs[0]['nodes_max']} | "
              f"{rs[0]['bubbles_under_24_nodes']} | {statistics.mean(red):.2g} ({min(red):.2g} to {max(red):.2g}) | "
              f"{statistics.mean(r['power_dissipated'] for r in rs):.2g} | "
              f"{statistics.mean(r['nonaffine_speed'] for r in rs) * 1e3:.2f} |")
    print(f"written: {out_csv}")


if __name__ == "__main__":
    main()
