#!/usr/bin/python3
"""dysmal-run's checkpoints (output.checkpoint_every) and --resume: a run split by --stop-at-step,
a run killed with SIGKILL after its first checkpoint and a run stopped by SIGTERM (exit 75, a
checkpoint at the step reached) must each, once resumed to the end, leave every file that the
uninterrupted run wrote byte-identical (pipeline.json, which records the output folder, and the
checkpoints excepted). A finished run and a folder without a checkpoint are refused (exit 2).
With --renumber the foam starts with its bubbles' numbers scrambled and a `renumber` post-step
(every 2000 steps) makes each thread's block a band of heights again, so the splits fall
between renumberings; on 2 threads the straight run's final state must then have no bubble of
the first block a diameter or more above the second block's lowest (the scrambled start has some).

  tests/run_resume.py DYSMAL_RUN WORK_DIR [--threads N] [--renumber]
"""
import argparse
import filecmp
import json
import os
import shutil
import subprocess
import sys
import time

PIPELINE = {
    # The tiny sweep's relaxed foam (tests/tiny_sweep.py), sheared by walls at +-5 cm/s.
    "scene": {"box": {"periodic_x": True, "length_x": 8e-3, "walls": True, "height_y": 6e-3,
                      "wall_velocity": [-0.05, 0.05]},
              "state": os.path.join(os.path.dirname(os.path.abspath(__file__)), "fixtures",
                                    "checkpoint_format1", "run", "relaxed_state.json")},
    "forces": [{"type": "surface_tension"}, {"type": "ideal_gas_pressure"},
               {"type": "segment_contact"}, {"type": "wall_contact"}],
    "integrator": {"type": "euler", "dt": 1e-6},
    "post_step": [{"type": "redistribute", "rate": 2e4, "max_step": 1e-6, "every": 2}],
    "observables": [{"type": "energy", "every": 100}, {"type": "bubble_shape", "every": 500},
                    {"type": "contacts", "every": 100}, {"type": "wall_stress", "every": 100},
                    {"type": "snapshots", "every": 5000}],
    "run": {"steps": 60000},
    "output": {"checkpoint_every": 0.002},
}
SKIP = {"pipeline.json", "checkpoint.dat", "checkpoint.prev.dat", ".dysmal.lock"}


def files(root):
    out = set()
    for d, _, names in os.walk(root):
        out |= {os.path.relpath(os.path.join(d, n), root) for n in names if n not in SKIP}
    return out


def compare(a, b, what):
    fa, fb = files(a), files(b)
    differ = sorted(f for f in fa & fb
                    if not filecmp.cmp(os.path.join(a, f), os.path.join(b, f), shallow=False))
    if fa != fb or differ:
        return [f"{what}: only there {sorted(fb - fa)}, missing {sorted(fa - fb)}, differ {differ}"]
    return []


