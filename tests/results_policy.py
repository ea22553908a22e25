#!/usr/bin/python3
"""The results policy (docs/study.md, "What is kept"), checked on the repository's tree.

A study folder under workflow/results/ is finished when every run_* in it has its final state
and the folder has study_summary.csv. A finished study must have a manifest.json (written by
workflow/scripts/finish_runs.py) listing every run; a study in progress may have one listing the
runs finished so far. A run the manifest lists keeps no raw time series (an engine CSV whose
first column is `step`, plain or .csv.gz) nor checkpoint (*.dat, or *.dat.gz as packed for a commit), keeps its states and snapshots
gzip-compressed, and has every file its manifest says is kept. A run in progress keeps what it
needs to resume; its raw series and checkpoints may add up to IN_PROGRESS_MB over all such runs.
The other files git tracks outside .git must add up to at most LIMIT_MB, not counting the
studies named in PENDING (finished before the policy and not yet brought under it, each with its
reason; none is now).

First the check is run on planted trees, where it must fail for each kind of breach and pass on
a clean one; then on the repository.

  results_policy.py [REPO_ROOT]
"""
import json
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "workflow", "scripts"))
from finish_runs import COMPRESSED_KEPT, KEEP_NAMES, is_series  # noqa: E402  (the policy's own definition of a raw series)

# 60 MB from 2026-12-22 (the results policy's first limit, a clone of 636 MB brought to 54 MB);
# 75 MB from 2026-12-24: the round's owed studies at about 0.5 MB per finished 240-bubble run
# (docs/study.md, "What is kept": the limits); 95 MB from 2026-12-25: the owed studies' runs at
# the sizes their finished kinds measured (about 14 MB; the 2026-12-24 estimate of 10 MB for the
# runs then owed was 50 % low) on a tree of 74.8 MB.
LIMIT_MB = 95.0
# What runs not yet under the policy hold of raw series and checkpoints (a study in progress: what
# a fresh clone needs to resume it, removed when the run is finished) is held to its own limit and
# not counted in LIMIT_MB: a 40-s run's series alone grow to about 14 MB before it ends.
IN_PROGRESS_MB = 30.0
# Studies finished before the policy and not yet brought under it, each with its reason (none now:
# the last two were brought under it on 2026-12-22).
PENDING = {}


def has_final_state(run_dir):
    return any(os.path.exists(os.path.join(run_dir, n)) for n in ("final_state.json", "final_state.json.gz"))


def tracked_files(root):
    """The paths git tracks under root (relative), or None where root is not a git checkout."""
    try:
        names = subprocess.run(["git", "-C", root, "ls-files", "-z"], capture_output=True, check=True).stdout
    except (OSError, subprocess.CalledProcessError):
        return None
    return {n for n in names.decode().split("\0") if n}


def study_breaches(study, root=None, tracked=None):
    """What breaks the policy in one study folder (an empty list when nothing does).

    A finished study (study_summary.csv, and every run has its final state) must have a manifest
    listing every run. A study in progress may have one too, listing the runs finished so far
    (finish_runs.py --runs). Every run the manifest lists is held to the finished run's rules: no
    checkpoint, no raw series, its states and snapshots compressed, every file the manifest says
    is kept present and, in a git checkout (`tracked`: the paths git tracks under `root`),
    tracked: an ignored file (snapshots/ is, in workflow/results/.gitignore) is here in the
    working tree and missing from every clone."""
    runs = sorted(d for d in os.listdir(study) if d.startswith("run_") and os.path.isdir(os.path.join(study, d)))
    finished = bool(runs) and os.path.exists(os.path.join(study, "study_summary.csv")) and all(
        has_final_state(os.path.join(study, r)) for r in runs)
    manifest_path = os.path.join(study, "manifest.json")
    if not os.path.exists(manifest_path):
        if finished:
            return [f"{study}: finished (every run has its final state) but has no manifest.json: "
                    f"run workflow/scripts/finish_runs.py --results {study}"]
        return []
    out = []
    with open(manifest_path) as f:
        manifest = json.load(f)
    listed = {r["run"]: r for r in manifest.get("runs", [])}
    for r in runs:
        rd = os.path.join(study, r)
        entry = listed.get(r)
        if entry is None:
            if finished:
                out.append(f"{manifest_path}: no entry for {r}")
            continue
        for here, _, names in os.walk(rd):
            for n in names:
                p = os.path.join(here, n)
                if n.endswith(".dat") or n.endswith(".dat.gz"):
                    out.append(f"{p}: a checkpoint in a finished run")
                elif is_series(p) and n not in KEEP_NAMES:
                    out.append(f"{p}: a raw time series in a finished run")
                elif COMPRESSED_KEPT.fullmatch(n):
                    out.append(f"{p}: a state or snapshot kept uncompressed in a finished run")
        for rec in entry["files"]:
            if rec["kept"] and not os.path.exists(os.path.join(rd, rec["path"])):
                out.append(f"{rd}/{rec['path']}: the manifest says it is kept, and it is not there")
            elif rec["kept"] and tracked is not None and \
                    os.path.relpath(os.path.join(rd, rec["path"]), root) not in tracked:
                out.append(f"{rd}/{rec['path']}: the manifest says it is kept, and git does not track it, so a "
                           f"clone lacks it (git add -f it: snapshots/ is ignored)")
        if not any(not rec["kept"] for rec in entry["files"]):
            out.append(f"{manifest_path}: {r} records no raw series (their digests are what reproduces them)")
    return out


