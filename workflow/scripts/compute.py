#!/usr/bin/env python3
"""What a study's sweeps cost, read from each run's sweep.log.

sweep.sh starts every call of the shear driver with a line "# sweep.sh <UTC time> ..."; the
driver's own lines carry a timestamp "[YYYY-MM-DD HH:MM:SS.mmm]". A call (a "piece") runs from
its first timestamp to its last, and covers simulated time from where it started (0, or the
"resuming ... (t = T s)" line) to the "stopped by SIGTERM ... (t = T s)" line, or to the end of
the schedule when it finished. Printed per run: the pieces, their wall time and simulated time;
then the totals. Each sweep runs its own threads (the pipeline's `threads`), so its core-hours
are at most wall time x threads: a piece paused with SIGSTOP, or sharing a busy machine, counts
in full.

  /usr/bin/python3 workflow/scripts/compute.py --results workflow/results/top_decade
"""
import argparse
import datetime
import glob
import os
import re
import sys

STAMP = re.compile(r"^\[(\d{4}-\d\d-\d\d \d\d:\d\d:\d\d\.\d+)\]")
RESUME = re.compile(r"resuming .* at step \d+ \(t = ([0-9.eE+-]+) s\)")
STOPPED = re.compile(r"stopped by SIGTERM at step \d+ \(t = ([0-9.eE+-]+) s\)")
THREADS = re.compile(r"dt [0-9.eE+-]+ s, (\d+) threads")
HOLD = re.compile(r"rate \d+/\d+: wall shear rate [0-9.eE+-]+ 1/s for ([0-9.eE+-]+) s")
PERF = re.compile(r"\] \[info\] performance:")
PROGRESS = re.compile(r"^progress: .* step (\d+)  t = ([0-9.eE+-]+) s.*  ([0-9.eE+-]+) steps/s")


def pieces(lines):
    """Split a sweep.log into calls: dicts of start, end, t0, t1, threads, finished.

    A call killed without the SIGTERM line (SIGKILL, a lost machine) ends, in wall time, at its
    last stamped line plus the progress lines after it (each progress line stands for the
    interval since the one before, Delta step / rate; the first one after the stamp for 60 s,
    the driver's progress interval), and keeps, in simulated time, what the next call resumes
    from."""
    out, cur = [], None

    def new_piece():
        return {"start": None, "end": None, "t0": 0.0, "t1": None, "threads": 1, "finished": False}

    def close():
        if cur and cur["start"] is not None:
            out.append(cur)

    holds = {}
    for line in lines:
        if line.startswith("# sweep.sh "):
            close()
            cur = new_piece()
            continue
        if cur is None:  # a log that does not start with sweep.sh's line: one call
            cur = new_piece()
        if (g := PROGRESS.match(line)):
            step, rate = int(g.group(1)), float(g.group(3))
            prev = cur.get("pstep")
            cur["tail"] = cur.get("tail", 0.0) + ((step - prev) / max(rate, 1e-9) if prev else 60.0)
            cur["pstep"] = step
            continue
        m = STAMP.match(line)
        if not m:
            continue
        cur["tail"], cur["pstep"] = 0.0, None
        ts = datetime.datetime.strptime(m.group(1), "%Y-%m-%d %H:%M:%S.%f")
        cur["start"] = cur["start"] or ts
        cur["end"] = ts
        if (r := RESUME.search(line)):
            cur["t0"] = float(r.group(1))
        if (r := STOPPED.search(line)):
            cur["t1"] = float(r.group(1))
        if (r := THREADS.search(line)):
            cur["threads"] = int(r.group(1))
        if (r := HOLD.search(line)):
            idx = line.split("rate ", 1)[1].split(":", 1)[0]
            holds[idx] = float(r.group(1))
        if PERF.search(line):
            cur["finished"] = True
    close()
    total = sum(holds.values())  # the schedule's length, from the hold lines of every call
    for i, p in enumerate(out):
        if p["t1"] is None:
            nxt = out[i + 1]["t0"] if i + 1 < len(out) else p["t0"]
            p["t1"] = total if p["finished"] else nxt
        if not p["finished"]:
            p["end"] += datetime.timedelta(seconds=p.get("tail", 0.0))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--results", required=True, help="the study's results folder")
    a = ap.parse_args()
    logs = sorted(glob.glob(os.path.join(a.results, "run_*", "sweep.log")))
    if not logs:
        sys.exit(f"compute.py: no run_*/sweep.log under {a.results}")
    print("| run | calls | wall time (h) | core-hours at most | simulated (s) | finished |")
    print("|---|---|---|---|---|---|")
    tw = tc = ts = 0.0
    days = set()
    for log in logs:
        run = os.path.basename(os.path.dirname(log))[4:]
        with open(log, errors="replace") as fh:
            ps = pieces(fh.read().splitlines())
        wall = sum((p["end"] - p["start"]).total_seconds() for p in ps) / 3600
        core = sum((p["end"] - p["start"]).total_seconds() * p["threads"] for p in ps) / 3600
        sim = sum(p["t1"] - p["t0"] for p in ps)
        days.update(p["start"].date() for p in ps)
        done = "yes" if ps and ps[-1]["finished"] else "no"
        print(f"| {run} | {len(ps)} | {wall:.2f} | {core:.2f} | {sim:.3f} | {done} |")
        tw, tc, ts = tw + wall, tc + core, ts + sim
    print(f"| all | | {tw:.2f} | {tc:.2f} | {ts:.3f} | |")
    print(f"\nwall time summed over runs (runs side by side overlap); {ts / max(tc, 1e-12):.2f} simulated "
          f"s per core-hour at least; days: {', '.join(str(d) for d in sorted(days))}")


if __name__ == "__main__":
    main()
