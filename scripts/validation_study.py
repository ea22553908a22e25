#!/usr/bin/python3
"""Speed against error (docs/performance.md): runs the validation protocol for the reference and
for each cost lever, then tabulates the relative error of the time-averaged wall stress, foam
shear rate, deformation and nematic order against the reference, with their statistical spread
from independent foam seeds, and the wall time per simulated second; draws the Pareto plot.

Protocol (fixed): examples/validation/reference.json (60 bubbles, seed parameters, gap 17.25 mm),
wall shear rates 116, 36.7 and 11.6 1/s in that order, each held for a strain of 5 (the first
third a transient left out of the averages), foam seeds 1, 2, 3; the reference is semi-implicit
Euler at dt = 0.25 us. A lever's error is mean over seeds of the lever / mean of the reference - 1;
its spread (1 sigma) is sqrt(s_v^2 + s_r^2) / sqrt(n) / mean of the reference with s the
seed-to-seed standard deviations; an error under twice its spread is noise.

Cost: the wall time per simulated second of each variant is timed afterwards on its own
(dysmal-run, one thread, 20,000 steps from the variant's final state at 11.6 1/s), because
the study's runs share the machine two at a time; their own wall times are listed as well.

Usage: validation_study.py [--out DIR (out/validation)] [--jobs 2] [--seeds 1 2 3]
                           [--only NAME ...] [--table-only] [--retime] [--figure PATH]
Runs already finished (summary.csv present) are not run again, so the study resumes."""
import argparse
import csv
import math
import os
import re
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
RATES = [116, 36.7, 11.6]
STRAIN = 5.0
GAP = 0.01725

# name: (--set overrides, short description). k_e changes both contact modules.
VARIANTS = {
    "reference": (["integrator.dt=2.5e-7"], "semi-implicit Euler, dt 0.25 us"),
    "dt 0.5 us": (["integrator.dt=5e-7"], ""),
    "seed (dt 1 us)": ([], "the seed's settings"),
    "dt 1.5 us": (["integrator.dt=1.5e-6"], ""),
    "dt 2 us": (["integrator.dt=2e-6"], ""),
    "Verlet dt 1 us": (['integrator={"type":"velocity_verlet","dt":1e-6}'], ""),
    "Verlet dt 2 us": (['integrator={"type":"velocity_verlet","dt":2e-6}'], ""),
    "20 nodes": (["scene.foam.nodes=20"], "dt 1 us"),
    "30 nodes": (["scene.foam.nodes=30"], "dt 1 us"),
    "60 nodes": (["scene.foam.nodes=60"], "dt 1 us"),
    "k_e 1e4, dt 1 us": (["forces.2.k_e=1e4", "forces.3.k_e=1e4"], ""),
    "k_e 1e4, dt 3 us": (["forces.2.k_e=1e4", "forces.3.k_e=1e4", "integrator.dt=3e-6"], ""),
    "k_e 1e3, dt 8 us": (["forces.2.k_e=1e3", "forces.3.k_e=1e3", "integrator.dt=8e-6"], ""),
    "mass x4, dt 2 us": (["materials.density=4000", "integrator.dt=2e-6"], "rho x 4"),
    # Node mass through materials.mass_thickness (issue 19): x4 halves the films' stability
    # estimate omega = sqrt(2 k_e / (rho d_m d_e)), so dt may double.
    "mass_thickness x4, dt 2 us": (["materials.mass_thickness=4e-5", "integrator.dt=2e-6"], "d_m x 4"),
    "mass_thickness x4, k_e 1e4, dt 4 us": (["materials.mass_thickness=4e-5", "forces.2.k_e=1e4",
                                             "forces.3.k_e=1e4", "integrator.dt=4e-6"], "d_m x 4"),
    "single, dt 1 us": (["forces.2.precision=single"], "pair geometry in float"),
    "single, dt 2 us": (["forces.2.precision=single", "integrator.dt=2e-6"], ""),
    "20 nodes, dt 2 us": (["scene.foam.nodes=20", "integrator.dt=2e-6"], ""),
    "k_e 1e4, dt 2 us": (["forces.2.k_e=1e4", "forces.3.k_e=1e4", "integrator.dt=2e-6"], ""),
    "k_e 3e4, dt 1.5 us": (["forces.2.k_e=3e4", "forces.3.k_e=3e4", "integrator.dt=1.5e-6"], ""),
    # Not a cost lever: the conservative film law (docs/model.md), at a dt it is stable with.
    "gradient law, dt 0.5 us": (["forces.2.elastic_law=gradient", "integrator.dt=5e-7"], "model variant"),
}
QUANTITIES = [("shear_stress", "stress"), ("foam_shear_rate", "foam rate"),
              ("deformation", "deformation"), ("nematic_order", "order")]


