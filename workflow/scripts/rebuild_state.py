#!/usr/bin/python3
"""Rebuilds a committed run's state at the end of one of its holds from the git history, exactly.

A finished study keeps no checkpoints (docs/study.md, "What is kept"), but the history keeps
those it committed on its way. This takes the one at COMMIT, puts it beside the run's pipeline
and the outputs it had written by then (all from the same commit) in a new folder, resumes it
with the engine (`shear --resume`) and stops at the end of hold N (`--stop-at-step`), then checks
that the resumed holds' summary rows are the study's own, digit for digit (the same pipeline
hash, the same build's bits: a build is bit-identical to itself, docs/performance.md; another
engine may differ, and then this says so and exits 1). The state there is written as
OUT/state_hold_N.json (dysmal-state-1, with the forces and masses the run would go on from):
a new pipeline starts from it with scene.state (the lower decade from the end of 11.6 1/s,
docs/study.md).

  rebuild_state.py --results workflow/results/top_decade --run IV --commit 850d9d2 --hold 11 --out OUT
                   [--shear build/shear] [--threads 1] [--dry-run] [--continue]

A rebuild stopped by a signal (exit 75) or by the end of a session keeps its checkpoint in OUT;
the same command with --continue goes on from it (OUT as it was left: its series, its summary),
and with --continue on a rebuild that has reached the hold's end it only checks it. --keep DIR
puts the checked state, gzipped, in DIR/state_RUN.json.gz (the lower decade's start/) and records
it in DIR/manifest.json: the commit and checkpoint it was rebuilt from, the engine commits of the
rebuild's log (OUT/rebuild.log) and what was checked.

--hold counts from 1 (the top-decade study's 11th hold is 11.6 1/s). The checkpoint must lie
before that hold's end. The pipeline's own starting state (scene.state, e.g. ../relax_IV/...) is
put where it points from OUT (the study's kept relaxed state, or the checkpoint's state: a
resume loads it before the checkpoint replaces it), so give OUT a folder of its own, e.g.
rebuild/run_IV. Compute: the simulated time from the checkpoint to the hold's end, at
the run's own settings (about 2900 steps/s on one quiet core of this machine for 9600 nodes).
"""
import argparse
import csv
import gzip
import hashlib
import io
import json
import os
import subprocess
import sys


def fail(msg):
    sys.exit(f"rebuild_state.py: error: {msg}")


def git_show(commit, path):
    p = subprocess.run(["git", "show", f"{commit}:{path}"], capture_output=True)
    if p.returncode != 0:
        fail(f"{commit}:{path}: {p.stderr.decode().strip()}")
    return p.stdout


def git_files(commit, folder):
    p = subprocess.run(["git", "ls-tree", "-r", "--name-only", commit, "--", folder + "/"], capture_output=True,
                       text=True)
    if p.returncode != 0:
        fail(f"{commit}: {p.stderr.strip()}")
    return [n for n in p.stdout.splitlines() if n]


