#!/usr/bin/python3
"""Packs each unfinished run's checkpoint for a commit (docs/study.md, "What is kept").

A study in progress keeps in git what a fresh clone needs to resume it, and the checkpoint is
most of that: 1.7 MB for a 240-bubble foam, 0.72 MB gzip-compressed. This writes
RUN/checkpoint.dat.gz beside every RUN/checkpoint.dat of a run that has no final state yet; git
tracks the .gz (the plain file is ignored), and workflow/scripts/sweep.sh unpacks it when a run
folder has no checkpoint.dat of its own. The checkpoint is read once (the engine replaces it by
a rename, so the bytes read are one whole checkpoint even while the run goes on), compressed
with a fixed gzip header (no name, no time, so the same checkpoint gives the same bytes), decoded
again and compared with what was read before the .gz replaces the previous one.

  pack_checkpoints.py RESULTS [RESULTS ...]

Prints one line per run packed or skipped; exits 1 if a RESULTS folder does not exist or a
packed file does not decode to its checkpoint.
"""
import gzip
import hashlib
import os
import sys


def fail(msg):
    print(f"pack_checkpoints.py: error: {msg}", file=sys.stderr)
    sys.exit(1)


def has_final_state(run_dir):
    return any(os.path.exists(os.path.join(run_dir, n)) for n in ("final_state.json", "final_state.json.gz"))


def pack(run_dir):
    """Packs run_dir/checkpoint.dat; returns (plain bytes, packed bytes), or None if it has none."""
    src = os.path.join(run_dir, "checkpoint.dat")
    if not os.path.exists(src):
        return None
    with open(src, "rb") as f:
        data = f.read()
    packed = gzip.compress(data, compresslevel=9, mtime=0)
    if hashlib.sha256(gzip.decompress(packed)).digest() != hashlib.sha256(data).digest():
        fail(f"{src}: the packed bytes do not decode to the checkpoint")
    dst = os.path.join(run_dir, "checkpoint.dat.gz")
    with open(dst + ".tmp", "wb") as f:
        f.write(packed)
        f.flush()
        os.fsync(f.fileno())
    os.replace(dst + ".tmp", dst)
    return len(data), len(packed)


def main(argv):
    if not argv or argv[0] in ("-h", "--help"):
        print(__doc__)
        return 0 if argv else 2
    for results in argv:
        if not os.path.isdir(results):
            fail(f"{results}: no such results folder")
        runs = sorted(d for d in os.listdir(results) if d.startswith("run_") and os.path.isdir(os.path.join(results, d)))
        for r in runs:
            rd = os.path.join(results, r)
            if has_final_state(rd):
                print(f"{rd}: finished (its checkpoints go with finish_runs.py), skipped")
                continue
            sizes = pack(rd)
            if sizes is None:
                print(f"{rd}: no checkpoint.dat, skipped")
            else:
                series = sum(os.path.getsize(os.path.join(rd, n)) for n in os.listdir(rd)
                             if n.endswith(".csv.gz") or n.endswith(".csv"))
                print(f"{rd}: checkpoint.dat.gz written, {sizes[0] / 1e6:.2f} -> {sizes[1] / 1e6:.2f} MB; "
                      f"with its CSV files {(sizes[1] + series) / 1e6:.1f} MB to commit "
                      f"(tests/results_policy.py holds runs in progress to IN_PROGRESS_MB together)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
