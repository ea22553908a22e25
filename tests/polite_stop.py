#!/usr/bin/python3
"""The polite stop in every phase of a shear run, and one run per folder (docs/shear.md).

1. SIGTERM while loading and placing the foam, during the relaxation, and between the relaxation
   and the sweep (raised in the process by the DYSMAL_TEST_SIGNAL_AT hook, so that a phase of
   milliseconds is hit every time): exit 75, the log says what was saved, and only the relaxed
   state is kept once it is written; --relax-only stopped after its state is written exits 0.
2. A real SIGTERM sent from outside during a relaxation that takes seconds (60 bubbles): exit 75.
3. Two runs started at the same moment into one empty folder: one runs to the end, the other is
   refused at once (exit 2), naming the folder and the first one's pid, and writes nothing there.
4. A run killed with SIGKILL leaves no stale lock: --resume continues it at once.
5. protocol.checkpoint_every 0 means no periodic checkpoint, only those at the holds' ends.

  polite_stop.py SHEAR WORKDIR
"""
import copy
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from tiny_sweep import tiny_sweep  # noqa: E402

FAILURES = []


def check(ok, what):
    print(f"{'ok' if ok else 'FAIL'}: {what}")
    if not ok:
        FAILURES.append(what)


def start_then_kill(cmd, ready, then=0.0):
    """Starts cmd, waits for the file `ready` to appear (60 s at most) and `then` seconds more,
    and kills it with SIGKILL; True if it was still running when killed."""
    proc = subprocess.Popen(cmd, stderr=subprocess.DEVNULL, stdout=subprocess.DEVNULL)
    t0 = time.time()
    while not os.path.exists(ready) and time.time() - t0 < 60:
        time.sleep(0.05)
    time.sleep(then)
    alive = proc.poll() is None
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    return alive


