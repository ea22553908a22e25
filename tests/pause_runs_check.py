#!/usr/bin/python3
"""workflow/scripts/pause_runs.py on the real shear (the tiny sweep, a long hold), each run
started by a stand-in `snakemake` that, if it outlives its job, marks the run's outputs as
removed (what snakemake does to a failed job's outputs) and starts another job:
  - the run in the paused study gets SIGTERM after its snakemake got SIGKILL: it writes a
    checkpoint at the step it reached, which is packed (checkpoint.dat.gz decodes to it), and
    neither marker appears;
  - a run of another study goes on untouched;
  - --dry-run stops nothing;
  - a run stopped in its relaxation (which has no checkpoint) makes the script exit 1, naming it.
  pause_runs_check.py SHEAR WORKDIR"""
import gzip
import json
import os
import shutil
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PAUSE = os.path.join(ROOT, "workflow", "scripts", "pause_runs.py")
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from tiny_sweep import tiny_sweep  # noqa: E402

SNAKEMAKE = r"""#!/usr/bin/env bash
# a job (bash -c "shear ..."), and what snakemake does after a job that failed
bash -c "$1" &
wait $!
touch "$2/outputs_removed"
touch "$2/next_job_started"
"""


def check(cond, msg):
    if not cond:
        print("FAIL:", msg)
        sys.exit(1)


def start(shear, work, bin_dir, results, run, config):
    d = os.path.join(work, results, run)
    os.makedirs(os.path.dirname(d), exist_ok=True)
    cfg = os.path.join(work, results, "pipeline.json")
    json.dump(config, open(cfg, "w"))
    job = f"{shear} --config {cfg} --out {d} --threads 1 > {d}.log 2>&1"
    return subprocess.Popen([os.path.join(bin_dir, "snakemake"), job, os.path.dirname(d)],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def wait_for(path, timeout=60):
    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout:
        if os.path.exists(path):
            return
        time.sleep(0.05)
    check(False, f"{path} did not appear in {timeout} s")


def main(shear, work):
    shutil.rmtree(work, ignore_errors=True)
    bin_dir = os.path.join(work, "bin")
    os.makedirs(bin_dir)
    p = os.path.join(bin_dir, "snakemake")
    open(p, "w").write(SNAKEMAKE)
    os.chmod(p, 0o755)
    a = os.path.join(work, "study_a")
    b = os.path.join(work, "study_b")
    long_hold = tiny_sweep(protocol={"hold": 5.0, "checkpoint_every": 0.002})
    ja = start(shear, work, bin_dir, "study_a", "run_X", long_hold)
    jb = start(shear, work, bin_dir, "study_b", "run_Y", long_hold)
    wait_for(os.path.join(a, "run_X", "checkpoint.dat"))  # in the sweep: past the relaxation
    wait_for(os.path.join(b, "run_Y", "checkpoint.dat"))

    dry = subprocess.run([sys.executable, PAUSE, a, "--dry-run"], capture_output=True, text=True)
    check(dry.returncode == 0 and "run_X" in dry.stdout and "under snakemake" in dry.stdout,
          f"--dry-run: {dry.stdout} {dry.stderr}")
    check(ja.poll() is None, "--dry-run stopped something")

    out = subprocess.run([sys.executable, PAUSE, a, "--timeout", "20"], capture_output=True, text=True)
    print(out.stdout, out.stderr)
    check(out.returncode == 0, f"pause exited {out.returncode}")
    rx = os.path.join(a, "run_X")
    check("checkpoint at step " in out.stdout, "the checkpoint's step is not reported")
    check("stopped by SIGTERM" in open(rx + ".log").read(), "the run was not stopped by SIGTERM")
    with open(os.path.join(rx, "checkpoint.dat"), "rb") as f:
        plain = f.read()
    with gzip.open(os.path.join(rx, "checkpoint.dat.gz")) as f:
        check(f.read() == plain, "checkpoint.dat.gz does not decode to checkpoint.dat")
    ja.wait(timeout=10)
    check(not os.path.exists(os.path.join(a, "outputs_removed")), "snakemake outlived its job: outputs removed")
    check(not os.path.exists(os.path.join(a, "next_job_started")), "snakemake outlived its job: next job started")
    check(ja.returncode == -9, f"the paused study's snakemake was not killed (exit {ja.returncode})")
    check("git add " + a in out.stdout, "no commit command printed")
    # the other study's run goes on
    check(jb.poll() is None, "the other study's snakemake was stopped")
    check("SIGTERM" not in open(os.path.join(b, "run_Y") + ".log").read(), "the other study's run was signalled")

    # A run stopped in its relaxation, which has no checkpoint: exit 1, naming it.
    slow_relax = tiny_sweep(foam_relaxation={"ramp": 0.5, "settle": 0.05})
    jc = start(shear, work, bin_dir, "study_c", "run_Z", slow_relax)
    c = os.path.join(work, "study_c")
    wait_for(os.path.join(c, "run_Z") + ".log")
    time.sleep(1.0)
    bad = subprocess.run([sys.executable, PAUSE, c, "--timeout", "20"], capture_output=True, text=True)
    check(bad.returncode == 1 and "ended without a new checkpoint" in bad.stderr and "run_Z" in bad.stderr,
          f"a run without a checkpoint: exit {bad.returncode}, {bad.stderr}")
    jc.wait(timeout=5)

    # clean up the other study
    subprocess.run([sys.executable, PAUSE, b, "--timeout", "20"], capture_output=True, text=True)
    jb.wait(timeout=5)
    print("pause_runs.py: snakemake killed first, the run checkpointed and packed, other studies untouched")
    return 0


if __name__ == "__main__":
    sys.exit(main(os.path.realpath(sys.argv[1]), sys.argv[2]))