def in_progress(root, rel, listed_runs):
    """Whether tracked file rel is a raw series or checkpoint of a run its study's manifest does
    not list yet (listed_runs caches each study's listed runs)."""
    parts = rel.split("/")
    if len(parts) < 5 or parts[:2] != ["workflow", "results"] or not parts[3].startswith("run_"):
        return False
    name, path = parts[-1], os.path.join(root, rel)
    if not (name.endswith(".dat") or name.endswith(".dat.gz") or (is_series(path) and name not in KEEP_NAMES)):
        return False
    if parts[2] not in listed_runs:
        manifest = os.path.join(root, "workflow", "results", parts[2], "manifest.json")
        runs = set()
        if os.path.exists(manifest):
            with open(manifest) as f:
                runs = {r["run"] for r in json.load(f).get("runs", [])}
        listed_runs[parts[2]] = runs
    return parts[3] not in listed_runs[parts[2]]


def tracked_mb(root, exclude):
    """MB git tracks outside the excluded studies and outside runs in progress, MB per excluded
    study, and MB of the runs in progress' raw series and checkpoints."""
    try:
        names = subprocess.run(["git", "-C", root, "ls-files", "-z"], capture_output=True, check=True).stdout
    except (OSError, subprocess.CalledProcessError):
        return None, {}, None
    total, transient, by_excluded, listed = 0, 0, {k: 0 for k in exclude}, {}
    for n in names.decode().split("\0"):
        if not n:
            continue
        p = os.path.join(root, n)
        if not os.path.isfile(p):
            continue
        size = os.path.getsize(p)
        hit = next((k for k in exclude if n == k or n.startswith(k + "/")), None)
        if hit:
            by_excluded[hit] += size
        elif in_progress(root, n, listed):
            transient += size
        else:
            total += size
    return total / 1e6, {k: v / 1e6 for k, v in by_excluded.items()}, transient / 1e6


def check_tree(root, limit_mb=LIMIT_MB, pending=PENDING, in_progress_mb=IN_PROGRESS_MB):
    breaches = []
    results = os.path.join(root, "workflow", "results")
    tracked = tracked_files(root)
    if os.path.isdir(results):
        for d in sorted(os.listdir(results)):
            rel = f"workflow/results/{d}"
            if os.path.isdir(os.path.join(results, d)) and rel not in pending:
                breaches += study_breaches(os.path.join(results, d), root, tracked)
    mb, excluded, transient = tracked_mb(root, pending)
    if mb is not None and mb > limit_mb:
        breaches.append(f"{root}: the files git tracks add up to {mb:.1f} MB outside the pending studies, "
                        f"over the policy's {limit_mb:g} MB")
    if transient is not None and transient > in_progress_mb:
        breaches.append(f"{root}: the runs in progress hold {transient:.1f} MB of raw series and checkpoints, "
                        f"over the policy's {in_progress_mb:g} MB for them: finish a run "
                        f"(workflow/scripts/finish_runs.py --runs) before committing more")
    return breaches, mb, excluded, transient


def write(path, text):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        f.write(text)