def main():
    shear, work = sys.argv[1], os.path.abspath(sys.argv[2])
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    cfg = os.path.join(work, "tiny.json")
    json.dump(tiny_sweep(protocol={"checkpoint_every": 0.002}), open(cfg, "w"))

    expect = {"load": ("while loading", False), "relax": ("during the foam's relaxation", False),
              "relaxed": ("after the foam's relaxation, before the sweep", True)}
    for phase, (words, state_kept) in expect.items():
        out = os.path.join(work, f"phase_{phase}")
        p = subprocess.run([shear, "--config", cfg, "--out", out, "--threads", "1"], capture_output=True,
                           text=True, env=dict(os.environ, DYSMAL_TEST_SIGNAL_AT=phase))
        kept = os.path.exists(os.path.join(out, "relaxed_state.json"))
        check(p.returncode == 75 and f"stopped by SIGTERM {words}" in p.stderr and kept == state_kept
              and not os.path.exists(os.path.join(out, "checkpoint.dat")),
              f"SIGTERM at {phase}: exit {p.returncode}, relaxed state {'kept' if kept else 'not written'}: "
              f"{(p.stderr.strip().splitlines() or [''])[-1][26:]}")
        # and the same command again finishes the run
        if phase == "relax":
            p = subprocess.run([shear, "--config", cfg, "--out", out, "--threads", "1", "--overwrite"],
                               capture_output=True, text=True)
            check(p.returncode == 0, f"after a stop in the relaxation, the run started again finishes (exit {p.returncode})")
    out = os.path.join(work, "relax_only")
    p = subprocess.run([shear, "--config", cfg, "--out", out, "--relax-only"], capture_output=True, text=True,
                       env=dict(os.environ, DYSMAL_TEST_SIGNAL_AT="relaxed"))
    check(p.returncode == 0 and os.path.exists(os.path.join(out, "relaxed_state.json")),
          f"--relax-only with SIGTERM after its state is written: exit {p.returncode}, the state complete")

    # a real signal during a relaxation of seconds
    mid = tiny_sweep()
    mid["scene"]["foam"].update({"count": 60, "nodes": 40})
    mid["scene"]["box"].update({"length_x": 0.0235, "height_y": 0.0086})
    mid["foam_relaxation"] = {"ramp": 0.2, "settle": 0.05}
    mcfg = os.path.join(work, "mid.json")
    json.dump(mid, open(mcfg, "w"))
    out = os.path.join(work, "real_signal")
    # (the log reaches a pipe only in blocks, so the signal goes by the clock: loading takes
    # milliseconds, this relaxation about 5 s of one core)
    proc = subprocess.Popen([shear, "--config", mcfg, "--out", out, "--threads", "1"], stderr=subprocess.PIPE,
                            stdout=subprocess.DEVNULL, text=True)
    time.sleep(1.0)
    proc.send_signal(signal.SIGTERM)
    rest = proc.communicate()[1]
    check(proc.returncode == 75 and "during the foam's relaxation" in rest,
          f"a SIGTERM from outside during a 60-bubble relaxation: exit {proc.returncode}")

    # two runs at once into one empty folder
    out = os.path.join(work, "together")
    cmd = [shear, "--config", cfg, "--out", out, "--threads", "1"]
    a = subprocess.Popen(cmd, stderr=subprocess.PIPE, stdout=subprocess.DEVNULL, text=True)
    b = subprocess.Popen(cmd, stderr=subprocess.PIPE, stdout=subprocess.DEVNULL, text=True)
    ea, eb = a.communicate()[1], b.communicate()[1]
    codes = sorted([a.returncode, b.returncode])
    loser, winner, err = (b, a, eb) if b.returncode == 2 else (a, b, ea)
    m = re.search(r"in use by another run \(pid (\d+)\)", err)
    check(codes == [0, 2] and m is not None and int(m.group(1)) == winner.pid,
          f"two runs into one folder at once: exits {codes}; the refused one names pid "
          f"{m.group(1) if m else '?'} (the other's is {winner.pid})")

    # SIGKILL leaves no stale lock
    out = os.path.join(work, "killed")
    slow = copy.deepcopy(tiny_sweep(protocol={"checkpoint_every": 0.001, "hold": 0.2}))
    scfg = os.path.join(work, "slow.json")
    json.dump(slow, open(scfg, "w"))
    start_then_kill([shear, "--config", scfg, "--out", out, "--threads", "1"], os.path.join(out, "checkpoint.dat"))
    p = subprocess.run([shear, "--resume", out, "--threads", "1", "--stop-at-step", "400000"],
                       capture_output=True, text=True)
    check(p.returncode == 0 and "in use" not in p.stderr,
          f"after a SIGKILL the run resumes at once (exit {p.returncode})")

    # checkpoint_every 0: no periodic checkpoint, only those at the holds' ends (docs/shear.md)
    out = os.path.join(work, "no_periodic")
    never = tiny_sweep(protocol={"checkpoint_every": 0, "hold": 0.5})
    ncfg = os.path.join(work, "never.json")
    json.dump(never, open(ncfg, "w"))
    # 0.5 s after its first rows: well inside the first hold of 5e5 steps (seconds of one core)
    alive = start_then_kill([shear, "--config", ncfg, "--out", out, "--threads", "1"],
                            os.path.join(out, "wall_stress.csv"), then=0.5)
    check(alive and not os.path.exists(os.path.join(out, "checkpoint.dat")),
          "checkpoint_every 0: killed inside the first hold, the run has written no checkpoint")
    p = subprocess.run([shear, "--config", ncfg, "--out", out, "--overwrite", "--threads", "1"],
                       capture_output=True, text=True)
    check(p.returncode == 0 and os.path.exists(os.path.join(out, "checkpoint.dat")),
          f"checkpoint_every 0: a finished run has its hold-end checkpoint (exit {p.returncode})")
    if FAILURES:
        sys.exit(f"{len(FAILURES)} check(s) failed")
    shutil.rmtree(work)


if __name__ == "__main__":
    main()