def summary_rows(text):
    return list(csv.DictReader(line for line in io.StringIO(text) if not line.startswith("#")))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--results", required=True, help="the study's results folder, as committed")
    ap.add_argument("--run", required=True, help="the run's name (run_NAME)")
    ap.add_argument("--commit", required=True, help="a commit whose tree holds the run's checkpoint")
    ap.add_argument("--hold", type=int, required=True, help="stop at the end of this hold (from 1)")
    ap.add_argument("--out", required=True, help="a new folder")
    ap.add_argument("--shear", default="build/shear")
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--dry-run", action="store_true", help="set the folder up and print the command only")
    ap.add_argument("--keep", help="a folder (e.g. the next study's start/) to keep the state in, gzipped, "
                    "with its record in the folder's manifest.json")
    ap.add_argument("--continue", dest="cont", action="store_true",
                    help="go on with a rebuild that stopped (OUT holds its checkpoint, from this script)")
    a = ap.parse_args()
    run_path = f"{a.results.rstrip('/')}/run_{a.run}"
    if a.cont:
        if not os.path.exists(os.path.join(a.out, "checkpoint.dat")):
            fail(f"--continue: {a.out} holds no checkpoint.dat")
    elif os.path.exists(a.out) and os.listdir(a.out):
        fail(f"{a.out} exists and is not empty (a rebuild that stopped goes on with --continue)")
    pipe = json.loads(git_show(a.commit, f"{run_path}/pipeline.json"))
    with open(f"{run_path}/summary.csv") as f:
        study_text = f.read()
    study_rows = summary_rows(study_text)
    proto = pipe["protocol"]
    holds = proto.get("holds")
    if not isinstance(holds, list) or not 1 <= a.hold <= len(holds):
        fail(f"{run_path}/pipeline.json: --hold {a.hold} is not one of its {len(holds or [])} holds")
    if a.hold > len(study_rows):
        fail(f"{run_path}/summary.csv has {len(study_rows)} holds, not {a.hold}")
    dt = pipe["integrator"]["dt"]
    end_time = float(study_rows[a.hold - 1]["hold_end_time"])
    stop = round(end_time / dt)
    # the run's folder as it was at COMMIT: every file git held there (checkpoint, series, summary)
    files = git_files(a.commit, run_path)
    if f"{run_path}/checkpoint.dat" not in files:
        fail(f"{a.commit} holds no {run_path}/checkpoint.dat")
    os.makedirs(a.out, exist_ok=True)
    for name in [] if a.cont else files:
        rel = os.path.relpath(name, run_path)
        dest = os.path.join(a.out, rel)
        os.makedirs(os.path.dirname(dest), exist_ok=True)
        with open(dest, "wb") as f:
            f.write(git_show(a.commit, name))
    ckpt = open(os.path.join(a.out, "checkpoint.dat"), "rb").read()
    state = json.loads(ckpt[ckpt.index(b"\n") + 1:])
    # the step of the history's checkpoint the rebuild starts from (OUT's, unless --continue)
    if a.cont:
        committed = git_show(a.commit, f"{run_path}/checkpoint.dat")
        state_origin = json.loads(committed[committed.index(b"\n") + 1:])["state"]["step"]
    else:
        state_origin = state["state"]["step"]
    # The pipeline names its starting state (scene.state, relative to the run folder); a resume
    # loads it before the checkpoint replaces it, so it must be there: the study's kept relaxed
    # state where it has one, else the checkpoint's own state (the same bubbles and nodes).
    start = pipe.get("scene", {}).get("state")
    if start:
        dest = os.path.normpath(os.path.join(a.out, start))
        if not os.path.exists(dest):
            kept = os.path.normpath(os.path.join(run_path, start))
            os.makedirs(os.path.dirname(dest), exist_ok=True)
            source = "the study's relaxed state" if os.path.exists(kept) else "the checkpoint's state"
            with open(dest, "w") as f:
                if os.path.exists(kept):
                    f.write(open(kept).read())
                else:
                    json.dump(state["state"], f)
            print(f"rebuild_state.py: the pipeline's scene.state {start}: {dest} ({source})")
    if state["pipeline_hash"] not in study_text.splitlines()[0]:
        fail(f"the checkpoint's pipeline hash {state['pipeline_hash']} is not the study's summary's")
    at = state["state"]["step"]
    if at > stop or (at == stop and not a.cont):
        fail(f"the checkpoint is at step {at}, not before hold {a.hold}'s end (step {stop})")
    cmd = [a.shear, "--resume", a.out, "--threads", str(a.threads), "--stop-at-step", str(stop)]
    log_path = os.path.join(a.out, "rebuild.log")
    if at < stop:
        origin = f"its checkpoint in {a.out}" if a.cont else f"commit {a.commit}"
        print(f"rebuild_state.py: run_{a.run} from step {at} (t = {state['state']['time']:.6g} s, {origin}) to "
              f"step {stop} (the end of hold {a.hold}, t = {end_time:.6g} s): {(stop - at) * dt:.4g} s simulated")
        print(" ".join(cmd))
        if a.dry_run:
            return
        # the engine's log, also kept in OUT/rebuild.log (it names the engine's commit: --keep records it)
        with open(log_path, "a") as log:
            log.write(f"# {' '.join(cmd)}\n")
            log.flush()
            p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
            for line in p.stdout:
                sys.stdout.write(line)
                log.write(line)
            p.wait()
        if p.returncode == 75:
            print("rebuild_state.py: stopped at a checkpoint; the same command with --continue goes on")
            sys.exit(75)
        if p.returncode != 0:
            fail(f"shear exited {p.returncode}")
    else:
        print(f"rebuild_state.py: run_{a.run}'s checkpoint in {a.out} is at hold {a.hold}'s end already: checking it")
    with open(os.path.join(a.out, "summary.csv")) as f:
        got = summary_rows(f.read())
    if len(got) < a.hold:
        fail(f"the resumed run's summary has {len(got)} holds, not {a.hold}")
    differ = [(i + 1, k) for i in range(a.hold) for k in study_rows[i]
              if k in got[i] and got[i][k] != study_rows[i][k]]
    if differ:
        print(f"rebuild_state.py: the resumed summary differs from the study's at (hold, column) {differ[:8]}"
              f"{' ...' if len(differ) > 8 else ''}: another engine's bits", file=sys.stderr)
        sys.exit(1)
    ck = open(os.path.join(a.out, "checkpoint.dat"), "rb").read()
    saved = json.loads(ck[ck.index(b"\n") + 1:])
    if saved["state"]["step"] != stop:
        fail(f"the last checkpoint is at step {saved['state']['step']}, not {stop}")
    out_state = os.path.join(a.out, f"state_hold_{a.hold}.json")
    with open(out_state, "w") as f:
        json.dump(saved["state"], f)
    print(f"rebuild_state.py: holds 1-{a.hold} of the summary are the study's to the digit; the state at step "
          f"{stop} is {out_state}")
    snapshot = snapshot_check(run_path, pipe, saved["state"], stop)
    if a.keep:
        keep(a, saved["state"], at_commit=state_origin, stop=stop, end_time=end_time, log_path=log_path,
             snapshot=snapshot)


