#!/usr/bin/python3
"""The results policy's two scripts on a tiny study (docs/study.md, "What is kept"):
workflow/scripts/finish_runs.py writes the manifest and removes the raw series and checkpoints of
a finished study, and workflow/scripts/reproduce_run.py reruns holds of a run and finds the same
sha256 for every series, at the run's thread count, for a run written plainly and one written
compressed at 9 digits; a digest changed in the manifest is reported as a difference (exit 1);
finish_runs.py run again keeps the records of the files that are gone; each run's entry names the
commit that holds its series, and workflow/scripts/locate_raw_series.py finds and repairs it;
workflow/scripts/steadiness_from_history.py fills the steadiness columns from those trees.

  finish_reproduce.py SHEAR WORKDIR
"""
import csv
import gzip
import hashlib
import json
import os
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, "..")
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(ROOT, "workflow", "scripts"))
from results_policy import study_breaches  # noqa: E402
from tiny_sweep import tiny_sweep  # noqa: E402

FAILURES = []


def check(ok, what):
    print(f"{'ok' if ok else 'FAIL'}: {what}")
    if not ok:
        FAILURES.append(what)


def run(cmd, **kw):
    return subprocess.run([str(c) for c in cmd], capture_output=True, text=True, **kw)


def main():
    shear, work = sys.argv[1], os.path.abspath(sys.argv[2])
    shutil.rmtree(work, ignore_errors=True)
    res = os.path.join(work, "res")
    os.makedirs(os.path.join(res, "pipelines"))
    observables = [{"type": "wall_stress", "every": 100}, {"type": "health", "every": 500},
                   {"type": "deformation", "every": 500}, {"type": "velocity_profile", "every": 1000},
                   {"type": "snapshots", "every": 4000}]
    for name, output in (("A", None), ("B", {"compress": True, "precision": 9})):
        relax = tiny_sweep(observables=[])
        relax_path = os.path.join(res, "pipelines", f"run_{name}_relax.json")
        json.dump(relax, open(relax_path, "w"))
        p = run([shear, "--config", relax_path, "--out", os.path.join(res, f"relax_{name}"), "--relax-only",
                 "--threads", 1])
        check(p.returncode == 0, f"run {name} relaxed ({p.stderr[-300:] if p.returncode else 'exit 0'})")
        sweep = tiny_sweep(protocol={"checkpoint_every": 0.002}, observables=observables)
        del sweep["scene"]["foam"]
        sweep.pop("foam_relaxation")
        sweep["scene"]["state"] = f"../relax_{name}/relaxed_state.json"
        if output:
            sweep["output"] = output
        sweep_path = os.path.join(res, "pipelines", f"run_{name}_sweep.json")
        json.dump(sweep, open(sweep_path, "w"))
        p = run([shear, "--config", sweep_path, "--out", os.path.join(res, f"run_{name}"), "--threads", 1])
        check(p.returncode == 0, f"run {name} swept ({p.stderr[-300:] if p.returncode else 'exit 0'})")
        with open(os.path.join(res, f"run_{name}", "sweep.log"), "w") as f:  # as sweep.sh keeps it
            f.write(p.stdout + p.stderr)
    # the relaxed state of B is left out, as the workflow's temp() does: reproduce relaxes anew
    os.remove(os.path.join(res, "relax_B", "relaxed_state.json"))
    with open(os.path.join(res, "study_summary.csv"), "w") as f:
        f.write("run,wall_shear_rate\nA,20\n")
    names_b = sorted(os.listdir(os.path.join(res, "run_B")))
    check("wall_stress.csv.gz" in names_b and "wall_stress.csv" not in names_b and "summary.csv" in names_b
          and "velocity_profile.csv" in names_b,
          f"output.compress writes the series compressed, the per-hold tables plain "
          f"({', '.join(n for n in names_b if 'csv' in n)})")
    check(bool(study_breaches(res)), "before finishing, the policy check finds a finished study without a manifest")

    fin = [sys.executable, os.path.join(ROOT, "workflow", "scripts", "finish_runs.py"), "--results", res,
           "--raw-last-in", "test"]
    # A study that git tracks loses nothing: with one series changed since its commit (a run that
    # went on after the last commit of its progress), finish_runs.py refuses and removes nothing.
    git = ["git", "-C", res, "-c", "user.name=test", "-c", "user.email=test@example.com"]
    run(git + ["init", "-q"]), run(git + ["add", "-A"]), run(git + ["commit", "-q", "-m", "study"])
    stress = os.path.join(res, "run_A", "wall_stress.csv")
    original = open(stress).read()
    with open(stress, "a") as f:
        f.write(original.splitlines()[-1] + "\n")
    p = run(fin)
    check(p.returncode != 0 and "not committed as they are" in p.stderr and "run_A/wall_stress.csv" in p.stderr
          and os.path.exists(stress) and not os.path.exists(os.path.join(res, "manifest.json")),
          f"finish_runs.py refuses to remove a series changed since its commit ({p.stderr.strip()[:200]})")
    with open(stress, "w") as f:
        f.write(original)
    p = run(fin)
    check(p.returncode == 0, f"finish_runs.py: {p.stdout.strip() or p.stderr.strip()}")
    left = sorted(os.listdir(os.path.join(res, "run_A")))
    check(not any(n.endswith(".dat") for n in left) and "wall_stress.csv" not in left and "health.csv" not in left
          and "summary.csv" in left and "final_state.json.gz" in left and "final_state.json" not in left
          and "velocity_profile.csv" in left, f"run_A keeps {', '.join(left)}")
    snaps = sorted(os.listdir(os.path.join(res, "run_A", "snapshots")))
    check(snaps and all(n.endswith(".vtp.gz") for n in snaps), f"run_A keeps its snapshots compressed: {snaps}")
    check(study_breaches(res) == [], f"the policy check passes the finished study ({study_breaches(res)[:1]})")
    manifest_path = os.path.join(res, "manifest.json")
    manifest = json.load(open(manifest_path))
    a = next(r for r in manifest["runs"] if r["run"] == "run_A")
    check(".dysmal.lock" not in left and all(f["path"] != ".dysmal.lock" for f in a["files"]),
          "the engine's folder lock is neither kept nor recorded (a record of it as kept fails the policy "
          "check in a clone, where git ignores it)")
    series = [f["path"] for f in a["files"] if "prefixes" in f]
    check(sorted(series) == ["deformation.csv", "foam_shear_rate.csv", "health.csv", "wall_stress.csv"],
          f"the manifest holds run_A's series' digests: {series}")
    check(a["threads"] == [1] and len(a["holds"]) == 2 and a["holds"][0]["end_step"] == 4000,
          f"threads {a['threads']}, hold ends {[h['end_step'] for h in a['holds']]}")
    check(a["engine_commits"] and a["engine_commits"][0] != "", f"the engine commit from the log: {a['engine_commits']}")

    # the compressed state gives back the text the run wrote (the manifest's sha256 of it), and the
    # engine starts a run from it as it is
    rec = next(f for f in a["files"] if f["path"] == "final_state.json")
    gz = os.path.join(res, "run_A", rec["compressed_to"])
    check(not rec["kept"] and hashlib.sha256(gzip.open(gz).read()).hexdigest() == rec["sha256"],
          "final_state.json.gz decodes to the sha256 the manifest records for final_state.json")
    cont = tiny_sweep(protocol={"rates": [20.0], "hold": 0.0004}, observables=[])
    del cont["scene"]["foam"]
    cont.pop("foam_relaxation")
    cont["scene"]["state"] = gz
    cont_path = os.path.join(work, "from_gz.json")
    json.dump(cont, open(cont_path, "w"))
    p = run([shear, "--config", cont_path, "--out", os.path.join(work, "from_gz"), "--threads", 1])
    check(p.returncode == 0, f"a run starts from final_state.json.gz ({p.stderr[-300:] if p.returncode else 'exit 0'})")

    rep = [sys.executable, os.path.join(ROOT, "workflow", "scripts", "reproduce_run.py"), "--manifest",
           manifest_path, "--shear", shear]
    for run_name, cut in (("A", ["--holds", "2"]), ("B", ["--holds", "1"]), ("B", ["--probe"])):
        p = run(rep + ["--run", run_name] + cut)
        same = p.stdout.count("same ")
        check(p.returncode == 0 and same == 4, f"rerun of {run_name} {' '.join(cut)}: exit {p.returncode}, "
              f"{same} of 4 series the same sha256{(' ' + p.stdout + p.stderr) if p.returncode else ''}")

    # a changed digest must be found
    bad = json.load(open(manifest_path))
    rec = next(f for f in next(r for r in bad["runs"] if r["run"] == "run_A")["files"] if f["path"] == "health.csv")
    rec["prefixes"]["hold_1"]["sha256"] = "0" * 64
    bad_path = os.path.join(res, "manifest_tampered.json")
    json.dump(bad, open(bad_path, "w"))
    p = run([sys.executable, os.path.join(ROOT, "workflow", "scripts", "reproduce_run.py"), "--manifest", bad_path,
             "--shear", shear, "--run", "A", "--holds", "1"])
    check(p.returncode == 1 and "DIFFERS  health.csv" in p.stdout and p.stdout.count("same ") == 3,
          f"a changed digest is reported: exit {p.returncode}")
    os.remove(bad_path)

    # finishing again keeps the records of what is gone
    p = run(fin)
    again = json.load(open(manifest_path))
    a2 = next(r for r in again["runs"] if r["run"] == "run_A")
    check(p.returncode == 0 and a2["files"] == a["files"], "finish_runs.py run again keeps every record as it was")
    check(again["raw_series_last_in"] == "test" and {r.get("raw_series_last_in") for r in again["runs"]} == {"test"},
          f"each run's entry names the commit of its series, the study's field their one commit "
          f"({again['raw_series_last_in']})")
    # a run finished in a later call names its own commit; the others keep theirs
    p = run(fin[:-1] + ["other", "--runs", "run_B"])
    later = json.load(open(manifest_path))
    commits = {r["run"]: r.get("raw_series_last_in") for r in later["runs"]}
    check(p.returncode == 0 and commits == {"run_A": "test", "run_B": "other"}
          and later["raw_series_last_in"] == "per run",
          f"finish_runs.py --runs run_B --raw-last-in other: {commits}, study {later['raw_series_last_in']!r}")
    # locate_raw_series.py finds the commit that holds the series as recorded ("test" and "other"
    # are no commits; the repository's HEAD, "study", holds both runs' series as they were)
    locate = [sys.executable, os.path.join(ROOT, "workflow", "scripts", "locate_raw_series.py"), manifest_path]
    head = run(["git", "-C", res, "rev-parse", "HEAD"]).stdout.strip()
    p = subprocess.run(locate, capture_output=True, text=True, cwd=res)
    check(p.returncode == 1 and p.stdout.count(f"found, ") == 2 and head[:10] in p.stdout,
          f"locate_raw_series.py reports the misnamed commits and finds HEAD ({p.stdout.strip()[:200]})")
    p = subprocess.run(locate + ["--write"], capture_output=True, text=True, cwd=res)
    fixed = json.load(open(manifest_path))
    check(p.returncode == 0 and {r["raw_series_last_in"] for r in fixed["runs"]} == {head}
          and fixed["raw_series_last_in"] == head,
          f"locate_raw_series.py --write names HEAD for both runs and the study ({p.stdout.strip()[-120:]})")
    p = subprocess.run(locate, capture_output=True, text=True, cwd=res)
    check(p.returncode == 0 and p.stdout.count(": ok, ") == 2, f"and then finds them ok ({p.stdout.strip()[:160]})")
    # steadiness_from_history.py fills the steadiness columns from the trees the entries name and
    # takes the series away again
    scripts = os.path.join(ROOT, "workflow", "scripts")
    summary = os.path.join(res, "study_summary.csv")
    p = run([sys.executable, os.path.join(scripts, "summarize.py"), "--results", res, "--runs", "A", "B",
             "--out", summary])
    blank = [r["steady"] for r in csv.DictReader(open(summary))] if p.returncode == 0 else None
    p = run([sys.executable, os.path.join(scripts, "steadiness_from_history.py"), "--results", res], cwd=res)
    rows = list(csv.DictReader(open(summary)))
    gone = not any(os.path.exists(os.path.join(res, r, "wall_stress.csv")) for r in ("run_A", "run_B"))
    check(p.returncode == 0 and blank and set(blank) == {""} and rows and all(r["steady"] in ("yes", "no") for r in rows)
          and gone, f"steadiness_from_history.py fills {len(rows)} holds' steadiness from HEAD's series, which it "
                    f"removes again ({(p.stdout + p.stderr).strip()[-200:]})")
    if FAILURES:
        sys.exit(f"{len(FAILURES)} check(s) failed")
    shutil.rmtree(work)


if __name__ == "__main__":
    main()
