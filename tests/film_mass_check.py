#!/usr/bin/python3
"""workflow/scripts/film_mass.py on made-up runs whose answers are known by hand.

A sweep folder with IV_half and III_half (mass thickness 5e-6 m, dt 0.7 us; S 0.98 at every hold,
so no end of D is located; III's stress 1.1 times IV's, so "III - IV" is 0.1 / 1.05 = +9.5 %),
IV_model (1e-5 m, 0.7 us), and IV_double with no summary yet. A reference folder with run_IV
(1e-5 m, 1 us) that also holds 20 and 10 1/s, below the sweep's slowest hold (40), which the
comparison must leave out. IV_model and the reference hold 100, 80, 64, 50, 40 1/s with a
stress slope of 0.2 above 64 1/s and 1 below it, and S 0.85 at and above their D's end, 0.95
below: the end is at 64 1/s for IV_model and at 80 1/s for the reference (its slope's fall and
its S rise moved there), with tau<d>/sigma as written at that hold.
  film_mass_check.py WORKDIR"""
import json
import os
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, HERE)
from csv_fixture import write_csv  # noqa: E402
from check_report import finish  # noqa: E402

COLUMNS = ["wall_shear_rate", "foam_shear_rate", "shear_stress", "stress_dimless", "capillary_number",
           "nematic_order"]


def make_run(folder, name, mass, dt, rates, end=None, factor=1.0, summary=True):
    d = os.path.join(folder, f"run_{name}")
    os.makedirs(d)
    with open(os.path.join(d, "pipeline.json"), "w") as f:
        json.dump({"materials": {"mass_thickness": mass}, "integrator": {"type": "euler", "dt": dt}}, f)
    if not summary:
        return
    rows = []
    kink = end or 64.0
    for g in rates:
        tau = factor * 5.0 * (g / kink) ** (0.2 if g >= kink else 1.0)
        s = 0.98 if end is None else (0.85 if g >= end else 0.95)
        rows.append([g, g, tau, tau * 2e-3 / 0.028, 0.01 * g / 64, s])
    write_csv(os.path.join(d, "summary.csv"), COLUMNS, rows)


def main():
    work = sys.argv[1]
    shutil.rmtree(work, ignore_errors=True)
    sweep, ref = os.path.join(work, "film_mass"), os.path.join(work, "top")
    rates = [100.0, 80.0, 64.0, 50.0, 40.0]
    make_run(sweep, "IV_half", 5e-6, 7e-7, rates)
    make_run(sweep, "III_half", 5e-6, 7e-7, rates, factor=1.1)
    make_run(sweep, "IV_model", 1e-5, 7e-7, rates, end=64.0)
    make_run(sweep, "IV_double", 2e-5, 7e-7, rates, summary=False)
    make_run(ref, "IV", 1e-5, 1e-6, rates + [20.0, 10.0], end=80.0)
    figure = os.path.join(work, "fm.png")
    p = subprocess.run(["/usr/bin/python3", os.path.join(ROOT, "workflow", "scripts", "film_mass.py"),
                        "--results", sweep, "--reference", f"{ref}:IV", "--figure", figure],
                       capture_output=True, text=True)
    out, failures = p.stdout, []
    if p.returncode != 0:
        finish([f"film_mass.py exited {p.returncode}: {p.stderr}"], "")
    lines = {ln.split("|")[1].strip(): ln for ln in out.splitlines() if ln.startswith("| ")}
    tau64 = 5.0 * 2e-3 / 0.028  # tau<d>/sigma at the kink
    expect_rows = {
        "film_mass/IV_model": ["| 1e-05 | IV | 0.7 | 5 |", f"64 1/s (tau<d>/sigma {tau64:.3f}; S 0.850 -> 0.950 from 64 to 50"],
        "top/IV": ["| 1e-05 | IV | 1 | 5 |", f"80 1/s (tau<d>/sigma {tau64:.3f}; S 0.850 -> 0.950 from 80 to 64"],
        "film_mass/IV_half": ["| 5e-06 | IV | 0.7 | 5 |", "none: S never rises as the rate falls"],
    }
    for name, parts in expect_rows.items():
        ln = lines.get(name, "")
        for part in parts:
            if part not in ln:
                failures.append(f"section 1, {name}: expected {part!r} in {ln!r}")
    # section 3: the half mass's mean over its two foams and their difference at 100 1/s
    tau100 = 5.0 * (100 / 64.0) ** 0.2
    want = f"{(tau100 * 1.1 + tau100) / 2:.4g}, III - IV +9.5 %"
    row100 = [ln for ln in out.split("### 3.")[1].splitlines() if ln.startswith("| 100 |")]
    if not row100 or want not in row100[0]:
        failures.append(f"section 3 at 100 1/s: expected {want!r} in {row100}")
    if "| 20 |" in out or "| 10 |" in out:
        failures.append("the reference's holds below the sweep's slowest (20 and 10 1/s) were not left out")
    if "No summary yet: film_mass/IV_double." not in out:
        failures.append("the run without a summary is not named")
    if not os.path.getsize(figure) > 0:
        failures.append("no figure written")
    finish(failures, "film_mass.py: known ends of D, the foams' difference, the reference's range and the missing run",
           work, out)


if __name__ == "__main__":
    main()
