#!/usr/bin/python3
"""Runs the bad-input corpus (tests/bad_inputs/cases/*/expect.json, written by make_corpus.py).

  tests/bad_inputs/run_corpus.py DYSMAL_RUN SHEAR SCRATCH_DIR [case ...]

For each case, in a scratch copy of its directory: the program must exit with the expected code,
its stderr must contain every expected name (the JSON path, option or file at fault), stdout
must carry no error, no raw library exception may reach the user (nlohmann's "type_error." and
similar, std::stoul's "stoul", "terminate called"), and a refused run must not have created its
output directory. Prints one line per failing case and a count; exit 1 if any failed.
"""
import json
import os
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
RAW = ["type_error.", "parse_error.1", "out_of_range.4", "invalid_argument", "stoul", "stoi",
       "stod", "terminate called", "what():", "basic_string", "std::"]


def main():
    if len(sys.argv) < 4:
        print(__doc__, file=sys.stderr)
        return 2
    exe = {"run": os.path.abspath(sys.argv[1]), "shear": os.path.abspath(sys.argv[2])}
    scratch = os.path.abspath(sys.argv[3])
    only = set(sys.argv[4:])
    cases_dir = os.path.join(HERE, "cases")
    names = sorted(n for n in os.listdir(cases_dir) if not only or n in only)
    failed = []
    shutil.rmtree(scratch, ignore_errors=True)
    for name in names:
        src = os.path.join(cases_dir, name)
        with open(os.path.join(src, "expect.json")) as f:
            e = json.load(f)
        work = os.path.join(scratch, name)
        shutil.copytree(src, work)
        os.remove(os.path.join(work, "expect.json"))
        had_out = os.path.exists(os.path.join(work, "out"))
        try:
            r = subprocess.run([exe[e["app"]]] + e["args"], cwd=work, capture_output=True,
                               text=True, timeout=60)
        except subprocess.TimeoutExpired:
            failed.append(f"{name}: still running after 60 s")
            continue
        problems = []
        if r.returncode != e["exit"]:
            problems.append(f"exit {r.returncode}, expected {e['exit']}")
        for n in e["names"]:
            if n not in r.stderr:
                problems.append(f"message does not name {n!r}")
        if "error" in r.stdout.lower():
            problems.append("an error went to stdout")
        for raw in RAW:
            if raw in r.stderr:
                problems.append(f"raw library text {raw!r} in the message")
        if r.returncode != 0 and not had_out and os.path.exists(os.path.join(work, "out")):
            problems.append("the refused run created its output directory")
        if problems:
            msg = r.stderr.strip().splitlines()
            failed.append(f"{name}: {'; '.join(problems)}\n    stderr: {msg[-1] if msg else ''}")
    for f in failed:
        print(f, file=sys.stderr)
    print(f"{len(names) - len(failed)} of {len(names)} bad-input cases behave as expected")
    if not failed:
        shutil.rmtree(scratch, ignore_errors=True)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