def slug(name):
    return re.sub(r"[^a-z0-9]+", "_", name.lower()).strip("_")


def run_one(out, name, seed, shear):
    d = os.path.join(out, slug(name), f"seed{seed}")
    if os.path.exists(os.path.join(d, "summary.csv")):
        return d, "done before"
    if os.path.exists(d):
        return d, "exists without summary.csv (failed or running): left alone"
    sets = [f"scene.foam.seed={seed}", "threads=1"]  # rates, strain, transient: in the file
    sets += VARIANTS[name][0]
    cmd = [shear, "--config", os.path.join(ROOT, "examples/validation/reference.json"), "--out", d]
    for s in sets:
        cmd += ["--set", s]
    os.makedirs(os.path.dirname(d), exist_ok=True)
    t0 = time.time()
    with open(d + ".log", "w") as log:
        rc = subprocess.call(cmd, stdout=log, stderr=subprocess.STDOUT)
    return d, f"rc {rc} after {time.time() - t0:.0f} s"


def read_summary(d):
    path = os.path.join(d, "summary.csv")
    if not os.path.exists(path):
        return None
    with open(path) as f:
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    return {float(r["wall_shear_rate"]): {k: float(v) for k, v in r.items()} for r in rows}


def wall_per_simulated_second(d):
    """From the driver's log: protocol wall time (relaxation excluded) / simulated hold time."""
    try:
        text = open(d + ".log").read()
    except OSError:
        return None
    m = re.findall(r"performance: (\d+) steps in ([0-9.]+) s", text)
    if not m:
        return None
    return float(m[-1][1]) / sum(STRAIN / r for r in RATES)


def time_variant(out, name, run_exe, steps=20000):
    """Clean cost of a variant: dysmal-run alone (one thread, nothing else of the study running)
    from the final state of its first finished seed, at the last rate (11.6 1/s), observables
    as in the study, for `steps` steps. Returns wall seconds per simulated second, or None."""
    import json
    if not os.path.isdir(os.path.join(out, slug(name))):
        return None  # not run (--only)
    for seed_dir in sorted(os.listdir(os.path.join(out, slug(name)))):
        d = os.path.join(out, slug(name), seed_dir)
        if not (os.path.isdir(d) and os.path.exists(os.path.join(d, "final_state.json"))):
            continue
        p = json.load(open(os.path.join(d, "pipeline.json")))
        for k in ("protocol", "foam_relaxation", "preset_applied"):
            p.pop(k, None)
        u = RATES[-1] * p["scene"]["box"]["height_y"]
        p["scene"] = {"box": dict(p["scene"]["box"], wall_velocity=[-u / 2, u / 2]),
                      "state": os.path.abspath(os.path.join(d, "final_state.json"))}
        for o in p["observables"]:
            o.pop("file", None)
        p["run"] = {"steps": steps}
        p["output"] = {"dir": ""}
        p["threads"] = 1
        cfg = os.path.join(out, slug(name), "timing.json")
        json.dump(p, open(cfg, "w"), indent=1)
        r = subprocess.run([run_exe, "--config", cfg], capture_output=True, text=True)
        m = re.findall(r"performance: (\d+) steps in ([0-9.]+) s", r.stdout + r.stderr)
        if r.returncode != 0 or not m:
            return None
        return float(m[-1][1]) / (int(m[-1][0]) * p["integrator"]["dt"])
    return None


