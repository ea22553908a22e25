#!/usr/bin/python3
"""scripts/polydisperse_figures.py on a made-up results folder whose answers are known by hand:
a foam of radii 1, 1, 2 and 2 mm (polydispersity std/mean = 0.5 / 1.5 = 0.333) and a layering
histogram of bin fractions 0, 0.5, 0 and 0.5 (contrast std/mean = 0.25 / 0.25 = 1.00) at one
rate and 0.25 in every bin at the other (contrast 0.00); a second seed's run is found by its
"_s2" name. The halves check of the swirl measures: holds ending at 1 and 3 s with a transient of
a quarter (windows 0.25-1 s and 1.5-3 s), every measure constant (ratio 0) but the vorticity,
which ramps linearly in the first window; for 8 blocks of a linear series the halves differ by 4
block steps against s / sqrt(2) = stdev(0..7) / sqrt(2) = 1.732 steps, a ratio of 2.31 > 2: the
first hold "longer 0.0/2.3/0.0/0.0", the second "ok 0.0/0.0/0.0/0.0"; a run without swirl.csv "-".
The first hold's drift: its window holds samples k = 25..100 (9 per block, k = 25..96 used), so
the halves' means are 0.425 and 0.785 against a mean of 0.605, "vorticity +60 %" (59.5 %). The
two seeds' table: two rows (both rates), the seeds equal, so the stress is "2 +- 0" and "1 +- 0".
A second --results folder (a scan's) with a run_lognormal_010 adds its two rows; a third that
continues that foam at 1.16 1/s adds its hold, and one that repeats 2.5 1/s is refused. A sweep
from a saved state at t = 10 s has its first hold's window start a quarter into that hold, not a
quarter of the way from t = 0: a transient that the window must leave out is left out.
How often a stationary series fails the halves check by chance (the script's docstring): for 8
independent normal blocks, the ratio exceeds 2 where Student's t with 6 degrees of freedom exceeds
sqrt(8), P = 1 - sin(a) (1 + cos^2(a) / 2 + 3 cos^4(a) / 8) with tan(a) = sqrt(8 / 6): 0.0300.
20000 seeded draws through the script's own halves() give it within 4 binomial standard errors
(0.0048).
  polydisperse_figures_check.py WORKDIR"""
import math
import os
import random
import re
import shutil
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from csv_fixture import write_csv  # noqa: E402
from check_report import finish  # noqa: E402


def chance_rate(failures):
    sys.path.insert(0, os.path.join(ROOT, "scripts"))
    from polydisperse_figures import halves
    a = math.atan(math.sqrt(8 / 6))
    want = 1 - math.sin(a) * (1 + math.cos(a) ** 2 / 2 + 3 * math.cos(a) ** 4 / 8)
    rng = random.Random(22)
    n = 20000
    got = sum(halves([rng.gauss(0, 1) for _ in range(8)]) > 2 for _ in range(n)) / n
    err = math.sqrt(want * (1 - want) / n)
    if abs(got - want) > 4 * err:
        failures.append(f"chance failure rate {got:.4f}, want {want:.4f} +- {4 * err:.4f}")
    return got, want


