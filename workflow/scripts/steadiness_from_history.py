#!/usr/bin/python3
"""Gives a study finished before summarize.py's steadiness columns (each hold's halves test and
drift, docs/study.md "Steady holds") those columns, from the raw series the git history keeps.

A finished study keeps no raw series in git (docs/study.md, "What is kept"); its manifest names
the commit whose tree last holds them (raw_series_last_in). This puts the series the rule needs
(summarize.STEADY's files) back into each run folder from that commit, writes the study summary
again with summarize.py (which records the halves in each run's derived.json.gz), removes the
series again and checks that every column the summary had before is unchanged, digit for digit.
Then run workflow/scripts/finish_runs.py --results DIR to record the new derived.json.gz files.

  steadiness_from_history.py --results workflow/results/top_decade
"""
import argparse
import csv
import json
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from summarize import STEADY, STEADY_COLUMNS  # noqa: E402


def fail(msg):
    sys.exit(f"steadiness_from_history.py: error: {msg}")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--results", required=True)
    a = ap.parse_args()
    results = a.results.rstrip("/")
    with open(os.path.join(results, "manifest.json")) as f:
        manifest = json.load(f)
    study_commit = manifest.get("raw_series_last_in")
    commits = {r["run"]: r.get("raw_series_last_in") or study_commit for r in manifest["runs"]}
    top = subprocess.run(["git", "-C", os.path.abspath(results), "rev-parse", "--show-toplevel"],
                         capture_output=True, text=True).stdout.strip()
    in_repo = os.path.relpath(os.path.abspath(results), top or ".")  # git show takes paths from the root
    runs = [r for r, c in commits.items() if c and c not in ("none", "per run")]
    for run in sorted(set(commits) - set(runs)):
        print(f"steadiness_from_history.py: {results}/manifest.json names no commit that holds {run}'s raw "
              f"series: its steadiness columns stay as they are", file=sys.stderr)
    if not runs:
        fail(f"{results}/manifest.json names no commit that holds any run's raw series")
    summary_path = os.path.join(results, "study_summary.csv")
    new_path = summary_path + ".new"
    with open(summary_path) as f:
        before = list(csv.DictReader(f))
    names = sorted({n for n, _ in STEADY.values()})
    placed = []
    try:
        for run in runs:
            commit = commits[run]
            for name in names:
                dest = os.path.join(results, run, name)
                if os.path.exists(dest) or os.path.exists(dest + ".gz"):
                    continue
                for candidate in (name, name + ".gz"):
                    p = subprocess.run(["git", "-C", top or ".", "show", f"{commit}:{in_repo}/{run}/{candidate}"], capture_output=True)
                    if p.returncode == 0:
                        target = os.path.join(results, run, candidate)
                        with open(target, "wb") as f:
                            f.write(p.stdout)
                        placed.append(target)
                        break
                else:
                    fail(f"{commit} holds neither {results}/{run}/{name} nor its .gz")
        order = [r["run"] for r in before]
        names_in_order = list(dict.fromkeys(order))
        subprocess.run(["/usr/bin/python3", os.path.join(os.path.dirname(os.path.abspath(__file__)), "summarize.py"),
                        "--results", results, "--runs", *[n for n in names_in_order], "--out", new_path],
                       check=True)
    finally:
        for path in placed:
            os.remove(path)
    with open(new_path) as f:
        after = list(csv.DictReader(f))
    # the study's summary is replaced only when nothing but the steadiness columns changed
    if len(after) != len(before):
        os.remove(new_path)
        fail(f"the summary would have {len(after)} rows, it has {len(before)}; {summary_path} left as it was")
    for b, x in zip(before, after):
        changed = [k for k in b if k not in STEADY_COLUMNS and b[k] != x.get(k)]
        if changed:
            os.remove(new_path)
            fail(f"run {b['run']} at {b['wall_shear_rate']} 1/s: columns {changed} would change; {summary_path} "
                 f"left as it was (the runs' derived.json.gz may hold the new halves records: git diff shows them)")
    os.replace(new_path, summary_path)
    unsteady = [(x["run"], x["wall_shear_rate"]) for x in after if x["steady"] == "no"]
    print(f"{summary_path}: steadiness of {len(after)} holds from the series in "
          f"{', '.join(sorted({commits[r][:10] for r in runs}))}; "
          f"{len(unsteady)} not steady: {unsteady}")


if __name__ == "__main__":
    main()