def mean_std(xs):
    n = len(xs)
    m = sum(xs) / n
    s = math.sqrt(sum((x - m) ** 2 for x in xs) / (n - 1)) if n > 1 else float("nan")
    return m, s


def tabulate(out, seeds, clean_costs):
    results = {}
    for name in VARIANTS:
        if not os.path.isdir(os.path.join(out, slug(name))):
            continue  # not run (--only)
        runs = [read_summary(os.path.join(out, slug(name), f"seed{s}")) for s in seeds]
        costs = [wall_per_simulated_second(os.path.join(out, slug(name), f"seed{s}")) for s in seeds]
        ok = [r for r in runs if r and all(rate in r for rate in RATES)]
        cost = clean_costs.get(name)
        results[name] = {"runs": ok, "failed": len(seeds) - len(ok),
                         "cost": cost if cost else float("nan"),
                         "cost_in_study": mean_std([c for c in costs if c])[0] if any(costs) else float("nan")}
    ref = results["reference"]["runs"]
    if len(ref) < 2:
        sys.exit("the reference needs at least two finished seeds")
    rows = []
    for name, res in results.items():
        row = {"variant": name, "wall_s_per_sim_s": res["cost"], "wall_s_per_sim_s_in_study": res["cost_in_study"],
               "seeds": len(res["runs"]), "failed": res["failed"]}
        for rate in RATES:
            for key, short in QUANTITIES:
                r_vals = [r[rate][key] for r in ref]
                mr, sr = mean_std(r_vals)
                if len(res["runs"]) >= 2:
                    v_vals = [r[rate][key] for r in res["runs"]]
                    mv, sv = mean_std(v_vals)
                    err = mv / mr - 1
                    spread = math.sqrt((sv ** 2 + sr ** 2) / min(len(v_vals), len(r_vals))) / abs(mr)
                else:
                    err = spread = float("nan")
                row[f"{short} {rate}"] = err
                row[f"{short} {rate} spread"] = spread
                if name == "reference":
                    row[f"{short} {rate}"] = mr
                    row[f"{short} {rate} spread"] = sr / abs(mr)
        rows.append(row)
    return rows


def write_table(rows, path):
    keys = list(rows[0].keys())
    with open(path, "w", newline="") as f:
        f.write("# dysmal validation study: reference row = mean values (SI) and relative seed spread; "
                "other rows = relative error against the reference and its 1-sigma spread\n")
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        for r in rows:
            w.writerow(r)


def markdown(rows):
    ref = rows[0]
    lines = ["| variant | wall s per simulated s | " + " | ".join(f"stress {r}" for r in RATES) +
             " | worst other (quantity, rate) | failed |",
             "|---|---|" + "---|" * len(RATES) + "---|---|"]
    for row in rows:
        if row["variant"] == "reference":
            cells = [f"{row[f'stress {r}']:.3g} Pa (seed spread {100 * row[f'stress {r} spread']:.1f} %)" for r in RATES]
            lines.append(f"| reference | {row['wall_s_per_sim_s']:.0f} | " + " | ".join(cells) + " | | |")
            continue

        def cell(key):
            e, s = row[key], row[key + " spread"]
            if math.isnan(e):
                return "-"
            mark = "" if abs(e) > 2 * s else " (noise)"
            return f"{100 * e:+.1f} +- {100 * s:.1f} %{mark}"
        worst, where = 0.0, ""
        for rate in RATES:
            for _, short in QUANTITIES[1:]:
                e = row[f"{short} {rate}"]
                if not math.isnan(e) and abs(e) > abs(worst):
                    worst, where = e, f"{short} {rate}"
        lines.append(f"| {row['variant']} | {row['wall_s_per_sim_s']:.0f} | " +
                     " | ".join(cell(f"stress {r}") for r in RATES) +
                     f" | {cell(where) if where else '-'} ({where}) | {row['failed']} |")
    _ = ref
    return "\n".join(lines)