def main():
    work = sys.argv[1]
    shutil.rmtree(work, ignore_errors=True)
    for run in ("lognormal_020", "lognormal_020_s2"):
        d = os.path.join(work, f"run_{run}")
        os.makedirs(d)
        write_csv(os.path.join(d, "bubble_sizes.csv"), ["bubble", "nominal_radius", "nodes"],
                  [(0, 1e-3, 40), (1, 1e-3, 40), (2, 2e-3, 80), (3, 2e-3, 80)])
        write_csv(os.path.join(d, "layering.csv"), ["wall_shear_rate", "y", "fraction"],
                  [(11.6, y, f) for y, f in zip((1, 2, 3, 4), (0, 0.5, 0, 0.5))] +
                  [(2.5, y, 0.25) for y in (1, 2, 3, 4)])
        write_csv(os.path.join(d, "summary.csv"),
                  ["wall_shear_rate", "shear_stress", "nonaffine_speed", "swirl_length", "d2min", "hold_end_time"],
                  [(11.6, 2.0, 0.01, 1.5, 0.02, 1.0), (2.5, 1.0, 0.005, 2.5, 0.01, 3.0)])
        if run.endswith("_s2"):
            continue
        open(os.path.join(d, "pipeline.json"), "w").write('{"protocol": {"transient": 0.25}}')
        write_csv(os.path.join(d, "swirl.csv"),
                  ["step", "time", "nonaffine_speed", "nonaffine_vorticity", "correlation_length", "d2min"],
                  [(k, k / 100, 0.01, (k / 100 if k <= 100 else 7.0), 0.002, 0.03) for k in range(301)])
    out = subprocess.run(["/usr/bin/python3", os.path.join(ROOT, "scripts/polydisperse_figures.py"),
                          "--results", work, "--out", os.path.join(work, "fig")], capture_output=True, text=True)
    failures = []
    chance, chance_want = chance_rate(failures)
    if out.returncode != 0:
        failures.append(f"rc {out.returncode}: {out.stderr}")
    lines = out.stdout.splitlines()
    header = next((line for line in lines if line.startswith("| run |")), "")
    names = [c.strip() for c in header.strip("|").split("|")]
    first = lines[:next((i for i, line in enumerate(lines) if line.startswith("Two seeds")), len(lines))]
    rows = [[c.strip() for c in line.strip("|").split("|")] for line in first if re.match(r"\| lognormal_020", line)]
    if len(rows) != 4:
        failures.append(f"{len(rows)} rows, want 4 (two runs, two rates):\n{out.stdout}")
    for r in rows:
        row = dict(zip(names, r))
        if row.get("polydispersity") != "0.333":
            failures.append(f"{row.get('run')}: polydispersity {row.get('polydispersity')}, want 0.333")
        want = "1.00" if row.get("wall rate (1/s)") == "11.6" else "0.00"
        if row.get("layering contrast") != want:
            failures.append(f"{row.get('run')} at {row.get('wall rate (1/s)')}: contrast "
                            f"{row.get('layering contrast')}, want {want}")
        want = ("-" if row.get("run", "").endswith("_s2") else
                "longer 0.0/2.3/0.0/0.0" if row.get("wall rate (1/s)") == "11.6" else "ok 0.0/0.0/0.0/0.0")
        got = row.get("halves (speed/vorticity/length/D2min)")
        if got != want:
            failures.append(f"{row.get('run')} at {row.get('wall rate (1/s)')}: halves {got}, want {want}")
        want = ("-" if row.get("run", "").endswith("_s2") else
                "vorticity +60 %" if row.get("wall rate (1/s)") == "11.6" else "speed +0 %")
        if row.get("drift") != want:
            failures.append(f"{row.get('run')} at {row.get('wall rate (1/s)')}: drift {row.get('drift')}, want {want}")
    seeds = [line for line in lines if re.match(r"\| lognormal_020 \| 0.333 \| (11.6 \| 2|2.5 \| 1) \+- 0 \|", line)]
    if len(seeds) != 2:
        failures.append(f"two seeds' table: {len(seeds)} rows of stress 2 +- 0 and 1 +- 0, want 2:\n{out.stdout}")
    # --merge-bins: bins 0.1, 0.2, 0.3, 0.4 summed in pairs are 0.3 and 0.7, contrast 0.2 / 0.5 = 0.4;
    # the made-up runs' 0, 0.5, 0, 0.5 in pairs are 0.5 and 0.5, contrast 0; 4 bins in threes: refused.
    from polydisperse_figures import contrast_by_rate
    mdir = os.path.join(work, "merge")
    os.makedirs(mdir)
    write_csv(os.path.join(mdir, "layering.csv"), ["wall_shear_rate", "y", "fraction"],
              [(5.0, y, fr) for y, fr in zip((1, 2, 3, 4), (0.1, 0.2, 0.3, 0.4))])
    got = contrast_by_rate(mdir, merge=2)[5.0]
    if abs(got - 0.4) > 1e-12:
        failures.append(f"merge 2: contrast {got}, want 0.4")
    got = contrast_by_rate(os.path.join(work, "run_lognormal_020"), merge=2)[11.6]
    if abs(got) > 1e-12:
        failures.append(f"merge 2 of 0, 0.5, 0, 0.5: contrast {got}, want 0")
    try:
        contrast_by_rate(mdir, merge=3)
        failures.append("merge 3 of 4 bins: not refused")
    except ValueError:
        pass
    # The profile figure's scaling: a row moving with the top wall (vx = rate H / 2 at y = H) is at
    # (1, 1), one at the middle at rest (0.5, 0); the bulk fraction is foam_shear_rate / rate.
    from polydisperse_figures import profile
    pdir = os.path.join(work, "profile")
    os.makedirs(pdir)
    open(os.path.join(pdir, "pipeline.json"), "w").write('{"scene": {"box": {"height_y": 0.01}}}')
    write_csv(os.path.join(pdir, "velocity_profile.csv"), ["wall_shear_rate", "y", "vx_mean", "samples"],
              [(11.6, 0.01, 11.6 * 0.005, 3), (11.6, 0.005, 0.0, 3), (11.6, 0.0025, "nan", 0)])
    got = profile(pdir)
    if list(got) != [11.6] or [tuple(round(v, 12) for v in p) for p in got[11.6]] != [(1.0, 1.0), (0.5, 0.0)]:
        failures.append(f"profile: {got}, want {{11.6: [(1, 1), (0.5, 0)]}} (the nan row left out)")
    # The contrast's excess: uniform 2.0, lognormal_035 0.5 (span 1.5); lognormal 0.1 at 1.25 is
    # (1.25 - 0.5) / 1.5 = 0.5 exactly; lognormal 0.05 at 1.7 -> 0.8, lognormal 0.15
    # at 0.8 -> 0.2, the bidisperse foam (0.12) at 0.65 -> 0.1 is listed but not on the line; the
    # line falls through 0.5 between 0.10 (0.5, not below) and 0.15 (0.2): at 0.10 exactly. A second
    # seed is left out; a rate that a reference lacks gives no row.
    from polydisperse_figures import excess_table

    def foam(p, contrasts):
        return {"polydispersity": p, "rows": [{"wall_shear_rate": str(r), "layering_contrast": c}
                                              for r, c in contrasts.items()]}
    table = excess_table({"uniform_005": foam(0.03, {10: 2.0, 5: 2.0}), "lognormal_035": foam(0.33, {10: 0.5}),
                          "lognormal_005": foam(0.05, {10: 1.7}), "lognormal_010": foam(0.10, {10: 1.25}),
                          "lognormal_015": foam(0.15, {10: 0.8}), "bidisperse_14": foam(0.12, {10: 0.65}),
                          "lognormal_010_s2": foam(0.11, {10: 0.5})})
    want = [(10.0, [("uniform_005", 0.03, 1.0), ("lognormal_005", 0.05, 0.8), ("lognormal_010", 0.10, 0.5),
                    ("bidisperse_14", 0.12, 0.1), ("lognormal_015", 0.15, 0.2), ("lognormal_035", 0.33, 0.0)],
             (0.10, 0.10, 0.15))]
    def close(a, b):
        if isinstance(a, (tuple, list)):
            return isinstance(b, (tuple, list)) and len(a) == len(b) and all(close(x, y) for x, y in zip(a, b))
        return a == b if isinstance(a, str) else abs(a - b) < 1e-12
    if not close(table, want):
        failures.append(f"excess_table: {table}, want {want}")
    for fig in ("polydisperse.png", "polydisperse_flow.png", "polydisperse_profiles.png"):
        if not os.path.exists(os.path.join(work, "fig", fig)):
            failures.append(f"no {fig}")
    # A second results folder (a scan's) adds its own foams: its run_lognormal_010 is found.
    scan = os.path.join(work, "scan")
    os.makedirs(scan)
    shutil.copytree(os.path.join(work, "run_lognormal_020"), os.path.join(scan, "run_lognormal_010"))
    both = subprocess.run(["/usr/bin/python3", os.path.join(ROOT, "scripts/polydisperse_figures.py"),
                           "--results", work, "--results", scan, "--out", os.path.join(work, "fig2")],
                          capture_output=True, text=True)
    added = [line for line in both.stdout.splitlines() if line.startswith("| lognormal_010 | 0.333 | 2 |")]
    if both.returncode != 0 or len(added) != 2:
        failures.append(f"with a second --results: rc {both.returncode}, {len(added)} lognormal_010 rows, want 2:\n"
                        f"{both.stdout}{both.stderr}")
    # A third folder continues the scan's foam at another rate (no bubble_sizes.csv of its own, as a
    # continuation from a saved state): its hold is added to the foam's two, with the foam's
    # polydispersity; a folder that repeats one of the foam's rates is refused, naming the rate.
    cont = os.path.join(work, "cont")
    os.makedirs(os.path.join(cont, "run_lognormal_010"))
    write_csv(os.path.join(cont, "run_lognormal_010", "summary.csv"), ["wall_shear_rate", "shear_stress"],
              [(1.16, 0.5)])
    three = subprocess.run(["/usr/bin/python3", os.path.join(ROOT, "scripts/polydisperse_figures.py"),
                            "--results", work, "--results", scan, "--results", cont,
                            "--out", os.path.join(work, "fig3")], capture_output=True, text=True)
    added = [line for line in three.stdout.splitlines() if line.startswith("| lognormal_010 | 0.333 | 3 |")]
    if three.returncode != 0 or len(added) != 3 or not any("| 1.16 | 0.5 |" in line for line in added):
        failures.append(f"with a continuation: rc {three.returncode}, {len(added)} lognormal_010 rows of 3 holds, "
                        f"want 3 with the 1.16 1/s one at 0.5 Pa:\n{three.stdout}{three.stderr}")
    write_csv(os.path.join(cont, "run_lognormal_010", "summary.csv"), ["wall_shear_rate", "shear_stress"],
              [(2.5, 0.5)])
    twice = subprocess.run(["/usr/bin/python3", os.path.join(ROOT, "scripts/polydisperse_figures.py"),
                            "--results", work, "--results", scan, "--results", cont,
                            "--out", os.path.join(work, "fig4")], capture_output=True, text=True)
    if twice.returncode == 0 or "lognormal_010 has the wall rate(s) [2.5]" not in twice.stderr:
        failures.append(f"a rate in two folders: rc {twice.returncode}, want refused naming 2.5:\n{twice.stderr}")
    # A sweep from a saved state at t = 10 s (holds of 1 and 2 s): its first hold's window is
    # 10.25-11 s, not 2.75-11 s. Every measure is constant but the vorticity, 100 in the first
    # hold's transient (t < 10.25 s) and 7 after: the right window sees constants only (halves
    # "ok 0.0/0.0/0.0/0.0" in both holds); one from t = 0 would take in the transient's 100s.
    from polydisperse_figures import first_hold_start
    for protocol, ends, want in (({"rates": [1, 2], "holds": [0.5, 0.5]}, [10.5, 11.0], 10.0),
                                 ({"rates": [5.0], "hold_strain": 20}, [14.0], 10.0),
                                 ({"rates": [5.0], "hold_strain": 20, "hold_max": 2.0}, [12.0], 10.0),
                                 ({"rates": [11.6], "hold_strain": 20}, [20 / 11.6], 0.0)):
        got = first_hold_start(protocol, ends)
        if abs(got - want) > 1e-12:
            failures.append(f"first_hold_start({protocol}, {ends}) = {got}, want {want}")
    shifted = os.path.join(work, "shifted", "run_lognormal_020")
    os.makedirs(shifted)
    open(os.path.join(shifted, "pipeline.json"), "w").write(
        '{"protocol": {"transient": 0.25, "rates": [11.6, 2.5], "holds": [1.0, 2.0]}}')
    write_csv(os.path.join(shifted, "summary.csv"), ["wall_shear_rate", "shear_stress", "hold_end_time"],
              [(11.6, 2.0, 11.0), (2.5, 1.0, 13.0)])
    write_csv(os.path.join(shifted, "swirl.csv"),
              ["step", "time", "nonaffine_speed", "nonaffine_vorticity", "correlation_length", "d2min"],
              [(k, 10 + k / 100, 0.01, (100.0 if k < 25 else 7.0), 0.002, 0.03) for k in range(301)])
    sh = subprocess.run(["/usr/bin/python3", os.path.join(ROOT, "scripts/polydisperse_figures.py"),
                         "--results", os.path.join(work, "shifted"), "--out", os.path.join(work, "fig5")],
                        capture_output=True, text=True)
    got = [line for line in sh.stdout.splitlines() if line.startswith("| lognormal_020 |")]
    want_cells = ["ok 0.0/0.0/0.0/0.0", "ok 0.0/0.0/0.0/0.0"]
    if len(got) != 2 or any(w not in g for w, g in zip(want_cells, got)):
        failures.append(f"a sweep from t = 10 s: halves {got}, want {want_cells}:\n{sh.stdout}{sh.stderr}")
    finish(failures, "ok: polydispersity, layering contrast, the swirl halves check and drift as computed by hand, both "
                     f"seeds found and averaged; chance failure rate {chance:.4f} against {chance_want:.4f}", work=work)


if __name__ == "__main__":
    main()
