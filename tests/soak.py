#!/usr/bin/python3
"""The soak (docs/shear.md, "Interruptions"): a shear run interrupted again and again, as a
cluster does to a study, by four kinds of interruption at seeded random moments, and resumed the
way workflow/scripts/sweep.sh does (from its checkpoint, or from the start with --overwrite when
it has none yet), until it finishes; then every file it wrote must be byte-identical to an
uninterrupted run's.

The kinds:
  term        SIGTERM (a scheduler's time limit): the run must exit 75 with a checkpoint;
  kill        SIGKILL at a random moment;
  kill_ckpt   SIGKILL inside a checkpoint write, after its temporary file is written and before
              the rename (the DYSMAL_TEST_CHECKPOINT_PAUSE hook holds it there);
  disk_full   the output folder's filesystem filled (a small tmpfs of its own, mounted for the
              test; root only, otherwise this kind is left out and the summary says so): the
              run must stop with the system's reason, leaving its last checkpoint whole.

  soak.py SHEAR WORKDIR [--interruptions 20] [--seed 1]

Prints how many interruptions of each kind it made and exits 1 if a file differs, if a run
ended in a way its kind does not allow, or if fewer interruptions than asked were made.
"""
import argparse
import filecmp
import json
import os
import random
import shutil
import signal
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from kill_resume import CONFIG  # noqa: E402  (the crash test's tiny sweep with redistribution)


def files_of(d):
    out = []
    for root, _, names in os.walk(d):
        for n in names:
            rel = os.path.relpath(os.path.join(root, n), d)
            if rel in ("pipeline.json", ".dysmal.lock") or rel.endswith(".tmp"):
                continue  # the pipeline names the folder; the lock is empty
            out.append(rel)
    return sorted(out)


def mount_tmpfs(path, size_mb):
    os.makedirs(path, exist_ok=True)
    if os.geteuid() != 0:
        return False
    return subprocess.run(["mount", "-t", "tmpfs", "-o", f"size={size_mb}m", "tmpfs", path],
                          capture_output=True).returncode == 0


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("shear")
    ap.add_argument("work")
    ap.add_argument("--interruptions", type=int, default=20)
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args()
    work = os.path.abspath(a.work)
    for sub in ("fs",):
        subprocess.run(["umount", os.path.join(work, sub)], capture_output=True)
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    cfg = json.loads(json.dumps(CONFIG))
    cfg["protocol"]["hold"] = 0.5  # 1e6 steps in all: room for the interruptions
    cfg_path = os.path.join(work, "soak.json")
    json.dump(cfg, open(cfg_path, "w"))

    ref = os.path.join(work, "reference")
    t0 = time.time()
    r = subprocess.run([a.shear, "--config", cfg_path, "--out", ref, "--threads", "1"], capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"soak.py: the uninterrupted run failed: {r.stderr[-500:]}")
    length = time.time() - t0
    print(f"uninterrupted run: {length:.1f} s")

    fs_dir = os.path.join(work, "fs")
    have_tmpfs = mount_tmpfs(fs_dir, 64)
    out = os.path.join(fs_dir, "run")
    kinds = ["term", "kill", "kill_ckpt"] + (["disk_full"] if have_tmpfs else [])
    rng = random.Random(a.seed)
    counts = {k: 0 for k in kinds}
    problems = []
    marker = os.path.join(work, "in_checkpoint")
    rounds = 0
    try:
        # Rounds until enough interruptions are made: each round is one run interrupted until it
        # finishes, then compared with the reference (a fast machine can finish a round early).
        while sum(counts.values()) < a.interruptions and rounds < 5 and not problems:
            rounds += 1
            shutil.rmtree(out, ignore_errors=True)
            finished, tries = False, 0
            while not finished and tries < 10 * a.interruptions:
                tries += 1
                have_ckpt = os.path.exists(os.path.join(out, "checkpoint.dat"))
                cmd = [a.shear, "--resume", out, "--threads", "1"] if have_ckpt else \
                    [a.shear, "--config", cfg_path, "--out", out, "--overwrite", "--threads", "1"]
                done_enough = sum(counts.values()) >= a.interruptions
                kind = None if done_enough else rng.choice(kinds)
                env = dict(os.environ)
                if kind == "kill_ckpt":
                    env["DYSMAL_TEST_CHECKPOINT_PAUSE"] = f"5:{marker}"
                filler = None
                if kind == "disk_full":
                    # fill the filesystem but for a few kB: the next checkpoint cannot be written
                    st = os.statvfs(fs_dir)
                    filler = os.path.join(fs_dir, "filler")
                    with open(filler, "wb") as f:
                        f.write(b"\0" * max(0, st.f_bavail * st.f_frsize - 16384))
                p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, env=env)
                if kind in ("term", "kill"):
                    time.sleep(rng.uniform(0.02, 0.3) * max(length, 1.0) / 6)
                    if p.poll() is None:
                        p.send_signal(signal.SIGTERM if kind == "term" else signal.SIGKILL)
                elif kind == "kill_ckpt":
                    t1 = time.time()
                    while not os.path.exists(marker) and p.poll() is None and time.time() - t1 < 60:
                        time.sleep(0.01)
                    if p.poll() is None:
                        p.send_signal(signal.SIGKILL)
                err = p.communicate()[1]
                if filler:
                    os.remove(filler)
                if os.path.exists(marker):
                    os.remove(marker)
                rc = p.returncode
                finished = rc == 0
                if kind is None or rc == 0:
                    continue  # no interruption, or it finished before one
                counts[kind] += 1
                expected = {"term": (75,), "kill": (-9,), "kill_ckpt": (-9,), "disk_full": (1,)}[kind]
                if rc not in expected:
                    problems.append(f"{kind}: exit {rc}, expected {expected}: {err.strip()[-300:]}")
                if kind == "disk_full" and "No space left on device" not in err:
                    problems.append(f"disk_full: the run did not name the reason: {err.strip()[-300:]}")
            if not finished:
                problems.append(f"round {rounds}: the run never finished in {tries} tries")
                break
            a_files, b_files = files_of(ref), files_of(out)
            if a_files != b_files:
                problems.append(f"round {rounds}: only in the reference {sorted(set(a_files) - set(b_files))}, "
                                f"only in the soaked run {sorted(set(b_files) - set(a_files))}")
                break
            differ = [f for f in a_files if not filecmp.cmp(os.path.join(ref, f), os.path.join(out, f), shallow=False)]
            if differ:
                problems.append(f"round {rounds}: {len(differ)} of {len(a_files)} files differ: {differ[:5]}")
            else:
                print(f"round {rounds}: after {sum(counts.values())} interruptions so far, all {len(a_files)} "
                      f"files byte-identical to the uninterrupted run's")
    finally:
        if have_tmpfs:
            subprocess.run(["umount", fs_dir], capture_output=True)
    total = sum(counts.values())
    print(f"interruptions: {total} ({', '.join(f'{k} {v}' for k, v in counts.items())})"
          + ("" if have_tmpfs else "; disk_full left out: no tmpfs could be mounted (not root)"))
    if total < a.interruptions:
        problems.append(f"only {total} interruptions of the {a.interruptions} asked")
    for pr in problems:
        print(f"FAIL: {pr}")
    if problems:
        sys.exit(1)
    shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