# The study's hold-end snapshots write positions to about 1e-10 m; a rebuilt state must sit on them.
SNAPSHOT_TOLERANCE = 1e-9


def snapshot_check(run_path, pipe, state, stop):
    """A second, independent check where the study kept a snapshot at the rebuilt step: every node
    of the state against the snapshot's points (x modulo the period). Returns what was found, or
    None without such a snapshot; exits where they differ."""
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "python"))
    from dysmal.io import read_snapshot, series_path
    path = series_path(os.path.join(run_path, "snapshots", f"snap_{stop:010d}.vtp"))
    if path is None:
        return None
    points = read_snapshot(path).points
    xs = [v for b in state["bubbles"] for v in b["x"]]
    ys = [v for b in state["bubbles"] for v in b["y"]]
    period = pipe["scene"]["box"]["length_x"]
    worst = 0.0
    for k, (x, y) in enumerate(zip(xs, ys)):
        dx = points[k][0] - x
        dx -= period * round(dx / period)
        worst = max(worst, abs(dx), abs(points[k][1] - y))
    if worst > SNAPSHOT_TOLERANCE:
        fail(f"the rebuilt state's nodes are up to {worst:.3g} m from the study's snapshot {path}")
    print(f"rebuild_state.py: every node within {worst:.2g} m of the study's snapshot {path}")
    return f"every node within {worst:.2g} m of {path} (the snapshot's precision: {SNAPSHOT_TOLERANCE:g} m)"


def keep(a, state, at_commit, stop, end_time, log_path, snapshot):
    """The state gzipped (mtime 0: the same state gives the same bytes) as KEEP/state_RUN.json.gz,
    and its record in KEEP/manifest.json: where it came from, which engine rebuilt it, and what
    was checked."""
    os.makedirs(a.keep, exist_ok=True)
    text = json.dumps(state).encode()
    path = os.path.join(a.keep, f"state_{a.run}.json.gz")
    with open(path + ".tmp", "wb") as raw, gzip.GzipFile(fileobj=raw, mode="wb", mtime=0) as g:
        g.write(text)
    os.replace(path + ".tmp", path)
    engines = []
    if os.path.exists(log_path):
        with open(log_path, errors="replace") as f:
            for line in f:
                if "engine: dysmal " in line:
                    sha = line.split("engine: dysmal ")[1].split()[0]
                    if sha not in engines:
                        engines.append(sha)
    man_path = os.path.join(a.keep, "manifest.json")
    manifest = {"format": "dysmal-start-states-1", "states": {}}
    if os.path.exists(man_path):
        with open(man_path) as f:
            manifest = json.load(f)
    manifest["states"][a.run] = {
        "state": os.path.basename(path), "text_sha256": hashlib.sha256(text).hexdigest(),
        "study": a.results, "run": f"run_{a.run}", "hold": a.hold, "step": stop, "time": end_time,
        "rebuilt_from": {"commit": a.commit, "checkpoint_step": at_commit},
        "engine_commits": engines,
        "checked": f"holds 1-{a.hold} of the resumed summary.csv equal the study's, every column to the digit"
                   + (f"; {snapshot}" if snapshot else ""),
        "command": f"workflow/scripts/rebuild_state.py --results {a.results} --run {a.run} --commit {a.commit} "
                   f"--hold {a.hold} --out OUT --keep {a.keep}",
    }
    with open(man_path, "w") as f:
        json.dump(manifest, f, indent=1, sort_keys=True)
        f.write("\n")
    print(f"rebuild_state.py: kept as {path} (recorded in {man_path})")


if __name__ == "__main__":
    main()