def run(cmd):
    return subprocess.run(cmd, capture_output=True, text=True)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("exe")
    ap.add_argument("work")
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--renumber", action="store_true")
    a = ap.parse_args()
    shutil.rmtree(a.work, ignore_errors=True)
    os.makedirs(a.work)
    cfg = os.path.join(a.work, "pipeline.json")
    pipeline = json.loads(json.dumps(PIPELINE))
    if a.renumber:
        with open(pipeline["scene"]["state"]) as f:
            state = json.load(f)
        n = len(state["bubbles"])
        state["bubbles"] = [state["bubbles"][(7 * k + 3) % n] for k in range(n)]  # 7 and n coprime
        assert len({(7 * k + 3) % n for k in range(n)}) == n
        pipeline["scene"]["state"] = os.path.join(a.work, "scrambled_state.json")
        with open(pipeline["scene"]["state"], "w") as f:
            json.dump(state, f)
        pipeline["post_step"].append({"type": "renumber", "every": 2, "interval": 2000})
        pipeline["observables"] = [o for o in pipeline["observables"] if o["type"] != "bubble_shape"]
    with open(cfg, "w") as f:
        json.dump(pipeline, f)
    base = [a.exe, "--threads", str(a.threads)]
    failures = []
    straight = os.path.join(a.work, "straight")
    t0 = time.time()
    r = run(base + ["--config", cfg, "--out", straight])
    seconds = time.time() - t0
    if r.returncode != 0:
        print(f"run_resume: the straight run failed:\n{r.stderr}", file=sys.stderr)
        return 1

    # Split twice by --stop-at-step (one stop off the checkpoint grid, one on it).
    split = os.path.join(a.work, "split")
    for cmd in (base + ["--config", cfg, "--out", split, "--stop-at-step", "13001"],
                base + ["--resume", split, "--stop-at-step", "40000"], base + ["--resume", split]):
        r = run(cmd)
        if r.returncode != 0:
            failures.append(f"{' '.join(cmd)} exited {r.returncode}: {r.stderr.strip()[-300:]}")
    failures += compare(straight, split, "stop-at-step and resume")
    r = run(base + ["--resume", split])
    if r.returncode != 2 or "nothing to resume" not in r.stderr:
        failures.append(f"a finished run's --resume exited {r.returncode}, not 2 with 'nothing to "
                        f"resume': {r.stderr.strip()[-200:]}")

    # SIGKILL at 40-80 % of the straight run's time (past the first checkpoint), then SIGTERM.
    for sig, name, at in ((9, "SIGKILL", 0.4), (15, "SIGTERM", 0.6)):
        d = os.path.join(a.work, name)
        p = subprocess.Popen(base + ["--config", cfg, "--out", d], stdout=subprocess.DEVNULL,
                             stderr=subprocess.PIPE, text=True)
        time.sleep(max(0.05, at * seconds))
        p.send_signal(sig)
        err = p.communicate()[1]
        if p.returncode == 0:
            failures.append(f"{name}: the run had finished before the signal ({seconds:.2f} s)")
            continue
        if sig == 15 and p.returncode != 75:
            failures.append(f"SIGTERM: exit {p.returncode}, not 75: {err.strip()[-200:]}")
        if not os.path.exists(os.path.join(d, "checkpoint.dat")):
            failures.append(f"{name}: no checkpoint after {at * seconds:.2f} s")
            continue
        r = run(base + ["--resume", d])
        if r.returncode != 0:
            failures.append(f"{name}: resume exited {r.returncode}: {r.stderr.strip()[-300:]}")
        failures += compare(straight, d, f"{name} and resume")

    empty = os.path.join(a.work, "empty")
    os.makedirs(empty)
    shutil.copy(os.path.join(straight, "pipeline.json"), empty)
    r = run(base + ["--resume", empty])
    if r.returncode != 2 or "no checkpoint" not in r.stderr:
        failures.append(f"a folder without a checkpoint: exit {r.returncode}: {r.stderr[-200:]}")
    if a.renumber:
        def misplaced(path):  # first-half bubbles above the second half's lowest by a diameter or more
            with open(path) as f:
                bubbles = json.load(f)["bubbles"]
            d = sum(2 * b["nominal_radius"] for b in bubbles) / len(bubbles)
            y = [sum(b["y"]) / len(b["y"]) for b in bubbles]
            h = len(y) // 2
            return sum(v > min(y[h:]) + d for v in y[:h])
        start, end = misplaced(pipeline["scene"]["state"]), misplaced(os.path.join(straight, "final_state.json"))
        if a.threads > 1 and (start == 0 or end != 0):
            failures.append(f"--renumber: the first thread's block held {start} bubbles a diameter or more "
                            f"above the second's at the start and {end} at the end (want > 0, then 0)")
    if failures:
        print("\n".join(failures), file=sys.stderr)
        return 1
    print(f"run_resume: split, SIGKILL and SIGTERM runs resumed to the straight run's "
          f"{len(files(straight))} files at {a.threads} thread(s) ({seconds:.2f} s a run)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
