#!/usr/bin/python3
"""Checks, and where asked repairs, the commit each finished run's manifest entry names as the
one whose tree last holds its raw series (docs/study.md, "What is kept").

A manifest names that commit once for the study (`raw_series_last_in`) and, since 2026-12-25, once
per run. A study whose runs were finished in several calls (`finish_runs.py --runs`) had its
runs' series in different trees, and the study's one field could name a tree that holds only
some of them. For every run of each manifest given, this takes the commit the run's entry (or
else the study) names and checks that its tree holds every raw series the manifest records as
removed, with the recorded sha256. Where it does not, it looks through the history of the run's
series (`git log` of their paths) for the newest commit whose tree holds them all as recorded.

  locate_raw_series.py MANIFEST [MANIFEST ...] [--write]

It prints one line per run: ok (the named commit holds them), found (another commit does), or
none (no commit holds them: series removed before they were committed, e.g. with
--allow-uncommitted; the manifest's digests are then the only record). --write puts each found
commit into the run's entry (`raw_series_last_in`), and "none" where no commit holds them; the
study's field then names their one commit, or says "per run". Exit 1 when a run's named commit
does not hold its series and --write was not given (a run recorded as "none" that no commit holds
is not one).
"""
import argparse
import hashlib
import json
import os
import subprocess
import sys


def git(*args, binary=False):
    p = subprocess.run(["git", *args], capture_output=True)
    if p.returncode != 0:
        return None
    return p.stdout if binary else p.stdout.decode().strip()


def raw_files(entry):
    """The run's files the manifest records as removed raw series (they carry prefix digests)."""
    return [f for f in entry["files"] if not f.get("kept", True) and "prefixes" in f]


def holds(commit, folder, files):
    """Whether the commit's tree holds every file with its recorded sha256."""
    if not commit or commit == "none":
        return False
    for f in files:
        data = git("show", f"{commit}:{folder}/{f['path']}", binary=True)
        if data is None or hashlib.sha256(data).hexdigest() != f["sha256"]:
            return False
    return True


def search(folder, files):
    """The newest commit whose tree holds them all, among the commits that touched the first."""
    log = git("log", "--format=%H", "--", f"{folder}/{files[0]['path']}") or ""
    for commit in log.split():
        if holds(commit, folder, files):
            return commit
    return None


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("manifests", nargs="+")
    ap.add_argument("--write", action="store_true", help="record each run's commit in its entry")
    a = ap.parse_args()
    wrong = 0
    for path in a.manifests:
        with open(path) as f:
            manifest = json.load(f)
        results = os.path.relpath(os.path.dirname(os.path.abspath(path)),
                                  git("rev-parse", "--show-toplevel") or ".")
        changed = False
        for entry in manifest["runs"]:
            files = raw_files(entry)
            if not files:
                continue
            folder = f"{results}/{entry['run']}"
            named = entry.get("raw_series_last_in") or manifest.get("raw_series_last_in")
            if holds(named, folder, files):
                print(f"{folder}: ok, {len(files)} series in {named[:10]}")
                if entry.get("raw_series_last_in") != named:
                    entry["raw_series_last_in"] = named
                    changed = True
                continue
            found = search(folder, files)
            if found:
                print(f"{folder}: found, {len(files)} series in {found[:10]} (the manifest names {str(named)[:10]})")
            else:
                print(f"{folder}: none, no commit holds its {len(files)} series as recorded "
                      f"(the manifest names {str(named)[:10]})")
            if found or named != "none":  # "none", already recorded, is the known state
                wrong += 1
                entry["raw_series_last_in"] = found or "none"
                changed = True
        named = {e["raw_series_last_in"] for e in manifest["runs"] if e.get("raw_series_last_in")}
        if changed and len(named) > 1:  # the study's one field can no longer name them all
            manifest["raw_series_last_in"] = "per run"
        elif changed and named:
            manifest["raw_series_last_in"] = named.pop()
        if a.write and changed:
            with open(path + ".tmp", "w") as f:
                json.dump(manifest, f, indent=1)
                f.write("\n")
            os.replace(path + ".tmp", path)
            print(f"{path}: written")
    if wrong and not a.write:
        sys.exit(1)


if __name__ == "__main__":
    main()
