#!/usr/bin/python3
"""workflow/scripts/d_groups.py on made-up runs whose groups are known by hand.

Materials (rho 1000 kg/m^3, films' mass thickness h 1e-5 m, d_int 2e-5 m, <d> 2 mm):
  A (mu 0.002 Pa s, sigma 0.02 N/m): t_cv = mu d / sigma = 0.2 ms, t_in = d sqrt(rho h / sigma)
    = 1.4142 ms, t_f = rho h d_int / mu = 0.1 ms; two trajectories A1, A2;
  B (mu 0.004, sigma 0.02): t_cv 0.4 ms, t_in 1.4142 ms, t_f 0.05 ms; one trajectory;
  C (mu 0.002, sigma 0.04), one hold that never falls into D; E, A's material at dt 0.7 us, the same.
Each of A1, A2, B holds 100, 80, 64, 50, 40 1/s (wall = foam rate): the stress's log-log slope is
0.2 above 64 1/s and 1 below, S 0.85 at and above 64 and 0.95 below, so the end of D is at 64 1/s
(its last hold in D). There tau<d>/sigma is 0.60 (A1), 0.66 (A2), 0.60 (B), so its spread is 1.10
within A and 1.05 across (A's mean 0.63 against 0.60); Ca = mu gamma d / sigma is 0.0128 (A) and
0.0256 (B): 1.00 within, 2.00 across; gamma t_in = 0.0905 for all: 1.00; gamma t_f 0.0064 and
0.0032: 2.00 across.
S(t) in the first hold (1-ms samples): 0.98, then 0.5 from t_low on. The 50-sample mean first falls
below 0.9 in the window with 9 low samples (0.98 * 41 + 0.5 * 9 < 45), which starts 41 ms before
t_low: t_low 0.100, 0.141, 0.081 s give onsets 0.059, 0.100, 0.040 s (strain 5.9, 10.0, 4.0 at
100 1/s; onset / t_cv 295, 500, 100). C's prediction: in seconds the mean, 0.066 s; in units of
t_cv, (295 + 500 + 100) / 3 * 0.1 ms = 0.030 s, both inside its 0.5-s hold. E has no trajectory
with an onset at its dt. Section 5 (ordered starts) on a made-up sweep upwards: below.
  d_groups_check.py WORKDIR"""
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

D = 2e-3
RATES = [100.0, 80.0, 64.0, 50.0, 40.0]
COLUMNS = ["wall_shear_rate", "foam_shear_rate", "shear_stress", "stress_dimless", "capillary_number",
           "nematic_order", "hold_end_time"]


def make_run(work, name, mu, sigma, dt, dimless_at_end, t_low, rates=RATES):
    d = os.path.join(work, name)
    os.makedirs(d)
    with open(os.path.join(d, "pipeline.json"), "w") as f:
        json.dump({"materials": {"viscosity": mu, "surface_tension": sigma, "density": 1000.0, "mass_thickness": 1e-5},
                   "forces": [{"type": "segment_contact", "d_e": 1e-5, "d_int": 2e-5}],
                   "integrator": {"type": "euler", "dt": dt}}, f)
    tau_end = dimless_at_end * sigma / D
    rows = []
    for k, g in enumerate(rates):
        tau = tau_end * (g / 64.0) ** (0.2 if g >= 64.0 else 1.0)
        rows.append([g, g, tau, tau * D / sigma, mu * g * D / sigma, 0.85 if g >= 64.0 else 0.95, 0.5 * (k + 1)])
    write_csv(os.path.join(d, "summary.csv"), COLUMNS, rows)
    samples = [[k, k * 1e-3, 0.5 if t_low is not None and k * 1e-3 >= t_low - 1e-12 else 0.98] for k in range(501)]
    write_csv(os.path.join(d, "deformation.csv"), ["step", "time", "nematic_order"], samples)
    return f"{name}={d}"


def row(out, first, second=None):
    for line in out.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if cells[0] == first and (second is None or (len(cells) > 1 and cells[1] == second)):
            return cells
    return None


