#!/usr/bin/python3
"""Reruns a prefix of a finished study's run and checks its raw series against the manifest
(docs/study.md, "What is kept"): the series a finished study does not keep in git are made again
from the run's pipeline, its relaxed state and the engine, and each must have the sha256 the
manifest recorded for the same prefix.

  reproduce_run.py --manifest RESULTS/manifest.json --run RUN (--probe | --holds N)
                   [--out DIR] [--shear build/shear] [--threads T] [--keep]

--probe reruns the first `probe_step` steps (10^4: seconds), --holds N the first N holds. The run
starts from RESULTS/relax_RUN/relaxed_state.json where the study kept it, else from a new
relaxation with the study's relax pipeline (RESULTS/pipelines/run_RUN_relax.json). The threads
default to the run's own (the manifest's): a build is bit-identical to itself at one thread count
(docs/performance.md), so that is where the digests must agree. Prints one line per series and
exits 1 if any differs, 2 on bad input. The rerun's folder (default: a temporary one) is removed
unless --keep or --out is given.
"""
import argparse
import hashlib
import json
import os
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from finish_runs import prefix_digests, read_text  # noqa: E402
from study_csv import open_text, series_path  # noqa: E402


def fail(msg, code=2):
    print(f"reproduce_run.py: error: {msg}", file=sys.stderr)
    sys.exit(code)


def run_cmd(cmd, log):
    with open(log, "a") as f:
        f.write("# " + " ".join(cmd) + "\n")
        f.flush()
        return subprocess.run(cmd, stdout=f, stderr=subprocess.STDOUT).returncode


