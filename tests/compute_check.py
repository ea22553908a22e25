#!/usr/bin/python3
"""workflow/scripts/compute.py on a made-up sweep.log whose pieces are known by construction:
  - piece 1 starts at 10:00:00 and is killed (no SIGTERM line): its last stamped line is at
    10:10:00, then three progress lines at steps 1000, 2000 and 4000 with 10, 10 and 20 steps/s,
    which stand for 60 s (the first after a stamp), 100 s and 100 s: it ends at 10:14:20, and
    keeps what piece 2 resumes from (t = 0.3 s);
  - piece 2 resumes at t = 0.3 s at 11:00:00 and is stopped by SIGTERM at t = 1.2 s at 11:30:00;
  - piece 3 resumes at t = 1.2 s at 12:00:00 and finishes (a performance line) at 12:45:00; the
    schedule's holds are 1 s and 1 s, so it ends at t = 2 s.
  So the run has 3 pieces, (860 + 1800 + 2700) s = 1.48889 h of wall time, 2 threads (2.97778
  core-hours at most) and 2 s of simulated time, finished.
  compute_check.py"""
import os
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "workflow", "scripts"))
from compute import pieces  # noqa: E402

LOG = """# sweep.sh 2026-01-01T10:00:00Z on vm: r
[2026-01-01 10:00:00.000] [info] 240 bubbles, 9600 nodes, dt 1e-06 s, 2 threads; output in r
[2026-01-01 10:00:00.000] [info] rate 1/2: wall shear rate 116 1/s for 1 s (1000000 steps, strain 116)
[2026-01-01 10:10:00.000] [info] a stamped line
progress: rate 1/2 (116 1/s) step 1000  t = 0.001 s  strain 1  10 steps/s  9 s left
progress: rate 1/2 (116 1/s) step 2000  t = 0.002 s  strain 1  10 steps/s  9 s left
progress: rate 1/2 (116 1/s) step 4000  t = 0.004 s  strain 1  20 steps/s  9 s left
Terminated
# sweep.sh 2026-01-01T11:00:00Z on vm: r
# resuming r from its checkpoint
[2026-01-01 11:00:00.000] [info] 240 bubbles, 9600 nodes, dt 1e-06 s, 2 threads; output in r
[2026-01-01 11:00:00.000] [info] resuming r at step 300000 (t = 0.3 s), rate 1/2
[2026-01-01 11:10:00.000] [info] rate 2/2: wall shear rate 92 1/s for 1 s (1000000 steps, strain 92)
progress: rate 2/2 (92 1/s) step 1100000  t = 1.1 s  strain 1  10 steps/s  9 s left
[2026-01-01 11:30:00.000] [warning] stopped by SIGTERM at step 1200000 (t = 1.2 s) after writing its checkpoint
# sweep.sh 2026-01-01T12:00:00Z on vm: r
# resuming r from its checkpoint
[2026-01-01 12:00:00.000] [info] 240 bubbles, 9600 nodes, dt 1e-06 s, 2 threads; output in r
[2026-01-01 12:00:00.000] [info] resuming r at step 1200000 (t = 1.2 s), rate 2/2
[2026-01-01 12:45:00.000] [info] performance: 800000 steps in 2700 s: 296 steps/s
"""


def main():
    ps = pieces(LOG.splitlines())
    bad = []
    if len(ps) != 3:
        bad.append(f"{len(ps)} pieces, expected 3")
    else:
        walls = [(p["end"] - p["start"]).total_seconds() for p in ps]
        for got, want, what in [(walls[0], 860.0, "piece 1 wall"), (walls[1], 1800.0, "piece 2 wall"),
                                (walls[2], 2700.0, "piece 3 wall"), (ps[0]["t1"], 0.3, "piece 1 kept"),
                                (ps[1]["t0"], 0.3, "piece 2 start"), (ps[1]["t1"], 1.2, "piece 2 end"),
                                (ps[2]["t1"], 2.0, "piece 3 end"), (ps[0]["threads"], 2, "threads")]:
            if abs(got - want) > 1e-9:
                bad.append(f"{what}: {got}, expected {want}")
        if [p["finished"] for p in ps] != [False, False, True]:
            bad.append(f"finished flags {[p['finished'] for p in ps]}")
    # The command line on a results folder: the totals row.
    with tempfile.TemporaryDirectory() as d:
        os.makedirs(os.path.join(d, "run_X"))
        with open(os.path.join(d, "run_X", "sweep.log"), "w") as fh:
            fh.write(LOG)
        import subprocess
        out = subprocess.run([sys.executable, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..",
                                                           "workflow", "scripts", "compute.py"), "--results", d],
                             capture_output=True, text=True, check=True).stdout
        if "| X | 3 | 1.49 | 2.98 | 2.000 | yes |" not in out:
            bad.append("table row:\n" + out)
    if bad:
        print("compute_check: FAIL\n  " + "\n  ".join(bad))
        sys.exit(1)
    print("compute_check: 3 pieces, 1.489 h, 2.978 core-hours, 2 s simulated: as constructed")


if __name__ == "__main__":
    main()
