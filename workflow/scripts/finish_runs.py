#!/usr/bin/python3
"""Brings a finished study under the results policy (docs/study.md, "What is kept").

For every run folder of the study (RESULTS/run_*), finished (it has final_state.json and
summary.csv): writes what the run wrote into RESULTS/manifest.json, then removes what a finished
study does not keep in git: its raw time series (every CSV whose first column is `step`, plain or
`.csv.gz`) and its checkpoints (`*.dat`, and `*.dat.gz` as packed for a commit). Everything else stays: pipelines, summaries, the
per-hold tables (layering.csv, velocity_profile.csv), logs, figures, the final and relaxed states,
the hold-end snapshots and each run's derived.json.gz (what the study's scripts took from the
series, docs/study.md); a run's states and snapshots stay gzip-compressed (`final_state.json.gz`,
`snapshots/*.vtp.gz`), which the engine and the study's scripts read as they are.

The manifest records, per run: the engine commit(s) its logs name, the thread count(s), the
pipeline hash, each hold's rate and end, and the sha256 and size of every file the run folder
holds, kept or not. For each raw series it also records the sha256 of its text up to the end of
each hold and up to a probe step early in the first hold (`probe_step`), so that
workflow/scripts/reproduce_run.py can rerun any prefix of the run and compare. A compressed
series is digested as its decoded text (a gzip file's bytes depend on the zlib build).

Run again on a study already finished, it keeps the records of the files that are gone and
checks those that are still there: nothing is lost, and a file that changed is reported.

  finish_runs.py --results workflow/results/top_decade [--dry-run] [--raw-last-in COMMIT] [--note TEXT]
  finish_runs.py --results bench/round4/equivalence --runs run_seed_III run_seed_IV   (finished runs of a
                 folder whose other runs go on: they keep everything, and the manifest grows run by run)
"""
import argparse
import gzip
import hashlib
import json
import os
import re
import subprocess
import sys

# Kept although their first column is the step: records of what was done to a run, not series of
# its physics (perturbations.csv: each --perturb of a retry, docs/breakup.md).
KEEP_NAMES = {"perturbations.csv"}
# Kept compressed in a finished run: its states and its hold-end snapshots.
COMPRESSED_KEPT = re.compile(r".*_state(\.\d+)?\.json|.*\.vtp")
PROBE_STEPS = 10000  # the probe: the first 10^4 steps (seconds of one thread at full size)


def fail(msg):
    sys.exit(f"finish_runs.py: error: {msg}")


def sha256_file(path):
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def run_finished(run_dir):
    """A run is finished when it has its summary and its final state (plain, or compressed by an
    earlier finish)."""
    return os.path.exists(os.path.join(run_dir, "summary.csv")) and any(
        os.path.exists(os.path.join(run_dir, n)) for n in ("final_state.json", "final_state.json.gz"))


def gzip_file(path):
    """Replaces `path` with `path.gz` (no name or time in the header, so the bytes depend only on
    the text and the zlib build)."""
    with open(path, "rb") as src, open(path + ".gz.tmp", "wb") as raw, \
            gzip.GzipFile(fileobj=raw, mode="wb", mtime=0, filename="") as dst:
        dst.write(src.read())
    os.replace(path + ".gz.tmp", path + ".gz")
    os.remove(path)


def read_text(path):
    if path.endswith(".gz"):
        with gzip.open(path, "rb") as f:
            return f.read()
    with open(path, "rb") as f:
        return f.read()


def is_series(path):
    """A raw time series: an engine CSV (plain or gzipped) whose column header starts with step."""
    if not (path.endswith(".csv") or path.endswith(".csv.gz")):
        return False
    opener = gzip.open if path.endswith(".gz") else open
    with opener(path, "rt") as f:
        for line in f:
            if line.startswith("#"):
                continue
            return line.split(",", 1)[0].strip() == "step"
    return False


def prefix_digests(text, cuts):
    """For each (name, step) in cuts: the sha256 and line count of the text's lines up to the
    last data line whose step is <= step (the comment and header lines included)."""
    lines = text.split(b"\n")
    if lines and lines[-1] == b"":
        lines.pop()
    header = 0
    while header < len(lines) and lines[header].startswith(b"#"):
        header += 1
    header += 1  # the column header
    steps = [float(line.split(b",", 1)[0]) for line in lines[header:]]
    out = {}
    for name, step in cuts:
        n = header
        while n - header < len(steps) and steps[n - header] <= step:
            n += 1
        h = hashlib.sha256(b"".join(line + b"\n" for line in lines[:n])).hexdigest()
        out[name] = {"step": step, "lines": n, "sha256": h}
    return out


def log_facts(run_dir, logs):
    """Engine commits and thread counts the run's logs name (every try of the run)."""
    commits, threads = [], []
    for log in logs:
        if not os.path.exists(log):
            continue
        with open(log, errors="replace") as f:
            for line in f:
                m = re.search(r"engine: dysmal (\S+)", line)
                if m and m.group(1) not in commits:
                    commits.append(m.group(1))
                m = re.search(r"bubbles, \d+ nodes, dt \S+ s, (\d+) threads", line)
                if m and int(m.group(1)) not in threads:
                    threads.append(int(m.group(1)))
    return commits, threads


