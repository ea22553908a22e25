#!/usr/bin/python3
"""workflow/scripts/slow_flow.py on a made-up study summary whose answer is known: two runs whose
stress is 0.3 + 0.5 gamma^0.6 Pa at the foam's rate (half the wall rate, as in a foam that slips),
ten wall rates from 9.2 to 1.16 1/s, 0.5 % noise on one run, S stepping down by 0.2 between 4.6
and 3.7 1/s, one plug at rest (foam rate 0) and one unsteady hold. Checked: the fitted tau_y and
n of the clean run are the truth to 1e-4, the noisy run's intervals hold the truth, the plug is
left out and named, the unsteady hold named, and the S step found where it was put.
  slow_flow_check.py WORKDIR"""
import csv
import os
import random
import subprocess
import sys
from check_report import finish

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def main():
    work = sys.argv[1]
    os.makedirs(work, exist_ok=True)
    rates = [9.214207522801665, 7.319105195970242, 5.813771910076358, 4.618043178420567, 3.6682420857953204,
             2.913788260551113, 2.3145042853639004, 1.8384761032548915, 1.4603534776812341, 1.16]
    rng = random.Random(5)
    rows = []
    for run, noise in (("A", 0.0), ("B", 0.005)):
        for w in rates:
            g = w / 2
            tau = (0.3 + 0.5 * g ** 0.6) * (1 + noise * rng.gauss(0, 1))
            s = 0.9 if w > 4 else 0.7
            rows.append({"run": run, "wall_shear_rate": repr(w), "foam_shear_rate": repr(g), "shear_stress": repr(tau),
                         "capillary_number": repr(1e-3 * g), "stress_dimless": repr(0.1 * tau), "nematic_order": repr(s),
                         "steady": "yes"})
    rows.append({"run": "A", "wall_shear_rate": "1.0", "foam_shear_rate": "0", "shear_stress": "0.31",
                 "capillary_number": "0", "stress_dimless": "0.031", "nematic_order": "0.7", "steady": "yes"})
    rows[3]["steady"] = "no"
    path = os.path.join(work, "summary.csv")
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    p = subprocess.run(["/usr/bin/python3", os.path.join(ROOT, "workflow", "scripts", "slow_flow.py"), "--summary", path,
                        "--upper", "9.3", "--draws", "200"], capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"slow_flow.py failed: {p.stderr}")
    out = p.stdout
    failures = []
    line = next((x for x in out.splitlines() if x.startswith("| A | 9.214 |")), "")
    cells = [c.strip() for c in line.split("|")]
    if not line or abs(float(cells[4].split()[0]) - 0.3) > 1e-4 or abs(float(cells[6].split()[0]) - 0.6) > 1e-4:
        failures.append(f"run A's fit is not tau_y 0.3, n 0.6: {line}")
    if "| 1.0 |" not in line and "1.0" not in cells[8]:
        failures.append(f"run A's plug at rest is not named: {line}")
    if "4.618" not in cells[9]:
        failures.append(f"run A's unsteady hold is not named: {line}")
    line = next((x for x in out.splitlines() if x.startswith("| B | 9.214 |")), "")
    cells = [c.strip() for c in line.split("|")]
    for k, truth in ((4, 0.3), (6, 0.6)):
        lo, hi = (float(v) for v in cells[k].split("[")[1].rstrip("]").split(","))
        if not lo <= truth <= hi:
            failures.append(f"run B's interval {cells[k]} does not hold {truth}")
    if "| A | 4.618 -> 3.668 | 0.900 -> 0.700 | -0.200 |" not in out:
        failures.append("the S step of run A is not found between 4.618 and 3.668 1/s")
    finish(failures, "ok: tau_y and n as made, the intervals hold them, plugs and unsteady holds named, the S step located", show_on_failure=out)


if __name__ == "__main__":
    main()