def planted(tmp, kind):
    """A small repository with one finished study, clean or with one breach of `kind`."""
    root = os.path.join(tmp, kind)
    study = os.path.join(root, "workflow", "results", "s")
    run = os.path.join(study, "run_A")
    write(os.path.join(study, "study_summary.csv"), "run,wall_shear_rate\nA,1\n")
    write(os.path.join(run, "final_state.json.gz" if kind != "uncompressed" else "final_state.json"), "{}\n")
    write(os.path.join(run, "summary.csv"), "# dysmal summary pipeline_hash=0\nwall_shear_rate,hold_end_time\n1,1\n")
    files = [{"path": "final_state.json.gz", "kept": True}, {"path": "summary.csv", "kept": True},
             {"path": "wall_stress.csv", "kept": False}]
    if kind != "no_manifest":
        write(os.path.join(study, "manifest.json"), json.dumps({"runs": [{"run": "run_A", "files": files}]}))
    if kind == "checkpoint":
        write(os.path.join(run, "checkpoint.dat"), "x")
    if kind == "packed_checkpoint":
        write(os.path.join(run, "checkpoint.dat.gz"), "x")
    if kind == "series":
        write(os.path.join(run, "wall_stress.csv"), "# dysmal wall_stress pipeline_hash=0\nstep,time,stress_mean\n0,0,0\n")
    if kind == "kept_missing":
        os.remove(os.path.join(run, "summary.csv"))
    if kind in ("kept_untracked", "kept_forced"):
        # a kept hold-end snapshot under an ignored folder: a breach until it is added with -f
        write(os.path.join(root, ".gitignore"), "snapshots/\n")
        write(os.path.join(run, "snapshots", "snap_1.vtp.gz"), "x")
        files.append({"path": "snapshots/snap_1.vtp.gz", "kept": True})
        write(os.path.join(study, "manifest.json"), json.dumps({"runs": [{"run": "run_A", "files": files}]}))
    if kind == "uncompressed":
        files[0]["path"] = "final_state.json"
        write(os.path.join(study, "manifest.json"), json.dumps({"runs": [{"run": "run_A", "files": files}]}))
    if kind in ("in_progress", "in_progress_series"):
        # a second run still going: its checkpoint and series stay; run_A, finished, is listed
        other = os.path.join(study, "run_B")
        write(os.path.join(other, "checkpoint.dat"), "x")
        write(os.path.join(other, "checkpoint.dat.gz"), "x")
        write(os.path.join(other, "wall_stress.csv"), "# dysmal wall_stress pipeline_hash=0\nstep,time,stress_mean\n0,0,0\n")
        os.remove(os.path.join(study, "study_summary.csv"))
        if kind == "in_progress_series":
            write(os.path.join(run, "wall_stress.csv"), "# dysmal wall_stress pipeline_hash=0\nstep,time,stress_mean\n0,0,0\n")
    if kind == "big":
        write(os.path.join(root, "big.bin"), "x" * 2_000_000)
    if kind in ("in_progress_big", "in_progress_huge"):
        # a run still going whose series are larger than the tree's limit: counted apart, up to theirs
        other = os.path.join(study, "run_B")
        rows = "".join(f"{k},0,0\n" for k in range(120_000 if kind == "in_progress_big" else 400_000))
        write(os.path.join(other, "wall_stress.csv"), "# dysmal wall_stress pipeline_hash=0\nstep,time,stress_mean\n" + rows)
        os.remove(os.path.join(study, "study_summary.csv"))
    subprocess.run(["git", "init", "-q", root], check=True)
    subprocess.run(["git", "-C", root, "add", "-A"], check=True)
    if kind == "kept_forced":
        subprocess.run(["git", "-C", root, "add", "-f", "workflow/results/s/run_A/snapshots"], check=True)
    return root


def main():
    repo = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), ".."))
    failures = 0
    with tempfile.TemporaryDirectory() as tmp:
        for kind in ["clean", "in_progress", "checkpoint", "packed_checkpoint", "series", "no_manifest", "kept_missing", "kept_untracked", "kept_forced", "uncompressed",
                     "in_progress_series", "big", "in_progress_big", "in_progress_huge"]:
            breaches, _, _, _ = check_tree(planted(tmp, kind), limit_mb=1.0, pending={}, in_progress_mb=2.0)
            ok = (not breaches) if kind in ("clean", "in_progress", "in_progress_big", "kept_forced") else bool(breaches)
            failures += not ok
            print(f"{'ok' if ok else 'FAIL'}: planted {kind}: {breaches[0] if breaches else 'passes'}")
    breaches, mb, excluded, transient = check_tree(repo)
    for b in breaches:
        print(f"FAIL: {b}")
    failures += len(breaches)
    if mb is not None:
        print(f"tracked tree: {mb:.1f} MB outside the pending studies and the runs in progress (limit "
              f"{LIMIT_MB:g} MB); the runs in progress' series and checkpoints {transient:.1f} MB (limit "
              f"{IN_PROGRESS_MB:g} MB); pending: " + ", ".join(f"{k} {v:.1f} MB" for k, v in excluded.items()))
    else:
        print("tracked tree: not a git checkout, size not measured")
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