def git(*args):
    try:
        return subprocess.run(["git", *args], capture_output=True, text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return None


def uncommitted_series(results, runs):
    """The raw series of these run folders that git would lose: changed since HEAD, or new and not
    ignored (git status lists them). Empty outside a git work tree and for a folder git tracks
    nothing of (a test's or a scratch study); ignored files are not git's to keep."""
    paths = []
    for r in runs:
        for root, _, names in os.walk(os.path.join(results, r)):
            paths += [os.path.join(root, n) for n in sorted(names)
                      if is_series(os.path.join(root, n)) and n not in KEEP_NAMES]
    where = os.path.abspath(results)  # the repository that holds the folder, whatever the cwd
    if not paths or not git("-C", where, "ls-files", "--", "."):
        return []
    status = git("-C", where, "status", "--porcelain", "--untracked-files=all", "--",
                 *[os.path.abspath(q) for q in paths])
    return [line.split(None, 1)[1] for line in (status or "").splitlines() if line.strip()]


def finish_run(results, run_dir, old, dry_run):
    name = os.path.basename(run_dir)
    with open(os.path.join(run_dir, "pipeline.json")) as f:
        pipe = json.load(f)
    with open(os.path.join(run_dir, "summary.csv")) as f:
        first = f.readline()
    m = re.search(r"pipeline_hash=(\w+)", first)
    dt = pipe.get("integrator", {}).get("dt")
    if not isinstance(dt, (int, float)):
        fail(f"{run_dir}/pipeline.json: integrator.dt {dt!r} is not a number of seconds")
    # the hold ends, as steps (summary.csv gives each hold's end time)
    holds = []
    rows = [line.rstrip("\n").split(",") for line in open(os.path.join(run_dir, "summary.csv")) if not line.startswith("#")]
    head, rows = rows[0], rows[1:]
    for r in rows:
        rec = dict(zip(head, r))
        end = float(rec["hold_end_time"])
        holds.append({"wall_shear_rate": float(rec["wall_shear_rate"]), "end_time": end, "end_step": int(round(end / dt))})
    probe = min([PROBE_STEPS] + [h["end_step"] for h in holds[:1]])
    cuts = [("probe", probe)] + [(f"hold_{i + 1}", h["end_step"]) for i, h in enumerate(holds)]
    logs = [os.path.join(run_dir, "sweep.log"), os.path.join(results, "logs", f"sweep_{name[4:]}.log")]
    commits, threads = log_facts(run_dir, logs)

    files = {f["path"]: f for f in (old or {}).get("files", [])}
    remove = []
    # Kept, but compressed (gzip -dc gives each back byte for byte; the study's scripts and the
    # engine read the .gz): the run's states (final_state.json, the retries' last_valid_state.N.json
    # of workflow/scripts/sweep.sh) and its hold-end snapshots (snapshots/*.vtp; ParaView opens
    # them once unzipped).
    if not dry_run:
        for root, _, names in os.walk(run_dir):
            for n in sorted(names):
                if COMPRESSED_KEPT.fullmatch(n):
                    path = os.path.join(root, n)
                    rel = os.path.relpath(path, run_dir)
                    files[rel] = {"path": rel, "size": os.path.getsize(path), "sha256": sha256_file(path),
                                  "kept": False, "compressed_to": rel + ".gz"}
                    gzip_file(path)
    for root, _, names in os.walk(run_dir):
        for n in sorted(names):
            path = os.path.join(root, n)
            rel = os.path.relpath(path, run_dir)
            if n.endswith(".tmp") or n == ".dysmal.lock":  # (the engine's folder lock: empty, not an output)
                remove.append(path)
                files.pop(rel, None)
                continue
            series = is_series(path) and n not in KEEP_NAMES
            kept = not (series or n.endswith(".dat") or n.endswith(".dat.gz"))
            rec = {"path": rel, "size": os.path.getsize(path), "sha256": sha256_file(path), "kept": kept}
            if rel.endswith(".gz"):
                rec["text_sha256"] = hashlib.sha256(read_text(path)).hexdigest()
            if series:
                rec["prefixes"] = prefix_digests(read_text(path), cuts)
            if rel in files and files[rel]["sha256"] != rec["sha256"] and not rel.startswith("derived"):
                print(f"finish_runs.py: warning: {run_dir}/{rel} differs from the manifest's record "
                      f"({files[rel]['sha256'][:12]} -> {rec['sha256'][:12]})", file=sys.stderr)
            files[rel] = rec
            if not kept:
                remove.append(path)
    entry = {
        "run": name,
        "pipeline": f"{name}/pipeline.json",
        "pipeline_hash": m.group(1) if m else None,
        "engine_commits": commits or (old or {}).get("engine_commits") or [],
        "threads": threads or (old or {}).get("threads") or [],
        "dt": dt,
        "probe_step": probe,
        "holds": holds,
        "files": [files[k] for k in sorted(files)],
    }
    if not entry["engine_commits"]:
        entry["engine_commits_note"] = ("the logs name no engine commit (runs before the engine logged it); "
                                        "raw_series_last_in names the tree they were committed in")
    return entry, remove


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--results", required=True, help="the study's results folder")
    ap.add_argument("--dry-run", action="store_true", help="write nothing, list what would go")
    ap.add_argument("--raw-last-in", help="the git commit whose tree last holds the raw series this call "
                    "removes, recorded in each of its runs' entries (default: HEAD, when the series are "
                    "tracked and unchanged there)")
    ap.add_argument("--allow-uncommitted", action="store_true",
                    help="remove raw series that git does not hold as they are (refused otherwise)")
    ap.add_argument("--note", help="what a reader of the manifest must know (kept when run again)")
    ap.add_argument("--runs", nargs="+", help="only these run folders (run_X), each finished, in a study whose "
                    "other runs go on (a benchmark's finished variants); the others keep everything")
    a = ap.parse_args()
    results = a.results.rstrip("/")
    if not os.path.isdir(results):
        fail(f"{results}: no such folder")
    runs = sorted(d for d in os.listdir(results) if d.startswith("run_") and os.path.isdir(os.path.join(results, d)))
    if not runs:
        fail(f"{results}: no run_* folders")
    if a.runs:
        unknown = [r for r in a.runs if r not in runs]
        if unknown:
            fail(f"{results}: no run folder {', '.join(unknown)}")
        runs = sorted(a.runs)
    unfinished = [r for r in runs if not run_finished(os.path.join(results, r))]
    if unfinished:
        fail(f"{results}: {', '.join(unfinished)} not finished (no final_state.json): a study is finished "
             f"only when all its runs are (its checkpoints stay until then); --runs finishes the finished "
             f"runs of a study that goes on")
    manifest_path = os.path.join(results, "manifest.json")
    old = {}
    if os.path.exists(manifest_path):
        with open(manifest_path) as f:
            old = json.load(f)
    old_runs = {r["run"]: r for r in old.get("runs", [])}
    lost = [] if a.allow_uncommitted else uncommitted_series(results, runs)
    if lost:
        fail(f"{results}: {len(lost)} raw series are not committed as they are ({', '.join(lost[:3])}"
             f"{', ...' if len(lost) > 3 else ''}); removing them would leave no copy in git. Commit the "
             f"runs' final series first (git add {results}; git commit), then run finish_runs.py again "
             f"with --raw-last-in COMMIT (or --allow-uncommitted to remove them anyway: the manifest's "
             f"digests still let reproduce_run.py remake and check them)")
    entries, remove = [], []
    if a.runs:  # the runs finished before keep their entries
        entries = [e for name, e in sorted(old_runs.items()) if name not in runs]
    for r in runs:
        e, rm = finish_run(results, os.path.join(results, r), old_runs.get(r), a.dry_run)
        entries.append(e)
        remove += rm
    # The commit whose tree holds the series this call removes: named, or HEAD where git holds
    # them unchanged. Each run's entry names its own (runs finished in different calls, with
    # --runs, had their series in different trees); the study's field names their one commit, or
    # says "per run".
    this_raw = a.raw_last_in
    if this_raw is None and remove:
        tracked = git("ls-files", "--", *remove) or ""
        dirty = git("status", "--porcelain", "--", *remove)
        if tracked and not dirty:
            this_raw = git("rev-parse", "HEAD")
    study = old.get("raw_series_last_in")
    study = study if study != "per run" else None
    for e in entries:
        before = old_runs.get(e["run"], {}).get("raw_series_last_in") or study
        e["raw_series_last_in"] = (this_raw if e["run"] in runs else None) or before
    named = {e["raw_series_last_in"] for e in entries if e.get("raw_series_last_in")}
    raw_last = named.pop() if len(named) == 1 else ("per run" if named else None)
    manifest = {
        "format": "dysmal-study-manifest-1",
        "results": results,
        "policy": "docs/study.md, 'What is kept'",
        "raw_series_last_in": raw_last,  # the runs' one commit, or "per run" (each entry names its own)
        "note": a.note or old.get("note"),
        "reproduce": f"workflow/scripts/reproduce_run.py --manifest {manifest_path} --run RUN [--holds N | --probe]",
        "runs": sorted(entries, key=lambda e: e["run"]),
    }
    gone = sum(os.path.getsize(p) for p in remove)
    if a.dry_run:
        for p in remove:
            print(f"would remove {p}")
        print(f"finish_runs.py: {results}: {len(remove)} files, {gone / 1e6:.1f} MB would go (dry run)")
        return
    tmp = manifest_path + ".tmp"
    with open(tmp, "w") as f:
        json.dump(manifest, f, indent=1)
        f.write("\n")
    os.replace(tmp, manifest_path)
    for p in remove:
        os.remove(p)
    print(f"finish_runs.py: {results}: manifest.json written ({len(entries)} runs); removed {len(remove)} "
          f"files, {gone / 1e6:.1f} MB (raw series and checkpoints)")


if __name__ == "__main__":
    main()
