#!/usr/bin/python3
"""Memory over a long run (docs/shear.md, "Memory"): the tiny sweep over 12 rates (the crash
test's scene, with redistribution and every observable the study writes; 6e5 steps), its resident
size sampled from /proc every 20 ms. After the first hold (the warm-up: buffers, the neighbour
list, the observables' windows reach their size) the resident size may not grow by more than
BOUND_KB. A leak of a few bytes per step would add several hundred kB over these 5.5e5 steps;
the measured growth is printed.

  memory_growth.py SHEAR WORKDIR
"""
import json
import os
import shutil
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from kill_resume import CONFIG  # noqa: E402

BOUND_KB = 1024  # 1 MB: above the allocator's own ups and downs (measured 0-200 kB), below a leak of 2 B/step


def rss_kb(pid):
    try:
        with open(f"/proc/{pid}/status") as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1])
    except OSError:
        return None
    return None


def main():
    shear, work = sys.argv[1], os.path.abspath(sys.argv[2])
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    cfg = json.loads(json.dumps(CONFIG))
    rates = [40 * 0.8 ** k for k in range(12)]
    cfg["protocol"] = {"rates": rates, "hold": 0.05, "transient": 0.25, "checkpoint_every": 0.01}
    cfg["observables"] += [{"type": "layering", "every": 100, "series_every": 5000},
                           {"type": "swirl", "every": 1000}]
    path = os.path.join(work, "long.json")
    json.dump(cfg, open(path, "w"))
    total = 12 * 0.05
    p = subprocess.Popen([shear, "--config", path, "--out", os.path.join(work, "run"), "--threads", "1"],
                         stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    t0, samples = time.time(), []
    while p.poll() is None:
        r = rss_kb(p.pid)
        if r:
            samples.append((time.time() - t0, r))
        time.sleep(0.02)
    err = p.stderr.read()
    if p.returncode != 0:
        sys.exit(f"memory_growth.py: the run failed (exit {p.returncode}): {err[-400:]}")
    wall = time.time() - t0
    # the first hold's end, by the share of the wall time (the holds are equally long in steps)
    warm = [r for t, r in samples if t <= wall / 12]
    after = [r for t, r in samples if t > wall / 12]
    if not warm or len(after) < 10:
        sys.exit(f"memory_growth.py: too few samples ({len(samples)} over {wall:.1f} s)")
    base, top, end = warm[-1], max(after), after[-1]
    print(f"{len(rates)} rates, {total:g} s simulated in {wall:.1f} s; resident size {base} kB after the first "
          f"hold, at most {top} kB after it, {end} kB at the end: growth {top - base} kB (bound {BOUND_KB} kB)")
    if top - base > BOUND_KB:
        sys.exit(f"memory_growth.py: the resident size grew by {top - base} kB after the warm-up, over {BOUND_KB} kB")
    shutil.rmtree(work)


if __name__ == "__main__":
    main()
