#!/usr/bin/python3
"""workflow/scripts/make_pipeline.py, checked against what a study config asks for (issue 10):
the study's preset replaces the run's own integrator and film stiffness (the engine then fills
them in, and `shear --check` accepts the result), preset_for and protocol_for change single
runs, foam_for changes one run's foam keys (a second seed), the sweep pipeline starts from the relaxed state (no generator, no relaxation) and the
run's physics (materials, forces' other keys, post-step) is untouched. The study file is JSON
here, so the test needs no PyYAML.
  workflow_pipelines.py SHEAR WORKDIR"""
import json
import os
import shutil
import subprocess
import sys
from check_report import finish  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def main():
    shear, work = sys.argv[1], sys.argv[2]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    study = {"name": "t", "preset": "fast", "preset_for": {"II": "seed"}, "threads": 1,
             "protocol": {"rates": [116, 11.6], "hold_strain": 2, "hold_min": 0.2, "hold_max": 1.0},
             "protocol_for": {"V": {"rates": [11.6]}},
             "foam_for": {"V": {"seed": 8}},
             "observables": {"layering": {"series_every": 5000}},
             "post_step_add": [{"type": "breakup", "critical_capillary": 0.5}]}
    with open(os.path.join(work, "study.json"), "w") as f:
        json.dump(study, f)
    failures = []

    def check(cond, what):
        if not cond:
            failures.append(what)

    made = {}
    for run in ("I", "II", "V"):
        relax, sweep = (os.path.join(work, f"run_{run}_{k}.json") for k in ("relax", "sweep"))
        subprocess.run(["/usr/bin/python3", os.path.join(ROOT, "workflow/scripts/make_pipeline.py"),
                        "--run", os.path.join(ROOT, f"examples/runs/run_{run}.json"), "--study",
                        os.path.join(work, "study.json"), "--shear", shear, "--relax", relax, "--sweep", sweep,
                        "--state", f"../relax_{run}/relaxed_state.json", "--name", run], check=True)
        with open(relax) as f:
            r = json.load(f)
        with open(sweep) as f:
            s = json.load(f)
        with open(os.path.join(ROOT, f"examples/runs/run_{run}.json")) as f:
            base = json.load(f)
        made[run] = (r, s)
        want = "seed" if run == "II" else "fast"
        check(r["preset"] == want and s["preset"] == want, f"{run}: preset {r.get('preset')}, want {want}")
        check("dt" not in r["integrator"], f"{run}: the run's dt was left beside the preset")
        for f_ in r["forces"]:
            if f_["type"] in ("segment_contact", "wall_contact"):  # fast sets k_e; seed leaves the run's
                check(("k_e" in f_) == (want == "seed"), f"{run}: {f_['type']} k_e {f_.get('k_e')} with {want}")
        check(r["materials"] == base["materials"], f"{run}: materials changed")
        check(r["post_step"] == base["post_step"], f"{run}: post_step changed")
        check(s["post_step"] == base["post_step"] + study["post_step_add"],
              f"{run}: the sweep's post_step is {s['post_step']}, not the run's plus post_step_add")
        check([f_["type"] for f_ in r["forces"]] == [f_["type"] for f_ in base["forces"]], f"{run}: forces changed")
        check(s["scene"].get("state") == f"../relax_{run}/relaxed_state.json" and "foam" not in s["scene"],
              f"{run}: the sweep does not start from the relaxed state")
        check("foam_relaxation" not in s, f"{run}: the sweep would relax again")
        check(r["protocol"]["rates"] == ([11.6] if run == "V" else [116, 11.6]), f"{run}: rates {r['protocol']['rates']}")
        check(r["protocol"]["hold_min"] == 0.2, f"{run}: protocol keys lost")
        want_seed = 8 if run == "V" else base["scene"]["foam"]["seed"]
        check(r["scene"]["foam"]["seed"] == want_seed and
              {k: v for k, v in r["scene"]["foam"].items() if k != "seed"} ==
              {k: v for k, v in base["scene"]["foam"].items() if k != "seed"},
              f"{run}: foam {r['scene']['foam']}, want the run's with seed {want_seed} (foam_for)")
        lay = [o for o in r["observables"] if o["type"] == "layering"]
        check(len(lay) == 1 and lay[0]["series_every"] == 5000 and lay[0]["bins"] == 60,
              f"{run}: layering settings not merged into the run's own: {lay}")
        check("output" not in r, f"{run}: the run's output.dir was kept")
        out = subprocess.run([shear, "--config", sweep, "--check"], capture_output=True, text=True,
                             cwd=os.path.dirname(sweep))
        check(out.returncode == 0 or "relaxed_state" in out.stderr,
              f"{run}: shear --check refused the sweep pipeline for another reason than its missing state: {out.stderr.strip()}")
        out = subprocess.run([shear, "--config", relax, "--check"], capture_output=True, text=True)
        check(out.returncode == 0, f"{run}: shear --check refused the relaxation pipeline: {out.stderr.strip()}")
        if out.returncode == 0:
            resolved = json.loads(out.stdout[out.stdout.index("{"):out.stdout.rindex("}") + 1])
            dt = resolved["integrator"]["dt"]
            k_e = [f_["k_e"] for f_ in resolved["forces"] if f_["type"] == "segment_contact"][0]
            check((dt, k_e) == ((1e-6, 1e5) if run == "II" else (2e-6, 1e4)), f"{run}: resolved dt {dt}, k_e {k_e}")
    # relax_dt: the relaxation's time step, the sweep's left as the run's (a study without a
    # preset); refused beside a preset.
    study2 = {"name": "p", "threads": 1, "relax_dt": 5e-7,
              "protocol": {"rates": [11.6], "hold_strain": 2}}
    with open(os.path.join(work, "study2.json"), "w") as f:
        json.dump(study2, f)
    run_file = os.path.join(ROOT, "examples/polydisperse/lognormal_035.json")
    relax, sweep = os.path.join(work, "p_relax.json"), os.path.join(work, "p_sweep.json")
    cmd = ["/usr/bin/python3", os.path.join(ROOT, "workflow/scripts/make_pipeline.py"), "--run", run_file,
           "--study", os.path.join(work, "study2.json"), "--shear", shear, "--relax", relax, "--sweep", sweep,
           "--state", "../relax_p/relaxed_state.json", "--name", "p"]
    subprocess.run(cmd, check=True)
    with open(relax) as f:
        r = json.load(f)
    with open(sweep) as f:
        s = json.load(f)
    with open(run_file) as f:
        base_dt = json.load(f)["integrator"]["dt"]
    check(r["integrator"]["dt"] == 5e-7, f"relax_dt: the relaxation's dt is {r['integrator'].get('dt')}, want 5e-7")
    check(s["integrator"]["dt"] == base_dt, f"relax_dt: the sweep's dt is {s['integrator'].get('dt')}, want {base_dt}")
    out = subprocess.run([shear, "--config", relax, "--check"], capture_output=True, text=True)
    check(out.returncode == 0, f"relax_dt: shear --check refused the relaxation: {out.stderr.strip()}")
    study2["preset"] = "seed"
    with open(os.path.join(work, "study2.json"), "w") as f:
        json.dump(study2, f)
    out = subprocess.run(cmd, capture_output=True, text=True)
    check(out.returncode != 0 and "relax_dt with a preset" in out.stderr,
          f"relax_dt beside a preset was not refused: rc {out.returncode}, {out.stderr.strip()}")
    # sweep_set and sweep_set_for: the sweep's values by dotted path, the relaxation the run's own
    study3 = {"name": "m", "threads": 1, "protocol": {"rates": [116.0], "holds": [0.01]},
              "sweep_set": {"integrator.dt": 7e-7},
              "sweep_set_for": {"half": {"materials.mass_thickness": 5e-6, "forces.surface_tension.floor": 0.5,
                                         "post_step.redistribute.rate": 5e4}}}
    with open(os.path.join(work, "study3.json"), "w") as f:
        json.dump(study3, f)
    run_file = os.path.join(ROOT, "examples/runs/run_IV.json")
    for name, mass in (("half", 5e-6), ("model", None)):
        relax, sweep = os.path.join(work, f"m_{name}_relax.json"), os.path.join(work, f"m_{name}_sweep.json")
        cmd = ["/usr/bin/python3", os.path.join(ROOT, "workflow/scripts/make_pipeline.py"), "--run", run_file,
               "--study", os.path.join(work, "study3.json"), "--shear", shear, "--relax", relax, "--sweep", sweep,
               "--state", "../relax/relaxed_state.json", "--name", name]
        subprocess.run(cmd, check=True)
        with open(relax) as f:
            r = json.load(f)
        with open(sweep) as f:
            s = json.load(f)
        check(s["integrator"]["dt"] == 7e-7 and r["integrator"]["dt"] == 1e-6,
              f"sweep_set: {name}: sweep dt {s['integrator']['dt']}, relaxation dt {r['integrator']['dt']}")
        check(s["materials"].get("mass_thickness") == mass and "mass_thickness" not in r["materials"],
              f"sweep_set_for: {name}: sweep mass_thickness {s['materials'].get('mass_thickness')}, "
              f"relaxation {r['materials'].get('mass_thickness')}")
        tension = [f for f in s["forces"] if f["type"] == "surface_tension"][0]
        redistribute = [m for m in s["post_step"] if m["type"] == "redistribute"][0]
        with open(run_file) as f:
            own = json.load(f)
        own_rate = [m for m in own["post_step"] if m["type"] == "redistribute"][0]["rate"]
        check(tension.get("floor") == (0.5 if mass else None) and redistribute["rate"] == (5e4 if mass else own_rate)
              and all("floor" not in f for f in r["forces"]) and r["post_step"] == own["post_step"],
              f"sweep_set_for: {name}: a module's value by its type in the sweep only (floor {tension.get('floor')}, "
              f"rate {redistribute['rate']})")
        out = subprocess.run([shear, "--config", relax, "--check"], capture_output=True, text=True)
        check(out.returncode == 0, f"sweep_set: {name}: shear --check refused the relaxation: {out.stderr.strip()}")
        # the sweep, from a relaxed state of the study that exists (the test's own is not made)
        s["scene"]["state"] = os.path.join(ROOT, "workflow/results/top_decade/relax_IV/relaxed_state.json.gz")
        checked = os.path.join(work, f"m_{name}_sweep_checked.json")
        with open(checked, "w") as f:
            json.dump(s, f)
        out = subprocess.run([shear, "--config", checked, "--check"], capture_output=True, text=True)
        check(out.returncode == 0, f"sweep_set: {name}: shear --check refused the sweep: {out.stderr.strip()}")
    for bad, why in (({"forces.k_e": 1.0}, "is not an object"), ({"integrator.dt": 1e-7}, "beside the preset"),
                     ({"forces.film.k_e": 1.0}, "modules of type 'film', not one"),
                     ({"forces.segment_contact.type": "x"}, "a module's type is not changed")):
        study4 = dict(study3, sweep_set=bad, **({"preset": "seed"} if "beside" in why else {}))
        with open(os.path.join(work, "study4.json"), "w") as f:
            json.dump(study4, f)
        out = subprocess.run(cmd[:5] + [os.path.join(work, "study4.json")] + cmd[6:], capture_output=True, text=True)
        check(out.returncode == 2 and why in out.stderr, f"sweep_set {bad}: not refused ({out.returncode}, {out.stderr.strip()})")
    finish(failures, "ok: presets in place of the runs' values, per-run preset and protocol, sweeps from the relaxed state, "
                     "relax_dt, sweep_set and sweep_set_for", work=work)


if __name__ == "__main__":
    main()
