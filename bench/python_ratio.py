#!/usr/bin/python3
"""The speed of a run started from Python against the program's (docs/python.md): alternating
whole-process runs, A then B, ROUNDS times, of the same shear pipeline at the same thread count:

  A  build/shear --config P --out DIR --threads T
  B  /usr/bin/python3 -c "import dysmal.shear; dysmal.shear.run(P, out=DIR, threads=T)"

P is the top-decade study's run IV pipeline from its kept relaxed state, one hold of STEPS steps
at 116 1/s (the study's pipeline, 240 bubbles, 9600 nodes). Prints each round's node-steps/s from
the engine's own performance line (the same line in both) and each process's wall time, then the
medians and the per-round ratios B/A. Time it on a quiet machine: nothing else running.

  PYTHONPATH=build/python /usr/bin/python3 bench/python_ratio.py [--rounds 5] [--steps 5000] [--threads 1]
"""
import argparse
import json
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
STUDY = os.path.join(ROOT, "workflow", "results", "top_decade")


def pipeline(work, steps):
    with open(os.path.join(STUDY, "run_IV", "pipeline.json")) as f:
        p = json.load(f)
    p["scene"]["state"] = os.path.abspath(os.path.join(STUDY, "relax_IV", "relaxed_state.json"))
    dt = p["integrator"]["dt"]
    p["protocol"] = {"rates": [116.0], "holds": [steps * dt], "transient": 0.25, "checkpoint_every": 0}
    p["observables"] = [o for o in p["observables"] if o["type"] in ("wall_stress", "deformation")]
    p.pop("output", None)
    path = os.path.join(work, "pipeline.json")
    with open(path, "w") as f:
        json.dump(p, f)
    return path


def timed(cmd, env=None):
    t0 = time.perf_counter()
    p = subprocess.run(cmd, capture_output=True, text=True, env=env)
    wall = time.perf_counter() - t0
    if p.returncode != 0:
        sys.exit(f"python_ratio.py: error: {' '.join(cmd)} exited {p.returncode}: {p.stderr[-400:]}")
    m = re.search(r"performance: .*?([0-9.e+]+) node-steps/s", p.stdout + p.stderr)
    return float(m.group(1)) if m else float("nan"), wall


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--steps", type=int, default=5000)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--shear", default=os.path.join(ROOT, "build", "shear"))
    a = ap.parse_args()
    env = dict(os.environ)
    env["PYTHONPATH"] = os.path.join(ROOT, "build", "python") + os.pathsep + env.get("PYTHONPATH", "")
    work = tempfile.mkdtemp(prefix="python_ratio_")
    try:
        p = pipeline(work, a.steps)
        rows = []
        for r in range(a.rounds):
            out_a, out_b = os.path.join(work, f"a{r}"), os.path.join(work, f"b{r}")
            na, wa = timed([a.shear, "--config", p, "--out", out_a, "--threads", str(a.threads)])
            nb, wb = timed(["/usr/bin/python3", "-c", f"import dysmal.shear; dysmal.shear.run({p!r}, out={out_b!r}, "
                            f"threads={a.threads})"], env)
            rows.append((na, wa, nb, wb))
            print(f"round {r + 1}: program {na:.4g} node-steps/s, {wa:.2f} s wall | python {nb:.4g} node-steps/s, "
                  f"{wb:.2f} s wall | ratio python/program {nb / na:.3f} (speed), {wb / wa:.3f} (wall)", flush=True)
            shutil.rmtree(out_a), shutil.rmtree(out_b)
        speed = [nb / na for na, _, nb, _ in rows]
        wall = [wb / wa for _, wa, _, wb in rows]
        print(f"{a.rounds} rounds, {a.steps} steps at 116 1/s, 9600 nodes, {a.threads} thread(s): "
              f"program median {statistics.median(r[0] for r in rows):.4g} node-steps/s, python median "
              f"{statistics.median(r[2] for r in rows):.4g}; python/program speed {statistics.median(speed):.3f} "
              f"[{min(speed):.3f}, {max(speed):.3f}], whole-process wall {statistics.median(wall):.3f} "
              f"[{min(wall):.3f}, {max(wall):.3f}]")
    finally:
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
