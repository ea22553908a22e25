"""Reading the engine's CSV files for the workflow's scripts: each file starts with a
`# dysmal <what> pipeline_hash=...` line, then a header row (docs/shear.md).

A series may be written compressed (`output.compress`: `<name>.csv.gz`), and a finished study
keeps no raw series at all (docs/study.md, "What is kept"): what its figures and tables take from
them is kept in each run's `derived.json.gz`, written by `derived()` below while the series are there
and read back from it once they are gone."""
import gzip
import json
import math
import os
import sys

# The readers are the package's (python/dysmal/io.py, pure Python: no build needed).
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "python"))
from dysmal.io import open_text, series_path  # noqa: E402,F401
from dysmal.io import read_rows as read_csv  # noqa: E402,F401  (rows of {column: text})


DERIVED = "derived.json.gz"  # gzip-compressed JSON: zcat shows it


class MissingSeries(SystemExit):
    pass


def _clean(value):
    """JSON has no NaN or infinity: they are kept as strings and read back as floats."""
    if isinstance(value, float) and not math.isfinite(value):
        return repr(value)
    if isinstance(value, dict):
        return {k: _clean(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_clean(v) for v in value]
    return value


def _restore(value):
    if isinstance(value, str) and value in ("nan", "inf", "-inf"):
        return float(value)
    if isinstance(value, dict):
        return {k: _restore(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_restore(v) for v in value]
    return value


def derived(run_dir, key, needs, compute):
    """A quantity that a script computes from a run's raw series (`needs`: their file names in
    run_dir), under a `key` that names the script, the quantity and its parameters. With every
    series it needs in the folder, it is computed, and run_dir/derived.json.gz records it (rewritten
    only when the value changes). Without them (a finished study whose series are not in git), it
    is read from there; a key that is not there stops the script with what to do."""
    cache_path = os.path.join(run_dir, DERIVED)
    cache = {}
    if os.path.exists(cache_path):
        with gzip.open(cache_path, "rt") as f:
            cache = json.load(f)
    if all(series_path(os.path.join(run_dir, n)) for n in needs):
        value = _clean(compute())
        # (a value of None, "none found", is a record too: `key not in cache` keeps it)
        if key not in cache or cache[key] != value:
            cache[key] = value
            tmp = cache_path + ".tmp"
            # mtime 0: the same cache gives the same bytes, whenever it is written
            with open(tmp, "wb") as raw, gzip.GzipFile(fileobj=raw, mode="wb", mtime=0) as f:
                f.write((json.dumps(cache, indent=0, sort_keys=True) + "\n").encode())
            os.replace(tmp, cache_path)
        return _restore(value)
    if key in cache:
        return _restore(cache[key])
    missing = [n for n in needs if not series_path(os.path.join(run_dir, n))]
    raise MissingSeries(
        f"error: {run_dir}: {', '.join(missing)} not here, and {DERIVED} has no '{key}'. The raw "
        f"series of a finished study are not kept in git (docs/study.md, 'What is kept'): rerun "
        f"them with workflow/scripts/reproduce_run.py --manifest {os.path.dirname(run_dir.rstrip('/')) or '.'}"
        f"/manifest.json --run {os.path.basename(run_dir.rstrip('/'))}, or ask for a quantity the "
        f"study's scripts computed before the series went.")
