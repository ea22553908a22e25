#!/usr/bin/python3
"""scripts/breakup_compare.py on made-up folders whose answers are known by hand: a run without
break-up with 2-s holds whose wall stress grows as 1 + t (Pa), and a break-up run with 0.5-s
holds and a transient of a quarter. The run without break-up must be averaged over each hold's
0.125-0.5 s: the mean of 1 + t there is 1.3125 Pa in the first hold (t 0.125-0.5 s) and 3.3125 Pa
in the second (t 2.125-2.5 s), to the sampling (every 1 ms: exact for a linear series whose
window holds whole samples at both ends), and to the table's 3 digits. tau<d>/sigma and Ca use the foam's mean diameter.
A sweep upwards from a saved state is matched to the reference by rate (upward()), and a sweep of
the reference's own hold lengths reads the reference's summary (whole_holds()).
  breakup_compare_check.py WORKDIR"""
import json
import os
import re
import shutil
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from csv_fixture import write_csv  # noqa: E402
from check_report import finish  # noqa: E402


def upward(work, materials, cols, ys):
    """A break-up sweep the other way, 50 then 100 1/s, from a saved state at t = 10 s: each hold
    is compared with the reference's hold of the same rate (3.3125 Pa at 50 1/s, 1.3125 at 100),
    and its bubbles are counted at its own hold's end (t = 10.5 and 11 s: 7 and 9)."""
    up = os.path.join(work, "breakup_upward", "run_V")
    os.makedirs(up)
    json.dump({"materials": materials,
               "protocol": {"rates": [50.0, 100.0], "holds": [0.5, 0.5], "transient": 0.25}},
              open(os.path.join(up, "pipeline.json"), "w"))
    write_csv(os.path.join(up, "summary.csv"), cols + ["hold_end_time"],
              [(50.0, 4.0, 48.0, 0.4, 0.02, 0.2, 0.9, 10.5), (100.0, 6.0, 95.0, 0.5, 0.03, 0.3, 0.8, 11.0)])
    write_csv(os.path.join(up, "health.csv"), ["step", "time", "bubbles"],
              [(0, 10.0, 2), (1, 10.2, 6), (2, 10.5, 7), (3, 10.9, 8), (4, 11.0, 9)])
    write_csv(os.path.join(up, "layering.csv"), ["wall_shear_rate", "y", "fraction"],
              [(50.0, y, 0.25) for y in ys] + [(100.0, y, 0.25) for y in ys])
    out = subprocess.run(["/usr/bin/python3", os.path.join(ROOT, "scripts/breakup_compare.py"), "--breakup",
                          os.path.join(work, "breakup_upward"), "--reference", os.path.join(work, "ref"),
                          "--runs", "V", "--out", os.path.join(work, "up.png")],
                         capture_output=True, text=True)
    if out.returncode != 0:
        return [f"upward: rc {out.returncode}: {out.stderr}"]
    failures, want = [], {"50": (3.3125, 7), "100": (1.3125, 9)}
    rows = [line for line in out.stdout.splitlines() if re.match(r"\| (100|50) \|", line)]
    for line in rows:
        cells = [c.strip() for c in line.strip("|").split("|")]
        tau0, bubbles = float(cells[1].split("/")[0]), cells[-1]
        if abs(tau0 - want[cells[0]][0]) > 0.006 * want[cells[0]][0]:
            failures.append(f"upward, rate {cells[0]}: stress without break-up {tau0}, want {want[cells[0]][0]} "
                            "(the reference's hold at the same rate)")
        if bubbles != str(want[cells[0]][1]):
            failures.append(f"upward, rate {cells[0]}: {bubbles} bubbles at the hold's end, want {want[cells[0]][1]}")
    if [line.split("|")[1].strip() for line in rows] != ["50", "100"]:
        failures.append(f"upward: rows {[line.split('|')[1] for line in rows]}, want 50 then 100")
    return failures


