#!/usr/bin/python3
"""Stops a study's running sweeps so that they can be committed and resumed (docs/study.md,
"Pausing a study").

  pause_runs.py RESULTS [RESULTS ...] [--timeout SECONDS] [--dry-run]

For every process of `shear` or `dysmal-run` whose --out or --resume folder lies in one of the
RESULTS folders:
  1. each snakemake above it is killed with SIGKILL first, so that it neither removes the run's
     outputs as a failed job's nor starts the next job (it would, on the run's exit 75);
  2. the run gets SIGTERM and writes a checkpoint at the step it reached (exit 75, docs/shear.md);
     this waits for it to end (at most --timeout seconds, default 300);
  3. workflow/scripts/pack_checkpoints.py packs each unfinished run's checkpoint of RESULTS.
Processes outside RESULTS are left alone. It prints what it did and the commands that commit
the pause. --dry-run prints the processes it would stop and stops none.
Exit 0 when every run stopped and wrote its checkpoint; 1 otherwise (a run still alive past the
timeout, or one that ended without a new checkpoint), naming it.
"""
import argparse
import json
import os
import signal
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
PROGRAMS = ("shear", "dysmal-run")


def cmdline(pid):
    try:
        with open(f"/proc/{pid}/cmdline", "rb") as f:
            return [a.decode(errors="replace") for a in f.read().split(b"\0") if a]
    except OSError:
        return []


def parent(pid):
    try:
        with open(f"/proc/{pid}/stat") as f:
            return int(f.read().rsplit(")", 1)[1].split()[1])
    except (OSError, IndexError, ValueError):
        return 0


def alive(pid):
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:
        return False


def run_folder(args, cwd):
    """The --out or --resume folder of a run's command line, as a real path; None if neither."""
    for i, a in enumerate(args[:-1]):
        if a in ("--out", "--resume"):
            return os.path.realpath(os.path.join(cwd, args[i + 1]))
    return None


def inside(path, folder):
    return path == folder or path.startswith(folder.rstrip("/") + "/")


def find_runs(results):
    """(pid, run folder, [snakemake pids above it]) of every run writing into one of results."""
    runs = []
    for name in os.listdir("/proc"):
        if not name.isdigit():
            continue
        pid = int(name)
        args = cmdline(pid)
        if not args or os.path.basename(args[0]) not in PROGRAMS:
            continue
        try:
            cwd = os.readlink(f"/proc/{pid}/cwd")
        except OSError:
            continue
        folder = run_folder(args, cwd)
        if folder is None or not any(inside(folder, r) for r in results):
            continue
        above, p = [], parent(pid)
        while p > 1:
            if any("snakemake" in os.path.basename(a) for a in cmdline(p)[:2]):
                above.append(p)
            p = parent(p)
        runs.append((pid, folder, above))
    return sorted(runs)


def checkpoint_step(folder):
    path = os.path.join(folder, "checkpoint.dat")
    try:
        with open(path, "rb") as f:
            f.readline()
            return json.loads(f.read())["state"]["step"]
    except (OSError, ValueError, KeyError):
        return None


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("results", nargs="+")
    ap.add_argument("--timeout", type=float, default=300)
    ap.add_argument("--dry-run", action="store_true")
    a = ap.parse_args(argv)
    results = []
    for r in a.results:
        if not os.path.isdir(r):
            print(f"pause_runs.py: error: {r}: no such results folder", file=sys.stderr)
            return 2
        results.append(os.path.realpath(r))
    runs = find_runs(results)
    if not runs:
        print("no running sweep writes into " + ", ".join(a.results))
    for pid, folder, above in runs:
        print(f"run {pid} in {os.path.relpath(folder)}" + (f", under snakemake {above}" if above else ""))
    if a.dry_run:
        return 0
    before = {folder: os.path.getmtime(os.path.join(folder, "checkpoint.dat"))
              if os.path.exists(os.path.join(folder, "checkpoint.dat")) else None
              for _, folder, _ in runs}
    for p in sorted({s for _, _, above in runs for s in above}):
        try:
            os.kill(p, signal.SIGKILL)
            print(f"snakemake {p}: SIGKILL")
        except ProcessLookupError:
            pass
    for pid, _, _ in runs:
        try:
            os.kill(pid, signal.SIGTERM)
        except ProcessLookupError:
            pass
    deadline = time.monotonic() + a.timeout
    while any(alive(pid) for pid, _, _ in runs) and time.monotonic() < deadline:
        time.sleep(0.2)
    failed = False
    for pid, folder, _ in runs:
        if alive(pid):
            print(f"pause_runs.py: error: run {pid} in {folder} still runs after {a.timeout:g} s",
                  file=sys.stderr)
            failed = True
            continue
        path = os.path.join(folder, "checkpoint.dat")
        fresh = os.path.exists(path) and (before[folder] is None or os.path.getmtime(path) > before[folder])
        if fresh:
            print(f"run {pid}: stopped; checkpoint at step {checkpoint_step(folder)}")
        else:
            print(f"pause_runs.py: error: run {pid} in {folder} ended without a new checkpoint "
                  "(see its log); its last checkpoint, if any, is what a resume starts from",
                  file=sys.stderr)
            failed = True
    pack = subprocess.run([sys.executable, os.path.join(HERE, "pack_checkpoints.py")] + a.results)
    failed |= pack.returncode != 0
    print("to commit the pause:\n  git add " + " ".join(a.results) +
          "\n  (cd build && ctest -R policy)\n  git commit")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
