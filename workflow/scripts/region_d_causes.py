#!/usr/bin/python3
"""What in the model moves region D (docs/study.md, "What sets region D"): each run of the
causes study (workflow/config/region_d_causes.yaml: run V's foam under one changed model
setting) against the reference run that ran the same protocol at the model's defaults (the top
decade's run V), hold by hold at the rates both have. Prints a Markdown table: per run and rate
the changed setting, tau<d>/sigma, S, a/b - 1 and the foam rate over the wall rate, each with its
difference from the reference; the share of the walls' power that the post-step stage takes
(power_post_step / power_in: the redistribution's share) and the budget's closure; and whether
the run held to the end of its protocol or where it stopped (the guard's last error line in its
sweep.log, and the time the sweep reached).

  region_d_causes.py [--results workflow/results/region_d_causes]
                     [--reference workflow/results/top_decade:V]
"""
import argparse
import json
import os
import re
import sys

from study_csv import MissingSeries, derived, read_csv
from dysmal.analysis import _f  # noqa: E402  (study_csv puts python/ on the path)


TRANSIENT = 0.25  # s: the studies' transient, left out of every hold's means


def load(run_dir):
    path = os.path.join(run_dir, "summary.csv")
    return read_csv(path) if os.path.exists(path) else None


def setting(run_dir):
    """The run's changed setting, from its pipeline's description (make_pipeline.py appends
    "[sweep_set_for.NAME: path = value, ...]"), or its preset."""
    try:
        with open(os.path.join(run_dir, "pipeline.json")) as f:
            p = json.load(f)
    except (OSError, ValueError):
        return "?"
    m = re.search(r"\[sweep_set_for\.[^:]+: ([^\]]+)\]", p.get("description", ""))
    if m:
        return m.group(1)
    return f"preset {p['preset']}" if p.get("preset") else "the run's own"


def stop_line(run_dir):
    """(the time the sweep reached, or where its last error line says it stopped; that line) from
    sweep.log; (None, None) without one."""
    path = os.path.join(run_dir, "sweep.log")
    if not os.path.exists(path):
        return None, None
    reached, error, stopped_at = None, None, None
    with open(path, errors="replace") as f:
        for line in f:
            m = re.search(r"\bt = ([0-9.eE+-]+) s", line)
            if "[error]" in line or "[critical]" in line:
                # the guard's finding, not its guess at the cause nor where the last state went
                error = line.split("] ", 2)[-1].strip().split(" Likely cause")[0]
                stopped_at = float(m.group(1)) if m else None
            elif m:
                reached = float(m.group(1))
    if error is not None and stopped_at is not None:  # a retry resumes before the stop and stops there again
        return stopped_at, error
    return reached, error


def window_means(run_dir, t0, t1):
    """A stopped run's means over (t0, t1]: wall stress (Pa), S and a/b - 1, from its series while
    they are there, else from its derived.json.gz; None if neither."""
    def compute():
        def mean(name, col):
            v = [float(r[col]) for r in read_csv(os.path.join(run_dir, name)) if t0 < float(r["time"]) <= t1]
            return sum(v) / len(v) if v else float("nan")
        return {"stress": mean("wall_stress.csv", "stress_mean"), "S": mean("deformation.csv", "nematic_order"),
                "deformation": mean("deformation.csv", "deformation")}
    try:
        return derived(run_dir, f"region_d_causes.window t0={t0!r} t1={t1!r}", ["wall_stress.csv", "deformation.csv"],
                       compute)
    except MissingSeries:
        return None