def whole_holds(work, materials, cols, ys):
    """A break-up sweep with the reference's own 2-s holds: at the reference's transient (a
    quarter, its default) the reference's hold averages are its summary.csv's (7.0 and 8.0 Pa,
    set apart from its series' means over 0.5-2 s and 2.5-4 s, 2.25 and 4.25 Pa, so that the
    table says which was read), its contrasts its layering.csv's; at a transient of a half they
    are not, and the series' means over 1-2 s and 3-4 s (2.5 and 4.5 Pa) are used."""
    ref = os.path.join(work, "ref", "run_V")
    write_csv(os.path.join(ref, "summary.csv"), cols,
              [(100.0, 7.0, 91.0, 0.5, 0.03, 0.4, 0.8), (50.0, 8.0, 46.0, 0.4, 0.02, 0.4, 0.8)])
    write_csv(os.path.join(ref, "layering.csv"), ["wall_shear_rate", "y", "fraction"],
              [(100.0, y, fr) for y, fr in zip(ys, (0.4, 0.1, 0.4, 0.1))] + [(50.0, y, 0.25) for y in ys])
    failures = []
    for transient, want, contrasts in ((0.25, {"100": 7.0, "50": 8.0}, {"100": 0.6, "50": 0.0}),
                                       (0.5, {"100": 2.5, "50": 4.5}, None)):
        name = f"breakup_2s_{transient}"
        brk = os.path.join(work, name, "run_V")
        os.makedirs(brk)
        json.dump({"materials": materials,
                   "protocol": {"rates": [100.0, 50.0], "holds": [2.0, 2.0], "transient": transient}},
                  open(os.path.join(brk, "pipeline.json"), "w"))
        write_csv(os.path.join(brk, "summary.csv"), cols,
                  [(100.0, 6.0, 95.0, 0.5, 0.03, 0.3, 0.8), (50.0, 4.0, 48.0, 0.4, 0.02, 0.2, 0.9)])
        write_csv(os.path.join(brk, "health.csv"), ["step", "time", "bubbles"], [(0, 0.0, 2), (1, 2.0, 3), (2, 4.0, 3)])
        out = subprocess.run(["/usr/bin/python3", os.path.join(ROOT, "scripts/breakup_compare.py"), "--breakup",
                              os.path.join(work, name), "--reference", os.path.join(work, "ref"),
                              "--runs", "V", "--out", os.path.join(work, name + ".png")],
                             capture_output=True, text=True)
        if out.returncode != 0:
            failures.append(f"2-s holds, transient {transient}: rc {out.returncode}: {out.stderr}")
            continue
        rows = [line for line in out.stdout.splitlines() if re.match(r"\| (100|50) \|", line)]
        if len(rows) != 2:
            failures.append(f"2-s holds, transient {transient}: {len(rows)} table rows, want 2")
        for line in rows:
            cells = [c.strip() for c in line.strip("|").split("|")]
            tau0 = float(cells[1].split("/")[0])
            if abs(tau0 - want[cells[0]]) > 0.006 * want[cells[0]]:
                failures.append(f"2-s holds, transient {transient}, rate {cells[0]}: stress without break-up "
                                f"{tau0}, want {want[cells[0]]}")
            if contrasts and abs(float(cells[-2].split("/")[0]) - contrasts[cells[0]]) > 0.006:
                failures.append(f"2-s holds, rate {cells[0]}: contrast without break-up {cells[-2]}, want "
                                f"{contrasts[cells[0]]} (the reference's layering.csv)")
    return failures


