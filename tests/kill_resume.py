#!/usr/bin/python3
"""Crash safety of the shear driver's files (issue 12): a real run is killed with SIGKILL at
random moments and resumed from its checkpoint until it finishes; then every file it wrote
(CSVs, snapshots, final state, summary) must be byte-identical to an uninterrupted run's.

A kill before the first checkpoint (during the foam's relaxation) must make --resume refuse
with a message that says to start over; the script then starts over with --overwrite.

With --signal TERM (or INT) the run is stopped politely instead, as SLURM does at a time limit:
once the sweep has begun, the run must exit within a few seconds with status 75, after writing a
checkpoint at the step it reached (the log names the step, which must lie past the last periodic
checkpoint: no work lost), and the resumed runs must still give the uninterrupted run's bytes.

  tests/kill_resume.py SHEAR_EXE WORK_DIR [--threads N] [--kills K] [--seed S] [--signal KILL]

Exit 0 when every file agrees; 1 with the differing files named otherwise. The kill times
are drawn from a seeded generator (printed), but where a kill lands also depends on the
machine's speed: a failure prints the seed and the kill times so that it can be retried.
"""
import argparse
import filecmp
import json
import os
import random
import re
import shutil
import signal
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from tiny_sweep import tiny_sweep  # noqa: E402

CONFIG = tiny_sweep(
    protocol={"hold": 0.15, "checkpoint_every": 0.003},
    observables=[{"type": "wall_stress", "every": 50},
                 {"type": "velocity_profile", "every": 50, "bins": 6},
                 {"type": "deformation", "every": 50},
                 {"type": "health", "every": 100},
                 {"type": "snapshots", "every": 10000}],
    post_step=[{"type": "redistribute", "rate": 2e4, "max_step": 1e-6, "every": 2}])


def run_to_end(cmd):
    r = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    return r.returncode, r.stderr


STOPPED_BY_SIGNAL = 75  # support/AppSupport.h kStoppedBySignal


def start_and_kill(cmd, after, sig=signal.SIGKILL):
    """Starts cmd, sends it sig after `after` seconds; True if it was still running."""
    p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    try:
        p.wait(timeout=after)
        return False, p.returncode, p.stderr.read()
    except subprocess.TimeoutExpired:
        p.send_signal(sig)
        # A polite stop finishes the step and writes one checkpoint: well under SLURM's
        # default 30 s between SIGTERM and SIGKILL even on a loaded machine.
        p.wait(timeout=30)
        return True, p.returncode, p.stderr.read()


def checkpoint_step(run):
    """The step of run/checkpoint.dat, from its JSON payload."""
    with open(os.path.join(run, "checkpoint.dat"), "rb") as f:
        f.readline()
        return json.loads(f.read())["state"]["step"]