def main():
    work = os.path.abspath(sys.argv[1])
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    specs = [make_run(work, "A1", 0.002, 0.02, 1e-6, 0.60, 0.100), make_run(work, "A2", 0.002, 0.02, 1e-6, 0.66, 0.141),
             make_run(work, "B", 0.004, 0.02, 1e-6, 0.60, 0.081),
             make_run(work, "C", 0.002, 0.04, 1e-6, 0.60, None, rates=[100.0]),
             make_run(work, "E", 0.002, 0.02, 7e-7, 0.60, None, rates=[100.0])]
    cmd = [sys.executable, os.path.join(ROOT, "workflow", "scripts", "d_groups.py"), "--lowest", "40", "--up", ""]
    for s in specs:
        cmd += ["--trajectory", s]
    p = subprocess.run(cmd, capture_output=True, text=True)
    out = p.stdout
    failures = [] if p.returncode == 0 else [f"exit {p.returncode}: {p.stderr.strip()}"]
    want = {
        ("A1",): ["A1", "M1", "1", "2.0000", "0.2000", "1.4142", "0.1000", "5", "64", "0.600", "0.0128", "0.091",
                  "0.0064"],
        ("B",): ["B", "M2", "1", "2.0000", "0.4000", "1.4142", "0.0500", "5", "64", "0.600", "0.0256", "0.091",
                 "0.0032"],
        ("end of D", "tau<d>/sigma"): ["end of D", "tau<d>/sigma", "1.10", "1.05", "2"],
        ("end of D", "Ca"): ["end of D", "Ca", "1.00", "2.00", "2"],
        ("end of D", "gamma t_in"): ["end of D", "gamma t_in", "1.00", "1.00", "2"],
        ("end of D", "gamma t_f"): ["end of D", "gamma t_f", "1.00", "2.00", "2"],
    }
    for key, cells in want.items():
        got = row(out, *key)
        if got != cells:
            failures.append(f"row {key}: {got} is not {cells}")
    for name, on, strain, per_tcv in (("A1", "0.059", "5.9", "295"), ("A2", "0.100", "10.0", "500"),
                                      ("B", "0.040", "4.0", "100")):
        got = [r for r in out.splitlines() if r.startswith(f"| {name} |") and "100, 0.5" in r]
        cells = [c.strip() for c in got[0].strip().strip("|").split("|")] if got else []
        if cells[6:9] != [on, strain, per_tcv]:
            failures.append(f"onset of {name}: {cells[6:9]} is not {[on, strain, per_tcv]}")
    c = [r for r in out.splitlines() if r.startswith("| C |") and "A1, A2, B" in r]
    cells = [x.strip() for x in c[0].strip().strip("|").split("|")] if c else []
    if len(cells) < 8 or cells[5] != "0.066 s (inside)" or cells[7] != "0.030 s (inside)":
        failures.append(f"C's predictions: {cells}")
    if not any(r.startswith("| E |") and "no trajectory with an onset at this dt" in r for r in out.splitlines()):
        failures.append("E (another dt) was predicted from trajectories at dt 1 us")
    # Section 5 with a sweep upwards (material A): 40 and 50 1/s ordered (S 0.95), 64 1/s fallen (S 0.85);
    # tau<d>/sigma 0.70 at 50 and 0.55 at 64. With A1 and B (fallen at 100 1/s, 0.655), gamma_w t_in
    # = 1.4142 ms times the wall rate: stayed ordered at most 0.071 (50 1/s), fell from 0.091 (64):
    # it separates them; tau<d>/sigma (0.70 kept against 0.55 fallen) does not. Both together: every
    # fallen hold has tau >= 0.55 and gamma_w t_in >= 0.091, the kept one not both; no kept hold
    # reaches 0.091, so tau's threshold has no lower bound (nan), and gamma's lies in (0.071, 0.091].
    up = os.path.join(work, "U")
    os.makedirs(up)
    shutil.copy(os.path.join(work, "A1", "pipeline.json"), up)
    write_csv(os.path.join(up, "summary.csv"), COLUMNS,
              [[g, g, x * 0.02 / D, x, 0.002 * g * D / 0.02, s_, k + 1.0]
               for k, (g, x, s_) in enumerate(((40.0, 0.65, 0.95), (50.0, 0.70, 0.95), (64.0, 0.55, 0.85)))])
    p5 = subprocess.run([sys.executable, cmd[1], "--lowest", "40", "--up", up, "--trajectory", specs[0], "--trajectory",
                         specs[2]], capture_output=True, text=True)
    for want in ("| W/U up | M1 | 50 | 0.700 | 0.071 | stayed ordered |", "| W/U up | M1 | 64 | 0.550 | 0.091 | fell |",
                 "- tau<d>/sigma: the largest that stayed ordered 0.700, the smallest that fell 0.550: does not separate",
                 "- gamma_w t_in: the largest that stayed ordered 0.071, the smallest that fell 0.091: separates them.",
                 "the thresholds lie in (nan, 0.550] and (0.071, 0.091]"):
        if want.replace("W/", os.path.basename(work) + "/") not in p5.stdout:
            failures.append(f"section 5 lacks {want!r}")
            out += "\n--- section 5 run:\n" + p5.stdout + p5.stderr
    bad = subprocess.run([sys.executable, cmd[1], "--trajectory", f"X={work}/missing"], capture_output=True, text=True)
    if bad.returncode == 0 or "X=" not in bad.stderr:
        failures.append(f"a missing run folder was not refused by name: {bad.returncode} {bad.stderr.strip()}")
    finish(failures, "d_groups.py: the times, the end of D's groups, their spreads and the onsets' predictions as "
           "by hand", work, show_on_failure=out)


if __name__ == "__main__":
    main()
