"""Reading the engine's CSV files for the workflow's scripts: each file starts with a
`# dysmal <what> pipeline_hash=...` line, then a header row (docs/shear.md)."""
import csv


def read_csv(path):
    """The rows of one of the engine's CSV files as dicts, the comment line left out."""
    with open(path) as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))
