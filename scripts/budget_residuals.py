#!/usr/bin/python3
"""The power budget's residual across every committed hold (docs/model.md, "The budget").

For each hold of each run's summary.csv under the results folder, the residual the named
channels leave is R = (budget_closure - 1) * power_in, in watts: the films, redistribution
(post-step), tension and stored channels' sum minus the walls' input. Redistribution's share of
the input is |power_post_step| / power_in. The script prints, per study, the holds, the
closure's range, the median of R / |power_post_step| and the holds more than 5 % off (the shear
driver's warning threshold), and for all holds together the least-squares slope and the
correlation of log(R / power_in) against log(|power_post_step| / power_in): a slope near 1 with
a high correlation says the residual goes with redistribution's share, whatever the rate.
Holds with a non-positive residual or no redistribution are counted and left out of the fit.

  budget_residuals.py [--results workflow/results] [--hold STUDY/RUN:RATE ...]
  budget_residuals.py --series RUN_DIR --from T0 [--to T1]

--hold prints where one hold's ratio R / |post-step| falls among all holds (its rank).
--series reads a run's health.csv (or .csv.gz; one that a running sweep is still writing is read
to its last complete row, and the output says so) and prints, for its rows with T0 < time <= T1,
how the residual is spread in time: its mean, its standard deviation, the share of its sum in
the 1 % largest rows, how many rows have the mean's sign, and the row-by-row correlation with
redistribution's channel. A residual made by rare events (splits, rearrangements) sits in few
rows; a steady one in all.
"""
import argparse
import csv
import glob
import math
import os
import statistics
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "python"))
from dysmal.io import read_rows_growing, series_path  # noqa: E402


def read_holds(results):
    """[(study, run, rate, power_in, closure, post_step)] from every run_*/summary.csv."""
    holds = []
    for path in sorted(glob.glob(os.path.join(results, "*", "run_*", "summary.csv"))):
        study = os.path.basename(os.path.dirname(os.path.dirname(path)))
        run = os.path.basename(os.path.dirname(path))[len("run_"):]
        with open(path) as f:
            rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
        for row in rows:
            try:
                holds.append((study, run, float(row["wall_shear_rate"]), float(row["power_in"]),
                              float(row["budget_closure"]), float(row["power_post_step"])))
            except (KeyError, ValueError):
                continue  # a summary from before the budget's channels were written
    return holds


def residual(hold):
    _, _, _, power_in, closure, _ = hold
    return (closure - 1.0) * power_in


def fit(holds):
    """(n used, n left out, slope, intercept, correlation) of log(R/P) against log(|post|/P)."""
    xs, ys, left = [], [], 0
    for h in holds:
        r, p, post = residual(h), h[3], h[5]
        if r <= 0 or p <= 0 or post == 0:
            left += 1
            continue
        xs.append(math.log(abs(post) / p))
        ys.append(math.log(r / p))
    if len(xs) < 3:
        return len(xs), left, float("nan"), float("nan"), float("nan")
    mx, my = statistics.fmean(xs), statistics.fmean(ys)
    sxx = sum((x - mx) ** 2 for x in xs)
    syy = sum((y - my) ** 2 for y in ys)
    sxy = sum((x - mx) * (y - my) for x, y in zip(xs, ys))
    slope = sxy / sxx
    return len(xs), left, slope, my - slope * mx, sxy / math.sqrt(sxx * syy)


def ratio(hold):
    post = hold[5]
    return residual(hold) / abs(post) if post != 0 else float("nan")


def report(holds, out):
    studies = sorted({h[0] for h in holds})
    out.write("| study | holds | closure | R / |post-step|, median | holds > 5 % off "
              "(post-step / walls there) |\n|---|---|---|---|---|\n")
    for s in studies:
        hs = [h for h in holds if h[0] == s]
        cl = [h[4] for h in hs]
        ratios = [ratio(h) for h in hs if h[5] != 0]
        off = [h for h in hs if abs(h[4] - 1) > 0.05]
        shares = [abs(h[5]) / h[3] for h in off if h[3] > 0]
        off_text = "%d" % len(off)
        if shares:
            off_text += " (%.2f-%.2f)" % (min(shares), max(shares))
        out.write("| %s | %d | %.4f-%.4f | %s | %s |\n" % (
            s, len(hs), min(cl), max(cl),
            "%.2f" % statistics.median(ratios) if ratios else "-", off_text))
    n, left, slope, intercept, corr = fit(holds)
    negative = sum(1 for h in holds if residual(h) < 0)
    out.write("\n%d holds: residual negative in %d; fit over %d (%d left out): "
              "log(R/walls) = %.3f log(|post-step|/walls) %+.3f, correlation %.3f\n"
              % (len(holds), negative, n, left, slope, intercept, corr))
    top = max((h for h in holds if h[3] > 0), key=lambda h: abs(h[5]) / h[3])
    out.write("largest post-step / walls: %.3f, %s/%s at %g 1/s\n"
              % (abs(top[5]) / top[3], top[0], top[1], top[2]))