def main():
    work = sys.argv[1]
    shutil.rmtree(work, ignore_errors=True)
    ref, brk = os.path.join(work, "ref", "run_V"), os.path.join(work, "breakup_low", "run_V")
    os.makedirs(ref), os.makedirs(brk)
    materials = {"surface_tension": 0.014, "viscosity": 0.0036}
    json.dump({"materials": materials, "protocol": {"rates": [100.0, 50.0], "holds": [2.0, 2.0]}},
              open(os.path.join(ref, "pipeline.json"), "w"))
    json.dump({"bubbles": [{"nominal_radius": 1e-3}, {"nominal_radius": 1.5e-3}]},
              open(os.path.join(ref, "final_state.json"), "w"))
    times = [i * 1e-3 for i in range(4001)]
    write_csv(os.path.join(ref, "wall_stress.csv"), ["step", "time", "stress_mean"],
              [(i, t, 1 + t) for i, t in enumerate(times)])
    write_csv(os.path.join(ref, "foam_shear_rate.csv"), ["step", "time", "foam_shear_rate"],
              [(i, t, 90.0 if t < 2 else 45.0) for i, t in enumerate(times)])
    write_csv(os.path.join(ref, "deformation.csv"), ["step", "time", "deformation", "nematic_order"],
              [(i, t, 0.4, 0.8) for i, t in enumerate(times)])
    # Layering: the run without break-up's series of 4-bin histograms. The first hold's window
    # (0.125-0.5 s) holds four stretches of [0.5, 0.5, 0, 0] (contrast, std/mean of the bins,
    # 1.00); the stretch ending at 0.1 s, outside it, is [1, 0, 0, 0] and would make it 1.04; the
    # second hold's are even (0.00). The break-up run's per-hold histograms: even (0.00), and
    # [0.4, 0.1, 0.4, 0.1] (0.60).
    ys = [0.5e-3, 1.5e-3, 2.5e-3, 3.5e-3]
    series = [(0, 0.1, y, fr) for y, fr in zip(ys, (1, 0, 0, 0))]
    series += [(0, t, y, fr) for t in (0.2, 0.3, 0.4, 0.5) for y, fr in zip(ys, (0.5, 0.5, 0, 0))]
    series += [(0, t, y, 0.25) for t in (2.2, 2.3, 2.4, 2.5) for y in ys]
    write_csv(os.path.join(ref, "layering_series.csv"), ["step", "time", "y", "fraction"], series)
    write_csv(os.path.join(brk, "layering.csv"), ["wall_shear_rate", "y", "fraction"],
              [(100.0, y, 0.25) for y in ys] + [(50.0, y, fr) for y, fr in zip(ys, (0.4, 0.1, 0.4, 0.1))])
    json.dump({"materials": materials,
               "protocol": {"rates": [100.0, 50.0], "holds": [0.5, 0.5], "transient": 0.25}},
              open(os.path.join(brk, "pipeline.json"), "w"))
    cols = ["wall_shear_rate", "shear_stress", "foam_shear_rate", "stress_dimless", "capillary_number",
            "deformation", "nematic_order"]
    write_csv(os.path.join(brk, "summary.csv"), cols,
              [(100.0, 6.0, 95.0, 0.5, 0.03, 0.3, 0.8), (50.0, 4.0, 48.0, 0.4, 0.02, 0.2, 0.9)])
    write_csv(os.path.join(brk, "health.csv"), ["step", "time", "bubbles"],
              [(0, 0.0, 2), (1, 0.3, 3), (2, 0.5, 4), (3, 0.9, 5), (4, 1.0, 5)])
    out = subprocess.run(["/usr/bin/python3", os.path.join(ROOT, "scripts/breakup_compare.py"), "--breakup",
                          os.path.join(work, "breakup_low"), "--reference", os.path.join(work, "ref"),
                          "--runs", "V", "--out", os.path.join(work, "b.png")],
                         capture_output=True, text=True)
    failures = []
    if out.returncode != 0:
        failures.append(f"rc {out.returncode}: {out.stderr}")
    rows = [line for line in out.stdout.splitlines() if re.match(r"\| (100|50) \|", line)]
    d = 2 * (1e-3 + 1.5e-3) / 2  # the foam's mean diameter
    want = {"100": (1.3125, 90.0, 4), "50": (3.3125, 45.0, 5)}
    contrast_want = {"100": (1.0, 0.0), "50": (0.0, 0.6)}
    for line in rows:
        cells = [c.strip() for c in line.strip("|").split("|")]
        tau0 = float(cells[1].split("/")[0])
        g0 = float(cells[2].split("/")[0])
        dimless0 = float(cells[3].split("/")[0])
        ca0 = float(cells[4].split("/")[0])
        tau_w, g_w, bubbles_w = want[cells[0]]
        # The table prints 3 significant digits (1.31, 3.31); the wrong windows give 1.25 (no
        # transient left out), 2.06 (the 2-s hold's own window) or 1.31 + 2 (the wrong hold).
        if abs(tau0 - tau_w) > 0.006 * tau_w:
            failures.append(f"rate {cells[0]}: stress without break-up {tau0}, want {tau_w}")
        if abs(g0 - g_w) > 1e-3 * g_w:
            failures.append(f"rate {cells[0]}: foam rate {g0}, want {g_w}")
        if abs(dimless0 - tau_w * d / 0.014) > 2e-3:
            failures.append(f"rate {cells[0]}: tau<d>/sigma {dimless0}, want {tau_w * d / 0.014}")
        if abs(ca0 - 0.0036 * g_w * d / 0.014) > 2e-3 * ca0:
            failures.append(f"rate {cells[0]}: Ca {ca0}, want {0.0036 * g_w * d / 0.014}")
        c0, c1 = (float(x) for x in cells[-2].split("/"))
        if abs(c0 - contrast_want[cells[0]][0]) > 0.006 or abs(c1 - contrast_want[cells[0]][1]) > 0.006:
            failures.append(f"rate {cells[0]}: layering contrast {cells[-2]}, want {contrast_want[cells[0]]}")
        if float(cells[-1]) != bubbles_w:
            failures.append(f"rate {cells[0]}: {cells[-1]} bubbles at the hold's end, want {bubbles_w}")
    if len(rows) != 2:
        failures.append(f"{len(rows)} table rows, want 2:\n{out.stdout}")
    if not os.path.exists(os.path.join(work, "b.png")):
        failures.append("no figure")
    failures += upward(work, materials, cols, ys)
    failures += whole_holds(work, materials, cols, ys)
    finish(failures, "ok: the run without break-up averaged over the break-up holds' windows; layering contrasts; counts at "
                     "the holds' ends", work=work)


if __name__ == "__main__":
    main()
