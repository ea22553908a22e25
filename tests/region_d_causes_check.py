#!/usr/bin/python3
"""workflow/scripts/region_d_causes.py on a made-up causes study whose answers are known by
construction: a reference run of two holds (116 and 92.1 1/s) and two runs of its protocol,
  - "floor" (its pipeline's description names the setting as make_pipeline.py writes it): both
    holds, tau<d>/sigma 10 % above the reference's, S 0.05 below, a/b - 1 20 % above, the
    post-step stage taking 0.25 of the walls' power against the reference's 0.125, finished;
  - "stops": the first hold only, no final state, its sweep.log ending on the guard's error at
    t = 2.5 s.
The table must give those differences to the printed digits, the setting from the description,
"yes" for the finished run and the error line and time for the stopped one.
  region_d_causes_check.py WORKDIR"""
import json
import os
import subprocess
import sys

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
COLUMNS = ["wall_shear_rate", "shear_stress", "stress_dimless", "foam_shear_rate", "deformation", "nematic_order",
           "power_in", "power_post_step", "budget_closure", "hold_end_time"]


def write_run(d, rows, description=None, final=False, log=None):
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, "summary.csv"), "w") as f:
        f.write("# dysmal summary pipeline_hash=0\n" + ",".join(COLUMNS) + "\n")
        for r in rows:
            f.write(",".join(repr(float(r[c])) for c in COLUMNS) + "\n")
    if description is not None:
        with open(os.path.join(d, "pipeline.json"), "w") as f:
            json.dump({"description": description}, f)
    if final:
        open(os.path.join(d, "final_state.json"), "w").write("{}")
    if log:
        open(os.path.join(d, "sweep.log"), "w").write(log)


def row(w, tau, s, ab, share, t_end):
    return {"wall_shear_rate": w, "shear_stress": tau * 10, "stress_dimless": tau, "foam_shear_rate": w,
            "deformation": ab, "nematic_order": s, "power_in": 1e-3, "power_post_step": share * 1e-3,
            "budget_closure": 1.05, "hold_end_time": t_end}


def main():
    work = sys.argv[1]
    ref = os.path.join(work, "ref")
    write_run(os.path.join(ref, "run_V"), [row(116, 0.7, 0.82, 0.6, 0.125, 2), row(92.14207523, 0.65, 0.83, 0.55, 0.125, 4)])
    res = os.path.join(work, "causes")
    write_run(os.path.join(res, "run_floor"), [row(116, 0.77, 0.77, 0.72, 0.25, 2), row(92.14207523, 0.715, 0.78, 0.66, 0.25, 4)],
              "Run V ... [study x: sweep from the relaxed state] [sweep_set_for.floor: forces.surface_tension.floor = 0.5]",
              final=True)
    write_run(os.path.join(res, "run_stops"), [row(116, 0.7, 0.82, 0.6, 0.125, 2)], "Run V", log=(
        "progress: rate 2/2 (92.1 1/s) step 2500000  t = 2.5 s  strain 1\n"
        "[2026-12-24 00:00:00.000] [error] blow-up at step 2500001: a node inside bubble 7\n"))
    out = subprocess.run(["/usr/bin/python3", os.path.join(ROOT, "workflow/scripts/region_d_causes.py"),
                          "--results", res, "--reference", f"{ref}:V"], capture_output=True, text=True)
    text = out.stdout
    want = ["| floor | forces.surface_tension.floor = 0.5 | 116 | 0.770 (+10.0 %) | 0.770 (-0.050) | 0.720 (+20.0 %) | "
            "1.000 (+0.000) | +0.250 (+0.125) | 1.050 |",
            "| floor | forces.surface_tension.floor = 0.5 | 92.14 | 0.715 (+10.0 %) |",
            "| floor | forces.surface_tension.floor = 0.5 | 2 | yes |  |",
            "| stops | the run's own | 1 | no | t = 2.5 s: blow-up at step 2500001: a node inside bubble 7 |"]
    failed = [w for w in want if w not in text]
    if out.returncode != 0 or failed:
        print(text, out.stderr)
        for w in failed:
            print("FAIL: missing:", w)
        sys.exit(1)
    print("ok: region_d_causes.py gives the made-up study's differences, setting and stop")


if __name__ == "__main__":
    main()
