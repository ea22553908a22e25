#!/usr/bin/python3
"""workflow/scripts/summarize.py's steadiness columns, on made-up series whose answer is known by
hand. A run of two holds (1 s and 2 s, transient 0.25 of each): in the first hold's window the
stress ramps linearly, the other series are constant; in the second everything is constant.
For 8 equal blocks of a linear ramp the halves' means differ by 4 block steps and the blocks'
standard deviation is sqrt(6) steps, so halves = 4 sqrt(2) / sqrt(6) = 2.309 (> 2: not steady);
a constant gives 0. The drift is (m2 - m1) / mean, computed here from the samples by hand. Then
the series are removed and the summary is written again from the run's derived.json.gz: the same
bytes. A run with neither series nor record gets blank columns, not an error.
  summarize_check.py WORKDIR"""
import csv
import json
import math
import os
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, HERE)
from csv_fixture import write_csv  # noqa: E402
from check_report import finish  # noqa: E402

SIGMA, RADIUS = 0.03, 1e-3


def make_run(d, with_series):
    os.makedirs(d)
    with open(os.path.join(d, "pipeline.json"), "w") as f:
        json.dump({"materials": {"viscosity": 0.001, "surface_tension": SIGMA},
                   "protocol": {"rates": [10, 5], "holds": [1.0, 2.0], "transient": 0.25}}, f)
    with open(os.path.join(d, "final_state.json"), "w") as f:
        json.dump({"bubbles": [{"nominal_radius": RADIUS}] * 3}, f)
    rows = []
    for rate, tau, end in ((10, 2.0, 1.0), (5, 5.0, 3.0)):
        rows.append([rate, tau, tau * 2 * RADIUS / SIGMA, end])
    write_csv(os.path.join(d, "summary.csv"), ["wall_shear_rate", "shear_stress", "stress_dimless", "hold_end_time"],
              rows)
    if not with_series:
        return None
    times = [k * 0.01 for k in range(1, 301)]
    stress = [(1.0 + t) if t <= 1.0 + 1e-9 else 5.0 for t in times]
    write_csv(os.path.join(d, "wall_stress.csv"), ["step", "time", "stress_mean"],
              [[k, t, s] for k, (t, s) in enumerate(zip(times, stress))])
    write_csv(os.path.join(d, "foam_shear_rate.csv"), ["step", "time", "foam_shear_rate"],
              [[k, t, 3.0] for k, t in enumerate(times)])
    write_csv(os.path.join(d, "deformation.csv"), ["step", "time", "nematic_order", "deformation"],
              [[k, t, 0.8, 0.1] for k, t in enumerate(times)])
    # the first hold's window by hand: (0.25, 1.0], 8 blocks of len // 8 samples
    window = [s for t, s in zip(times, stress) if 0.25 < t <= 1.0 + 1e-9]
    n = len(window) // 8
    blocks = [sum(window[k * n:(k + 1) * n]) / n for k in range(8)]
    return (sum(blocks[4:]) - sum(blocks[:4])) / 4 / (sum(blocks) / 8)


def summarize(results, runs, out):
    p = subprocess.run(["/usr/bin/python3", os.path.join(ROOT, "workflow", "scripts", "summarize.py"),
                        "--results", results, "--runs", *runs, "--out", out], capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"summarize.py failed:\n{p.stdout}\n{p.stderr}")
    with open(out) as f:
        return list(csv.DictReader(f)), p.stderr


def main():
    work = os.path.abspath(sys.argv[1])
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    drift = make_run(os.path.join(work, "run_A"), True)
    failures = []
    rows, _ = summarize(work, ["A"], os.path.join(work, "one.csv"))
    first, second = rows
    if not math.isclose(float(first["halves_stress"]), 4 * math.sqrt(2) / math.sqrt(6), rel_tol=1e-3):
        failures.append(f"the ramp's halves {first['halves_stress']}, want 2.309")
    if not math.isclose(float(first["drift_stress"]), drift, rel_tol=1e-3):
        failures.append(f"the ramp's drift {first['drift_stress']}, want {drift:.4g}")
    if first["steady"] != "no" or second["steady"] != "yes":
        failures.append(f"steady {first['steady']} / {second['steady']}, want no / yes")
    for q in ("stress", "foam_rate", "S", "deformation"):
        if float(second[f"halves_{q}"]) != 0 or float(second[f"drift_{q}"]) != 0:
            failures.append(f"a constant {q} gives halves {second[f'halves_{q}']}, drift {second[f'drift_{q}']}")
    with open(os.path.join(work, "one.csv"), "rb") as f:
        before = f.read()
    for name in ("wall_stress.csv", "foam_shear_rate.csv", "deformation.csv"):
        os.remove(os.path.join(work, "run_A", name))
    summarize(work, ["A"], os.path.join(work, "again.csv"))
    with open(os.path.join(work, "again.csv"), "rb") as f:
        if f.read() != before:
            failures.append("without the series, the summary from derived.json.gz differs")
    make_run(os.path.join(work, "run_B"), False)
    rows, err = summarize(work, ["A", "B"], os.path.join(work, "two.csv"))
    if any(rows[i][c] != "" for i in (2, 3) for c in ("halves_stress", "steady")) or "left blank" not in err:
        failures.append("a run with neither series nor record does not get blank columns and a warning")
    finish(failures, "ok: a ramp's halves 2.309 and its drift as by hand, a constant 0, the same summary from the "
                     "record, blanks without either")


if __name__ == "__main__":
    main()