def all_files(root):
    out = []
    for d, _, files in os.walk(root):
        for f in files:
            out.append(os.path.relpath(os.path.join(d, f), root))
    return sorted(out)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("shear")
    ap.add_argument("work")
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--kills", type=int, default=4)
    ap.add_argument("--seed", type=int, default=int(time.time()) % 100000)
    ap.add_argument("--signal", choices=["KILL", "TERM", "INT"], default="KILL")
    a = ap.parse_args()
    sig = getattr(signal, "SIG" + a.signal)
    ckpt_steps = round(CONFIG["protocol"]["checkpoint_every"] / CONFIG["integrator"]["dt"])
    polite_stops = 0
    rng = random.Random(a.seed)
    shutil.rmtree(a.work, ignore_errors=True)
    os.makedirs(a.work)
    config = os.path.join(a.work, "tiny.json")
    with open(config, "w") as f:
        json.dump(CONFIG, f, indent=1)
    ref, run = os.path.join(a.work, "ref"), os.path.join(a.work, "killed")
    threads = ["--threads", str(a.threads)]

    t0 = time.monotonic()
    rc, err = run_to_end([a.shear, "--config", config, "--out", ref] + threads)
    if rc != 0:
        print("uninterrupted run failed:\n" + err, file=sys.stderr)
        return 1
    length = time.monotonic() - t0
    print(f"seed {a.seed}; uninterrupted run {length:.2f} s at {a.threads} thread(s)")

    fresh = [a.shear, "--config", config, "--out", run] + threads
    resume = [a.shear, "--resume", run] + threads
    cmd = fresh
    kills = []
    finished = False
    retries = 0
    while len(kills) < a.kills:
        after = rng.uniform(0.05, 0.8) * length
        killed, rc, err = start_and_kill(cmd, after, sig)
        if not killed:
            if rc != 0:
                print(f"run failed before its kill (exit {rc}):\n{err}", file=sys.stderr)
                return 1
            if kills or retries >= 5:
                finished = True
                break
            # The machine got faster than the uninterrupted run: start over, kill sooner.
            retries += 1
            length *= 0.5
            shutil.rmtree(run)
            cmd = fresh
            continue
        kills.append(round(after, 3))
        if sig != signal.SIGKILL and rc == STOPPED_BY_SIGNAL:
            # Stopped during the sweep: its checkpoint is at the step the log names.
            m = re.search(r"stopped by SIG\w+ at step (\d+)", err)
            if not m or checkpoint_step(run) != int(m.group(1)):
                print(f"exit {rc} without a checkpoint at the step it names:\n{err}",
                      file=sys.stderr)
                return 1
            polite_stops += 1
            print(f"stopped at step {m.group(1)} ({int(m.group(1)) % ckpt_steps} steps past the "
                  f"last periodic checkpoint)")
        elif sig != signal.SIGKILL and (rc != -sig or cmd is resume):
            # Before the sweep (the relaxation of a fresh run) the signal's default action ends
            # the process; a resumed run is always in its sweep.
            print(f"{a.signal} gave exit {rc}, neither {STOPPED_BY_SIGNAL} nor the signal's "
                  f"default:\n{err}", file=sys.stderr)
            return 1
        if os.path.exists(os.path.join(run, "checkpoint.dat")):
            cmd = resume
        else:
            # Killed before the first checkpoint: --resume must refuse and say to start over.
            rc, err = run_to_end(resume)
            if rc == 0 or "start over" not in err and "--overwrite" not in err:
                print(f"resume without a checkpoint: exit {rc}, message:\n{err}", file=sys.stderr)
                return 1
            cmd = fresh + ["--overwrite"]
    rc, err = (0, "") if finished else run_to_end(cmd)
    if rc != 0:
        print(f"the last resume failed (exit {rc}):\n{err}", file=sys.stderr)
        return 1
    print(f"killed at {kills} s after each start")
    if not kills:
        print("no kill landed while the run was going: nothing was tested", file=sys.stderr)
        return 1
    if sig != signal.SIGKILL and not polite_stops:
        print(f"no {a.signal} landed during the sweep: the polite stop was not tested",
              file=sys.stderr)
        return 1

    a_files, b_files = all_files(ref), all_files(run)
    bad = []
    if a_files != b_files:
        bad.append(f"file lists differ: only uninterrupted {sorted(set(a_files) - set(b_files))}, "
                   f"only killed {sorted(set(b_files) - set(a_files))}")
    for f in sorted(set(a_files) & set(b_files)):
        if f == "pipeline.json":  # names its own output directory: compare the rest
            pa, pb = (json.load(open(os.path.join(d, f))) for d in (ref, run))
            pa["output"].pop("dir"), pb["output"].pop("dir")
            if pa != pb:
                bad.append(f)
            continue
        if not filecmp.cmp(os.path.join(ref, f), os.path.join(run, f), shallow=False):
            bad.append(f)
    if bad:
        print(f"differ from the uninterrupted run (seed {a.seed}, kills {kills}): {bad}",
              file=sys.stderr)
        return 1
    print(f"{len(a_files)} files byte-identical to the uninterrupted run")
    shutil.rmtree(a.work, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
