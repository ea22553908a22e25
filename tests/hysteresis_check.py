#!/usr/bin/python3
"""workflow/scripts/hysteresis.py on made-up runs whose loop is known by construction. At the
rates 14.6-116 1/s (10 per decade) the ordered flow has stress 0.5 gamma^0.45 Pa and S 0.95;
in region D the stress stays at the last ordered hold's and S is 0.84.
  - The reference is swept down and leaves D between 92.1 and 73.2 1/s: its edge is at 92.1.
  - The run goes up, ordered to 73.2 and in D at 92.1 and 116, then down, in D to 73.2 and
    ordered from 58.1. The locator's points are 73.2 up and 58.1 down. As pairs of holds, D begins
    on the way up between 73.2 and 92.1 and ends on the way down between 73.2 and 58.1: 73.2 holds
    both branches, and the loop spans at least that rate and at most 92.1 / 58.1 = 1.58.
  - A wider loop, in D down to 58.1 on the way down: both branches at 73.2 and 58.1, at least a
    factor 1.26 and at most 92.1 / 46.2 = 2.
  - An unfinished run with its first five holds up has no down branch yet and says so.
  hysteresis_check.py WORKDIR"""
import os
import subprocess
import sys

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
RATES = [14.60353477681234, 18.384761032548916, 23.145042853639005, 29.13788260551113, 36.682420857953204,
         46.18043178420567, 58.13771910076358, 73.19105195970242, 92.14207522801665, 116.0]
COLUMNS = ["wall_shear_rate", "shear_stress", "stress_dimless", "foam_shear_rate", "capillary_number",
           "nematic_order", "hold_end_time"]


def hold(w, in_d, flat_from):
    tau = 0.5 * (flat_from if in_d else w) ** 0.45
    return {"wall_shear_rate": w, "shear_stress": tau, "stress_dimless": tau / 14, "foam_shear_rate": 0.95 * w,
            "capillary_number": w * 2e-4, "nematic_order": 0.84 if in_d else 0.95, "hold_end_time": 0}


def write(d, rows):
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, "summary.csv"), "w") as f:
        f.write("# dysmal summary pipeline_hash=0\n" + ",".join(COLUMNS) + "\n")
        for k, r in enumerate(rows):
            r["hold_end_time"] = 2.0 * (k + 1)
            f.write(",".join(repr(float(r[c])) for c in COLUMNS) + "\n")


def run(work, run_name):
    return subprocess.run([sys.executable, os.path.join(ROOT, "workflow", "scripts", "hysteresis.py"),
                           "--run", f"{work}:{run_name}", "--reference", f"{work}:REF"],
                          capture_output=True, text=True)


def main():
    work = sys.argv[1]
    down = list(reversed(RATES))
    write(os.path.join(work, "run_REF"), [hold(w, w > 92.0 + 1, RATES[8]) for w in down])  # D at 116 only
    up_rows = [hold(w, w > 74, RATES[7]) for w in RATES]                    # D at 92.1 and 116
    down_rows = [hold(w, w > 59, RATES[6]) for w in down[1:]]               # D to 73.2
    write(os.path.join(work, "run_LOOP"), up_rows + down_rows)
    write(os.path.join(work, "run_HALF"), up_rows[:5])
    write(os.path.join(work, "run_WIDE"), up_rows + [hold(w, w > 50, RATES[5]) for w in down[1:]])  # D down to 58.1
    failures = []
    p = run(work, "LOOP")
    out = p.stdout
    for want in ("| up (D begins) | 73.19 |", "| down (D ends) | 58.14 |", "| reference (D ends) | 92.14 |",
                 "on the way up D begins between 73.19 and 92.14 1/s; on the way down it ends between 73.19 and "
                 "58.14 1/s. Both branches hold at 1 rate (73.19 1/s: ordered up",
                 "spans at least that rate and at most a factor 1.58 (92.14 over 58.14 1/s)",
                 "10 holds on the way up, 9 on the way down"):
        if want not in out:
            failures.append(f"the loop's report lacks {want!r}")
    wide = run(work, "WIDE").stdout
    for want in ("Both branches hold at 2 rates (73.19 1/s", "; 58.14 1/s: ordered up",
                 "spans at least a factor 1.26 in rate (those rates) and at most a factor 2 (92.14 over 46.18 1/s)"):
        if want not in wide:
            failures.append(f"the wide loop's report lacks {want!r}")
            out += "\n--- wide:\n" + wide
    p2 = run(work, "HALF")
    if p2.returncode != 0 or "none on the way down yet" not in p2.stdout or "the run has not turned" not in p2.stdout:
        failures.append("an unfinished run's report does not say it has not turned")
    if p.returncode != 0:
        failures.append(f"hysteresis.py exited {p.returncode}: {p.stderr[-300:]}")
    if failures:
        print("\n".join(failures) + "\n--- report:\n" + out, file=sys.stderr)
        return 1
    print("hysteresis_check: the made-up loop's edges (73.2 up, 58.1 down, 92.1 reference) and an unfinished run")
    return 0


if __name__ == "__main__":
    sys.exit(main())