def column_diff(text, original, stop):
    """Which columns of a rerun's series differ from the original file's, and by how much at most
    (relative), over the rows up to step `stop`."""
    if not os.path.exists(original) and os.path.exists(original + ".gz"):
        original = original + ".gz"
    if not os.path.exists(original):
        return f"(no {original} to compare with)"
    old = read_text(original)
    rows = [[x.decode() for x in line.split(b",")] for line in text.split(b"\n") if line and not line.startswith(b"#")]
    orig = [[x.decode() for x in line.split(b",")] for line in old.split(b"\n") if line and not line.startswith(b"#")]
    head, worst = rows[0], {}
    for r, o in zip(rows[1:], orig[1:]):
        if float(r[0]) > stop:
            break
        for k, (x, y) in enumerate(zip(r, o)):
            if x != y:
                fx, fy = float(x), float(y)
                rel = abs(fx - fy) / max(abs(fx), abs(fy), 1e-300)
                worst[head[k]] = max(worst.get(head[k], 0.0), rel)
    return "columns that differ: " + (", ".join(f"{k} (at most {v:.1e} relative)" for k, v in worst.items()) or "none")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--manifest", required=True)
    ap.add_argument("--run", required=True, help="the run's name: II, or run_II")
    g = ap.add_mutually_exclusive_group(required=True)
    g.add_argument("--probe", action="store_true", help="the first probe_step steps")
    g.add_argument("--holds", type=int, help="the first N holds")
    ap.add_argument("--out", help="the rerun's folder (kept)")
    ap.add_argument("--shear", default="build/shear")
    ap.add_argument("--threads", type=int, help="default: the run's own")
    ap.add_argument("--keep", action="store_true")
    ap.add_argument("--against", help="a folder with the run's original series (a checkout of "
                    "raw_series_last_in): a series that differs is compared column by column")
    a = ap.parse_args()

    with open(a.manifest) as f:
        manifest = json.load(f)
    results = os.path.dirname(os.path.abspath(a.manifest))
    name = a.run if a.run.startswith("run_") else f"run_{a.run}"
    entry = next((r for r in manifest["runs"] if r["run"] == name), None)
    if entry is None:
        fail(f"{a.manifest}: no run {name} (it has {', '.join(r['run'] for r in manifest['runs'])})")
    if a.holds is not None and not 1 <= a.holds <= len(entry["holds"]):
        fail(f"--holds {a.holds}: the run has {len(entry['holds'])} holds")
    cut = "probe" if a.probe else f"hold_{a.holds}"
    stop = entry["probe_step"] if a.probe else entry["holds"][a.holds - 1]["end_step"]
    threads = a.threads or (entry["threads"][0] if entry["threads"] else 1)
    if entry["threads"] and threads not in entry["threads"]:
        print(f"reproduce_run.py: warning: {threads} threads, the run used {entry['threads']}: "
              f"the bits need not agree", file=sys.stderr)
    if not os.path.exists(a.shear):
        fail(f"{a.shear}: no such program (scripts/build.sh builds it)")

    work = os.path.abspath(a.out) if a.out else tempfile.mkdtemp(prefix=f"reproduce_{name}_")
    os.makedirs(work, exist_ok=True)
    short = name[4:]
    relax_dir = os.path.join(work, f"relax_{short}")
    log = os.path.join(work, "reproduce.log")
    state = series_path(os.path.join(results, f"relax_{short}", "relaxed_state.json"))  # plain or .gz
    if state:
        os.makedirs(relax_dir, exist_ok=True)
        with open_text(state) as f, open(os.path.join(relax_dir, "relaxed_state.json"), "w") as g:
            g.write(f.read())
        print(f"reproduce_run.py: from the study's relaxed state {state}")
    else:
        relax = os.path.join(results, "pipelines", f"run_{short}_relax.json")
        if not os.path.exists(relax):
            fail(f"neither {os.path.join(results, f'relax_{short}', 'relaxed_state.json')}[.gz] nor {relax}: "
                 "nothing to start the run from")
        print(f"reproduce_run.py: relaxing anew with {relax} ({threads} threads)")
        if run_cmd([a.shear, "--config", relax, "--out", relax_dir, "--overwrite", "--relax-only",
                    "--threads", str(threads)], log) != 0:
            fail(f"the relaxation failed; see {log}")
    # The run's own resolved pipeline, with its state beside it as in the study's folders.
    with open(os.path.join(results, entry["pipeline"])) as f:
        pipe = json.load(f)
    pipe["scene"]["state"] = f"../relax_{short}/relaxed_state.json"
    pipe.setdefault("output", {})["dir"] = os.path.join(work, name)
    os.makedirs(os.path.join(work, "pipelines"), exist_ok=True)
    pfile = os.path.join(work, "pipelines", f"{name}.json")
    with open(pfile, "w") as f:
        json.dump(pipe, f, indent=1)
    print(f"reproduce_run.py: {name} to step {stop} ({cut}) on {threads} threads; log {log}")
    rc = run_cmd([a.shear, "--config", pfile, "--out", os.path.join(work, name), "--overwrite",
                  "--threads", str(threads), "--stop-at-step", str(stop)], log)
    if rc not in (0, 75):
        fail(f"the rerun stopped with exit {rc}; see {log}")

    bad = 0
    for rec in entry["files"]:
        if "prefixes" not in rec:
            continue
        want = rec["prefixes"][cut]
        path = os.path.join(work, name, rec["path"])
        alt = path[:-3] if path.endswith(".gz") else path + ".gz"
        path = path if os.path.exists(path) else alt
        if not os.path.exists(path):
            print(f"MISSING  {rec['path']}: the rerun wrote no such series")
            bad += 1
            continue
        text = read_text(path)
        got = prefix_digests(text, [(cut, stop)])[cut]
        same = got["sha256"] == want["sha256"] and got["lines"] == want["lines"]
        bad += not same
        print(f"{'same' if same else 'DIFFERS'}  {rec['path']}: {got['lines']} lines to step {stop}, "
              f"sha256 {got['sha256'][:16]} (manifest {want['sha256'][:16]}, {want['lines']} lines)")
        if not same and a.against:
            print("         " + column_diff(text, os.path.join(a.against, rec["path"]), stop))
    if not a.out and not a.keep:
        shutil.rmtree(work)
    if bad:
        print(f"reproduce_run.py: {bad} series differ from the manifest", file=sys.stderr)
        sys.exit(1)
    print(f"reproduce_run.py: every series of {name} to step {stop} is as the manifest records")


if __name__ == "__main__":
    main()