def pareto(rows, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7.5, 5))
    failed = [row["variant"] for row in rows[1:] if row["failed"]]
    for row in rows[1:]:
        if VARIANTS[row["variant"]][1] == "model variant":
            continue  # not a cost lever: another model
        errs = [abs(row[f"stress {r}"]) for r in RATES]
        spreads = [row[f"stress {r} spread"] for r in RATES]
        if any(math.isnan(e) for e in errs) or math.isnan(row["wall_s_per_sim_s"]):
            continue
        k = max(range(len(RATES)), key=lambda i: errs[i])
        ax.errorbar(row["wall_s_per_sim_s"], 100 * errs[k], yerr=100 * spreads[k], fmt="o", capsize=3)
        ax.annotate(row["variant"], (row["wall_s_per_sim_s"], 100 * errs[k]), fontsize=7,
                    xytext=(4, 3), textcoords="offset points")
    ax.axvline(rows[0]["wall_s_per_sim_s"], color="gray", ls=":", label="reference cost")
    ax.axhline(2, color="red", ls="--", lw=0.8, label="2 % (the fast preset's bound)")
    if failed:
        ax.text(0.01, 0.01, "failed (did not relax, or stopped by the guard): " + "; ".join(failed),
                transform=ax.transAxes, fontsize=6, va="bottom", wrap=True)
    ax.set_xscale("log")
    ax.set_xlabel("wall seconds per simulated second (1 thread, 60 bubbles)")
    ax.set_ylabel("worst |relative stress error| over the 3 rates (%)")
    ax.set_title("Speed against error (bars: 1 sigma seed spread)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", default=os.path.join(ROOT, "out/validation"))
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
    ap.add_argument("--only", nargs="+", help="run only these variants (names as in the table)")
    ap.add_argument("--table-only", action="store_true", help="do not run, only tabulate")
    ap.add_argument("--figure", default=None, help="Pareto plot path (default OUT/pareto.png)")
    ap.add_argument("--shear", default=os.path.join(ROOT, "build/shear"))
    ap.add_argument("--run", default=os.path.join(ROOT, "build/dysmal-run"))
    ap.add_argument("--retime", action="store_true", help="redo the clean timings")
    ap.add_argument("--no-timing", action="store_true",
                    help="skip the clean timings (other work shares the machine); time later with "
                         "--table-only --retime")
    a = ap.parse_args()
    names = a.only or list(VARIANTS)
    for n in names:
        if n not in VARIANTS:
            sys.exit(f"unknown variant {n!r}; known: {', '.join(VARIANTS)}")
    if not a.table_only:
        if not os.path.exists(a.shear):
            sys.exit(f"{a.shear} not found: build first (scripts/build.sh)")
        jobs = [(n, s) for s in a.seeds for n in names]
        # Most expensive first, so that the two workers finish together.
        jobs.sort(key=lambda j: j[0] != "reference")
        with ThreadPoolExecutor(a.jobs) as pool:
            futures = [pool.submit(run_one, a.out, n, s, a.shear) for n, s in jobs]
            for i, f in enumerate(futures):
                d, status = f.result()
                print(f"[{i + 1}/{len(jobs)}] {os.path.relpath(d, a.out)}: {status}", flush=True)
    # Clean timings, one variant at a time (the study's own wall times share the machine).
    import json
    timing_file = os.path.join(a.out, "timings.json")
    clean = json.load(open(timing_file)) if os.path.exists(timing_file) else {}
    if (not a.table_only and not a.no_timing) or a.retime:
        for n in VARIANTS:
            if n not in clean or a.retime:
                t = time_variant(a.out, n, a.run)
                if t:
                    clean[n] = t
                    print(f"timing {n}: {t:.1f} wall s per simulated s", flush=True)
        json.dump(clean, open(timing_file, "w"), indent=1)
    rows = tabulate(a.out, a.seeds, clean)
    write_table(rows, os.path.join(a.out, "study.csv"))
    print(markdown(rows))
    pareto(rows, a.figure or os.path.join(a.out, "pareto.png"))
    print(f"table: {os.path.join(a.out, 'study.csv')}, figure: {a.figure or os.path.join(a.out, 'pareto.png')}")


if __name__ == "__main__":
    main()
