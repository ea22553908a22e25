#!/usr/bin/python3
"""scripts/budget_residuals.py on a made-up results folder whose answers are known by hand.

Study "a", run "X": three holds with walls' power 1e-3, 1e-4 and 1e-5 W and post-step channels
-1e-4, -4e-6 and +2e-7 W (shares 0.1, 0.04, 0.02), each with a residual of exactly 2 * share^2 of
the walls' power: closures 1.02, 1.0032 and 1.0008. Then log(R/P) = 2 log(share) + log 2, so the
fit's slope is 2 and its intercept log 2 = 0.693, with correlation 1; R/|post-step| is 0.2, 0.08
and 0.04 (median 0.08; the hold at 10 1/s ranks above 1 of the 3 holds with a
redistribution channel); one hold (closure 1.02) is not more than 5 % off. Study "b", run "Y": one
hold with closure 0.9 (a negative residual, counted and left out of the fit) and no
redistribution. The rounding: the script prints 3 decimals of the slope and the correlation, so
they must read 2.000, +0.693 and 1.000 exactly (the data are exact to 1e-12).
  budget_residuals_check.py WORKDIR"""
import os
import shutil
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from csv_fixture import write_csv  # noqa: E402
from check_report import finish  # noqa: E402

COLS = ["wall_shear_rate", "power_in", "power_post_step", "budget_closure"]


def main():
    work = sys.argv[1]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(os.path.join(work, "a", "run_X"))
    os.makedirs(os.path.join(work, "b", "run_Y"))
    rows = []
    for rate, p, post in ((100.0, 1e-3, -1e-4), (10.0, 1e-4, -4e-6), (1.0, 1e-5, 2e-7)):
        share = abs(post) / p
        rows.append((rate, p, post, 1.0 + 2.0 * share * share))
    write_csv(os.path.join(work, "a", "run_X", "summary.csv"), COLS, rows)
    write_csv(os.path.join(work, "b", "run_Y", "summary.csv"), COLS, [(5.0, 1e-4, 0.0, 0.9)])
    script = os.path.join(ROOT, "scripts", "budget_residuals.py")
    out = subprocess.run(["/usr/bin/python3", script, "--results", work, "--hold", "a/X:10"],
                         capture_output=True, text=True)
    text = out.stdout + out.stderr
    failures = []
    if out.returncode != 0:
        failures.append("exit status %d" % out.returncode)
    expect = [
        "| a | 3 | 1.0008-1.0200 | 0.08 | 0 |",
        "| b | 1 | 0.9000-0.9000 | - | 1 (0.00-0.00) |",
        "4 holds: residual negative in 1; fit over 3 (1 left out): "
        "log(R/walls) = 2.000 log(|post-step|/walls) +0.693, correlation 1.000",
        "largest post-step / walls: 0.100, a/X at 100 1/s",
        "a/X:10: closure 1.0032, R 3.2e-07 W, post-step -4e-06 W (0.04 of the walls' 0.0001 W), "
        "R/|post-step| 0.08, above 1 of 3 holds; R over the fit's 3.2e-07 W: 1.00",
    ]
    for line in expect:
        if line not in text:
            failures.append("missing line: " + line)
    bad = subprocess.run(["/usr/bin/python3", script, "--results", work, "--hold", "a/X:7"],
                         capture_output=True, text=True)
    if bad.returncode == 0 or "a/X:7: no such hold" not in bad.stderr:
        failures.append("an unknown hold is not refused by name: rc %d, %s" % (bad.returncode, bad.stderr))
    # --series: 100 rows 1 ms apart with a residual of -1e-9 W, but -1e-7 W in one (a made-up event):
    # mean -1.99e-9 W, the 1 % largest row (that one) 1e-7 / 1.99e-7 = 0.503 of the sum, 100 of 100
    # rows negative; redistribution 2e-9 W in the event's row and 0 elsewhere, so the row-by-row
    # correlation is -1.00 (the residual is lowest where redistribution is highest). The same rows gzipped and cut short (a running sweep's file) are read to
    # the last complete row, and the output says so.
    run = os.path.join(work, "series", "run_Z")
    os.makedirs(run)
    hcols = ["step", "time", "power_in", "power_post_step", "power_residual"]
    hrows = [(k, k * 1e-3, 1e-6, 2e-9 if k == 50 else 0.0, -1e-7 if k == 50 else -1e-9) for k in range(101)]
    write_csv(os.path.join(run, "health.csv"), hcols, hrows)
    ser = subprocess.run(["/usr/bin/python3", script, "--series", run, "--from", "0"],
                         capture_output=True, text=True)
    want = ("residual (in + post + tension - films - stored) mean -1.99e-09 W (-0.0020 of the walls'), "
            "sd 9.85e-09 W (4.95 of the mean); the 1 % largest rows hold 0.503 of its sum; 100 of 100 rows "
            "of the mean's sign; row-by-row correlation with redistribution -1.00")
    if ser.returncode != 0 or want not in ser.stdout or "100 rows, t 0.001-0.1 s\n" not in ser.stdout:
        failures.append("--series: rc %d, want '%s' in:\n%s%s" % (ser.returncode, want, ser.stdout, ser.stderr))
    import gzip
    os.remove(os.path.join(run, "health.csv"))
    write_csv(os.path.join(run, "long.csv"), hcols, [(k, k * 1e-3, 1e-6, 0.0, -1e-9) for k in range(5000)])
    raw = open(os.path.join(run, "long.csv"), "rb").read()
    os.remove(os.path.join(run, "long.csv"))
    packed = gzip.compress(raw)
    open(os.path.join(run, "health.csv.gz"), "wb").write(packed[:len(packed) * 3 // 4])
    cut = subprocess.run(["/usr/bin/python3", script, "--series", run, "--from", "0"],
                         capture_output=True, text=True)
    if cut.returncode != 0 or "the file ends mid-stream" not in cut.stdout:
        failures.append("--series on a cut gzip: rc %d:\n%s%s" % (cut.returncode, cut.stdout, cut.stderr))
    finish(failures, "budget_residuals.py: slope, intercept, correlation, medians and a hold's rank as by hand",
           work, show_on_failure=text)


if __name__ == "__main__":
    main()
