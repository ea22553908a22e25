#!/usr/bin/python3
"""A study that goes on from other runs' states (the Snakefile's start_state, the lower decade's
way in): the tiny study's run II is swept, its final state gzipped, and a second tiny study
started from it. Checked: the second study ran no relaxation (its log folder has no relax log),
its sweep started from the first's final state (its first hold ends one hold after the first
study's last: the time went on), and its starting state, decompressed, is the first's final state
byte for byte; and join_studies.py puts both summaries in one, refusing a join at a hold the
second study did not go on from. Exit 77 (skip) where snakemake is not installed (scripts/ci-checks.sh slurm
installs it).
  start_state_study.py SHEAR WORKDIR"""
import csv
import gzip
import os
import shutil
import subprocess
import sys
from check_report import finish  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def rows(path):
    with open(path) as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def snakemake(work, *args, target):
    cmd = ["snakemake", "--cores", "1", "--snakefile", os.path.join(ROOT, "workflow", "Snakefile"),
           "--directory", ROOT, "--config", "study=workflow/config/tiny.yaml", "runs=[II]", *args, "--", target]
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"start_state_study.py: {' '.join(cmd)} exited {p.returncode}:\n{p.stdout[-3000:]}\n{p.stderr[-3000:]}")


def main():
    shear, work = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    if shutil.which("snakemake") is None:
        print("skipped: snakemake is not installed")
        sys.exit(77)
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(os.path.join(work, "start"))
    first, second = os.path.join(work, "first"), os.path.join(work, "second")
    snakemake(work, f"results={first}", f"shear={shear}", target=f"{first}/run_II/final_state.json")
    final = os.path.join(first, "run_II", "final_state.json")
    with open(final, "rb") as f, gzip.open(os.path.join(work, "start", "state_II.json.gz"), "wb") as g:
        g.write(f.read())
    # the relaxed state is a temp() output: keep it to compare by asking for it alone first
    snakemake(work, f"results={second}", f"shear={shear}", f"start_state={work}/start/state_{{run}}.json.gz",
              target=f"{second}/relax_II/relaxed_state.json")
    failures = []
    with open(final, "rb") as f, open(os.path.join(second, "relax_II", "relaxed_state.json"), "rb") as g:
        if f.read() != g.read():
            failures.append("the second study's starting state is not the first's final state")
    snakemake(work, f"results={second}", f"shear={shear}", f"start_state={work}/start/state_{{run}}.json.gz",
              target=f"{second}/run_II/final_state.json")
    logs = os.listdir(os.path.join(second, "logs"))
    if any(n.startswith("relax") for n in logs):
        failures.append(f"the second study relaxed its foam (logs: {logs})")
    a, b = rows(os.path.join(first, "run_II", "summary.csv")), rows(os.path.join(second, "run_II", "summary.csv"))
    end_first = float(a[-1]["hold_end_time"])
    hold = float(b[1]["hold_end_time"]) - float(b[0]["hold_end_time"])
    if abs(float(b[0]["hold_end_time"]) - (end_first + hold)) > 1e-6:
        failures.append(f"the second study's first hold ends at {b[0]['hold_end_time']} s, not one hold "
                        f"({hold:.4g} s) after the first study's end ({end_first} s)")
    # One summary over both (workflow/scripts/join_studies.py): both studies' holds, in order; a
    # join at the wrong hold is refused (the second did not go on from there).
    for results in (first, second):
        snakemake(work, f"results={results}", f"shear={shear}",
                  *([f"start_state={work}/start/state_{{run}}.json.gz"] if results == second else []),
                  target=f"{results}/study_summary.csv")
    join = os.path.join(ROOT, "workflow", "scripts", "join_studies.py")
    out = os.path.join(work, "joined.csv")
    p = subprocess.run(["/usr/bin/python3", join, "--first", first, "--holds", str(len(a)), "--then", second,
                        "--out", out], capture_output=True, text=True)
    if p.returncode != 0:
        failures.append(f"join_studies.py failed: {p.stderr.strip()}")
    else:
        joined = rows(out)
        got = [(r["study"], r["wall_shear_rate"]) for r in joined]
        want = [("first", x["wall_shear_rate"]) for x in a] + [("second", x["wall_shear_rate"]) for x in b]
        if got != want:
            failures.append(f"the joined summary's rows {got}, want {want}")
    p = subprocess.run(["/usr/bin/python3", join, "--first", first, "--holds", str(len(a) - 1), "--then", second,
                        "--out", out + ".wrong"], capture_output=True, text=True)
    if p.returncode == 0 or "did not go on from that state" not in p.stderr:
        failures.append(f"a join at the wrong hold was not refused ({p.returncode}: {p.stderr.strip()})")
    finish(failures, f"start_state: the second study went on from t = {end_first} s without a relaxation")


if __name__ == "__main__":
    main()