def read_series(run_dir):
    """(rows of health.csv as dicts, whether the file ended mid-stream)."""
    path = series_path(os.path.join(run_dir, "health.csv"))
    if not path:
        sys.exit("budget_residuals.py: %s: no health.csv or health.csv.gz" % run_dir)
    return read_rows_growing(path)


def series_report(run_dir, t0, t1):
    rows, cut = read_series(run_dir)
    sel = [r for r in rows if t0 < float(r["time"]) <= t1]
    if len(sel) < 3:
        sys.exit("budget_residuals.py: %s: %d rows with %g < time <= %g" % (run_dir, len(sel), t0, t1))
    res = [float(r["power_residual"]) for r in sel]
    post = [float(r["power_post_step"]) for r in sel]
    walls = statistics.fmean(float(r["power_in"]) for r in sel)
    mean, sd = statistics.fmean(res), statistics.pstdev(res)
    top = sorted(res, key=abs, reverse=True)[:max(1, len(res) // 100)]
    same = sum(1 for x in res if (x > 0) == (mean > 0))
    mp, sp = statistics.fmean(post), statistics.pstdev(post)
    corr = (sum((a - mean) * (b - mp) for a, b in zip(res, post)) / len(res) / (sd * sp)
            if sd > 0 and sp > 0 else float("nan"))
    print("%s: %d rows, t %s-%s s%s" % (run_dir, len(sel), sel[0]["time"], sel[-1]["time"],
                                       " (the file ends mid-stream: a running sweep's)" if cut else ""))
    print("walls %.3g W, redistribution %.3g W; residual (in + post + tension - films - stored) mean "
          "%.3g W (%.4f of the walls'), sd %.3g W (%.2f of the mean); the 1 %% largest rows hold %.3f of "
          "its sum; %d of %d rows of the mean's sign; row-by-row correlation with redistribution %.2f"
          % (walls, mp, mean, mean / walls, sd, abs(sd / mean) if mean else float("nan"),
             sum(top) / sum(res), same, len(res), corr))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--results", default="workflow/results")
    ap.add_argument("--hold", action="append", default=[], metavar="STUDY/RUN:RATE")
    ap.add_argument("--series", metavar="RUN_DIR")
    ap.add_argument("--from", dest="t0", type=float, default=None, metavar="T0")
    ap.add_argument("--to", dest="t1", type=float, default=float("inf"), metavar="T1")
    args = ap.parse_args()
    if args.series:
        if args.t0 is None:
            sys.exit("budget_residuals.py: --series needs --from T0 (a steady window's start, s)")
        series_report(args.series, args.t0, args.t1)
        return
    if not os.path.isdir(args.results):
        sys.exit("budget_residuals.py: %s: no such folder" % args.results)
    holds = read_holds(args.results)
    if not holds:
        sys.exit("budget_residuals.py: no run_*/summary.csv with budget columns under %s"
                 % args.results)
    report(holds, sys.stdout)
    all_ratios = sorted(ratio(h) for h in holds if h[5] != 0)
    _, _, slope, intercept, _ = fit(holds)
    for spec in args.hold:
        try:
            name, rate = spec.rsplit(":", 1)
            study, run = name.split("/", 1)
            rate = float(rate)
        except ValueError:
            sys.exit("budget_residuals.py: --hold %s: expected STUDY/RUN:RATE" % spec)
        match = [h for h in holds if h[0] == study and h[1] == run and abs(h[2] - rate) < 1e-6 * max(1, rate)]
        if not match:
            sys.exit("budget_residuals.py: --hold %s: no such hold under %s" % (spec, args.results))
        h = match[0]
        r = ratio(h)
        below = sum(1 for x in all_ratios if x < r)
        share = abs(h[5]) / h[3]
        expected = math.exp(intercept) * share ** slope * h[3]
        print("%s: closure %.4f, R %.3g W, post-step %.3g W (%.2f of the walls' %.3g W), "
              "R/|post-step| %.2f, above %d of %d holds; R over the fit's %.3g W: %.2f"
              % (spec, h[4], residual(h), h[5], share, h[3], r, below, len(all_ratios),
                 expected, residual(h) / expected))


if __name__ == "__main__":
    main()
