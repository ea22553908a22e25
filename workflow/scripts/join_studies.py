#!/usr/bin/python3
"""One summary over two studies of which the second goes on from the first (a study with
start_state, e.g. the lower decade from the end of the top decade's 11.6 1/s hold): each run's
first HOLDS rows of the first study's summary, then every row of the second's, with a column
`study` naming where each row comes from.

Checked for every run: the second study's first hold ends one hold after the first study's
HOLDS-th (the time went on from that state, not from another), the foam's facts (viscosity,
surface tension, bubbles, mean diameter) agree, and the holds' ends are in time order. A column only one
study has (the second's wall slip, say) is left blank in the other's rows.

  join_studies.py --first workflow/results/top_decade --holds 11 --then workflow/results/lower_decade \\
                  --out workflow/results/lower_decade/study_summary_21.csv [--then-summary FILE]
"""
import argparse
import csv
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from summarize import hold_lengths  # noqa: E402

FACTS = ["viscosity", "surface_tension", "bubbles", "mean_diameter"]


def fail(msg):
    sys.exit(f"join_studies.py: error: {msg}")


def rows_by_run(path):
    with open(path) as f:
        reader = csv.DictReader(f)
        columns = list(reader.fieldnames)
        out = {}
        for r in reader:
            out.setdefault(r["run"], []).append(r)
    return columns, out


def first_hold(results, run, rows):
    """The second study's first hold (s), from its run's pipeline (summarize.py's rule)."""
    with open(os.path.join(results, f"run_{run}", "pipeline.json")) as f:
        protocol = json.load(f)["protocol"]
    return hold_lengths(protocol, rows)[0]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--first", required=True, help="the first study's results folder")
    ap.add_argument("--holds", type=int, required=True, help="how many of its holds come before the second study")
    ap.add_argument("--then", required=True, help="the second study's results folder")
    ap.add_argument("--out", required=True)
    ap.add_argument("--runs", nargs="+", help="default: every run of the second study's summary")
    ap.add_argument("--then-summary", help="the second study's summary, where it is not THEN/study_summary.csv "
                    "(a study in progress: summarize.py over its finished runs, written elsewhere)")
    a = ap.parse_args()
    if os.path.exists(a.out):
        fail(f"{a.out} exists; remove it first")
    cols1, first = rows_by_run(os.path.join(a.first, "study_summary.csv"))
    cols2, then = rows_by_run(a.then_summary or os.path.join(a.then, "study_summary.csv"))
    runs = a.runs or list(then)
    columns = ["study"] + cols1 + [c for c in cols2 if c not in cols1]
    out = []
    for run in runs:
        if run not in first or run not in then:
            fail(f"run {run} is not in both summaries")
        head, tail = first[run][:a.holds], then[run]
        if len(head) < a.holds:
            fail(f"run {run}: {a.first} has {len(head)} holds, not {a.holds}")
        end = float(head[-1]["hold_end_time"])
        want = end + first_hold(a.then, run, tail)
        if not math.isclose(float(tail[0]["hold_end_time"]), want, rel_tol=0, abs_tol=1e-6):
            fail(f"run {run}: {a.then}'s first hold ends at {tail[0]['hold_end_time']} s, not one hold after "
                 f"{a.first}'s hold {a.holds} ({end} s): it did not go on from that state")
        for k in FACTS:
            if not math.isclose(float(head[-1][k]), float(tail[0][k]), rel_tol=1e-9):
                fail(f"run {run}: {k} is {head[-1][k]} in {a.first}, {tail[0][k]} in {a.then}")
        ends = [float(r["hold_end_time"]) for r in head + tail]
        if any(b <= x for x, b in zip(ends, ends[1:])):
            fail(f"run {run}: the holds' ends are not in time order ({ends})")
        out += [{"study": os.path.basename(a.first.rstrip("/")), **r} for r in head]
        out += [{"study": os.path.basename(a.then.rstrip("/")), **r} for r in tail]
    with open(a.out, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=columns, restval="")
        w.writeheader()
        w.writerows(out)
    print(f"{a.out}: {len(out)} rows, {len(runs)} runs ({a.holds} holds of {a.first}, then {a.then})")


if __name__ == "__main__":
    main()