def pct(a, b):
    return f"{(a / b - 1) * 100:+.1f} %" if b else "-"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--results", default="workflow/results/region_d_causes")
    ap.add_argument("--reference", default="workflow/results/top_decade:V", metavar="RESULTS:RUN")
    a = ap.parse_args()
    ref_results, ref_run = a.reference.rsplit(":", 1)
    ref = load(os.path.join(ref_results, f"run_{ref_run}"))
    if ref is None:
        sys.exit(f"error: --reference {a.reference}: no run_{ref_run}/summary.csv there")
    if not os.path.isdir(a.results):
        sys.exit(f"error: --results {a.results}: no such folder")
    by_rate = {round(_f(r, "wall_shear_rate"), 6): r for r in ref}
    runs = sorted(d[4:] for d in os.listdir(a.results) if d.startswith("run_") and os.path.isdir(os.path.join(a.results, d)))
    print(f"## The causes study against {ref_results}/run_{ref_run}, hold by hold\n")
    print("(Each cell: the run's value, then its difference from the reference at the same wall rate; "
          "post-step share = power_post_step / power_in.)\n")
    print("| run | setting | wall rate (1/s) | tau<d>/sigma | S | a/b - 1 | foam / wall rate | post-step share (reference) | "
          "budget closure |")
    print("|---|---|---|---|---|---|---|---|---|")
    ends = []
    for run in runs:
        d = os.path.join(a.results, f"run_{run}")
        rows = load(d) or []
        what = setting(d)
        for r in rows:
            w = _f(r, "wall_shear_rate")
            b = by_rate.get(round(w, 6))
            if b is None:
                print(f"| {run} | {what} | {w:.4g} | {_f(r, 'stress_dimless'):.3f} | | | | | |")
                continue
            share, bshare = (_f(x, "power_post_step") / _f(x, "power_in") for x in (r, b))
            ratio, bratio = (_f(x, "foam_shear_rate") / _f(x, "wall_shear_rate") for x in (r, b))
            print(f"| {run} | {what} | {w:.4g} | {_f(r, 'stress_dimless'):.3f} ({pct(_f(r, 'stress_dimless'), _f(b, 'stress_dimless'))}) | "
                  f"{_f(r, 'nematic_order'):.3f} ({_f(r, 'nematic_order') - _f(b, 'nematic_order'):+.3f}) | "
                  f"{_f(r, 'deformation'):.3f} ({pct(_f(r, 'deformation'), _f(b, 'deformation'))}) | "
                  f"{ratio:.3f} ({ratio - bratio:+.3f}) | {share:+.3f} ({bshare:+.3f}) | {_f(r, 'budget_closure'):.3f} |")
        reached, error = stop_line(d)
        finished = any(os.path.exists(os.path.join(d, n)) for n in ("final_state.json", "final_state.json.gz"))
        if not finished and error and reached and reached > TRANSIENT and not rows:
            # stopped in its first hold: its means from the transient to the stop, beside the
            # reference's whole-hold values (another window: the reference's series are not kept)
            first = ref[0]
            m = window_means(d, TRANSIENT, reached)
            if m:
                scale = _f(first, "stress_dimless") / _f(first, "shear_stress")
                print(f"| {run} | {what} | {_f(first, 'wall_shear_rate'):.4g} (t = {TRANSIENT:g}-{reached:g} s, "
                      f"before the stop) | {m['stress'] * scale:.3f} ({pct(m['stress'] * scale, _f(first, 'stress_dimless'))}) | "
                      f"{m['S']:.3f} ({m['S'] - _f(first, 'nematic_order'):+.3f}) | "
                      f"{m['deformation']:.3f} ({pct(m['deformation'], _f(first, 'deformation'))}) | | | |")
        ends.append((run, what, len(rows), finished, reached, error))
    print("\n| run | setting | holds done | to the end | where it stopped |")
    print("|---|---|---|---|---|")
    for run, what, n, finished, reached, error in ends:
        at = f"t = {reached:g} s" if reached is not None else "at an unknown time"
        where = "" if finished else (f"{at}: {error}" if error else
                                     f"under way (t = {reached:g} s)" if reached is not None else "not started")
        print(f"| {run} | {what} | {n} | {'yes' if finished else 'no'} | {where} |")


if __name__ == "__main__":
    main()
