#!/usr/bin/python3
"""workflow/scripts/study_csv.py's derived(): what a script takes from a run's raw series is read
back, the same, once the series are gone. Checked on a made-up run folder for three values: a
number, a list, and None (a quantity whose answer is "none found", such as an onset of region D
that never comes). A key never computed stops the script (MissingSeries) rather than answering.
  derived_check.py WORKDIR"""
import os
import shutil
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(ROOT, "workflow", "scripts"))
from check_report import finish  # noqa: E402
from study_csv import MissingSeries, derived  # noqa: E402


def main():
    work = os.path.abspath(sys.argv[1])
    shutil.rmtree(work, ignore_errors=True)
    run = os.path.join(work, "run_A")
    os.makedirs(run)
    series = os.path.join(run, "deformation.csv")
    with open(series, "w") as f:
        f.write("step,time,nematic_order\n0,0,0.95\n")
    values = {"number": 0.25, "list": [1.5, None, 3], "none": None}
    failures = []
    for name, value in values.items():
        got = derived(run, f"check.{name}", ["deformation.csv"], lambda v=value: v)
        if got != value:
            failures.append(f"{name}: with the series, derived() gave {got!r}, not {value!r}")
    os.remove(series)
    for name, value in values.items():
        try:
            got = derived(run, f"check.{name}", ["deformation.csv"], lambda: "computed again")
        except MissingSeries:
            failures.append(f"{name}: without the series, derived() has no record of {value!r}")
            continue
        if got != value:
            failures.append(f"{name}: without the series, derived() read back {got!r}, not {value!r}")
    try:
        derived(run, "check.never", ["deformation.csv"], lambda: 1.0)
        failures.append("a key never computed, without the series, did not stop the script")
    except MissingSeries:
        pass
    finish(failures, "derived(): a number, a list and None read back the same once the series are gone; "
           "an unrecorded key stops", work)


if __name__ == "__main__":
    main()
