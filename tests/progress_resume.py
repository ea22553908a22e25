#!/usr/bin/python3
"""A resumed run shows its progress as a fresh one does: on a terminal, the line rewritten twice
a second ("... steps/s ... s left", engine/Simulation.cc). Both programs are run with stderr on a
pseudo-terminal (the progress line is for a terminal; a log file gets one line a minute): first
fresh and stopped by --stop-at-step, then resumed from that checkpoint to the end. Each part runs
for over a second, so a program that reports its progress gives at least one line in each; the
check is that the resumed part has one wherever the fresh part has (a fresh part without one
says the harness, not the program, failed). Before 676ddc8 a resumed run printed none (68e4bd8's
shear fails this check: 3 lines fresh, none resumed).

  tests/progress_resume.py SHEAR DYSMAL_RUN WORK_DIR"""
import json
import os
import pty
import select
import shutil
import subprocess
import sys

from check_report import finish
from run_resume import PIPELINE
from tiny_sweep import tiny_sweep


def on_terminal(cmd):
    """Runs cmd with stderr (and stdout) on a pseudo-terminal; its exit code and what it wrote."""
    master, slave = pty.openpty()
    p = subprocess.Popen(cmd, stdin=subprocess.DEVNULL, stdout=slave, stderr=slave)
    os.close(slave)
    out = b""
    while True:
        ready, _, _ = select.select([master], [], [], 0.2)
        if ready:
            try:
                chunk = os.read(master, 65536)
            except OSError:  # the child closed the terminal
                chunk = b""
            if not chunk:
                break
            out += chunk
        elif p.poll() is not None:
            break
    p.wait()
    os.close(master)
    return p.returncode, out.decode(errors="replace")


def progress_lines(text):
    return [s for s in text.split("\r") if "steps/s" in s and "left" in s]


def main():
    shear, dysmal_run, work = sys.argv[1:4]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    # dysmal-run: run_resume.py's pipeline, made 6.7 times longer (its 60000 steps take about 0.5 s)
    run_cfg = dict(PIPELINE, run={"steps": 400000}, output={"checkpoint_every": 0.05})
    # shear: the tiny sweep, its two holds long enough for a second each
    sweep_cfg = tiny_sweep({"hold": 0.3, "checkpoint_every": 0.05}, [{"type": "wall_stress", "every": 100}])
    failures, report = [], []
    for name, exe, cfg, stop in (("dysmal-run", dysmal_run, run_cfg, 200000),
                                 ("shear", shear, sweep_cfg, 300000)):
        path = os.path.join(work, f"{name}.json")
        with open(path, "w") as f:
            json.dump(cfg, f)
        out = os.path.join(work, name)
        rc, fresh = on_terminal([exe, "--config", path, "--out", out, "--threads", "1", "--stop-at-step", str(stop)])
        if rc != 0:
            failures.append(f"{name}: the fresh part exited {rc}: {fresh[-300:]}")
            continue
        rc, resumed = on_terminal([exe, "--resume", out, "--threads", "1"])
        if rc != 0:
            failures.append(f"{name}: the resumed part exited {rc}: {resumed[-300:]}")
            continue
        n_fresh, n_resumed = len(progress_lines(fresh)), len(progress_lines(resumed))
        report.append(f"{name} {n_fresh} fresh / {n_resumed} resumed")
        if n_fresh == 0:
            failures.append(f"{name}: no progress line from the fresh part on a terminal either (the harness?): {fresh[-300:]}")
        elif n_resumed == 0:
            failures.append(f"{name}: the resumed run showed no progress line ({n_fresh} in the fresh part)")
    finish(failures, "ok: progress lines on a terminal: " + ", ".join(report))


if __name__ == "__main__":
    main()
