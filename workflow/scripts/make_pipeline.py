#!/usr/bin/python3
"""Writes the two pipelines of one run of a study (workflow/Snakefile): the relaxation of the
run's initial configuration and the sweep that starts from the relaxed state.

The run's own pipeline (examples/runs/run_<name>.json) gives the physics; the study's config
gives what the study changes: a preset in place of the run's integrator and film stiffness, the
protocol (rates, holds), the threads, observable settings, and post-step modules added to the
sweep (post_step_add); `preset_for` and `protocol_for`
change the preset or protocol keys of single runs; `sweep_set` (every run) and `sweep_set_for`
(one run) set values of the sweep only, by dotted path into its objects
(`{"materials.mass_thickness": 5e-6}`: the relaxation stays the run's own, so every variant of
a study starts from the same relaxed foam), a module by its type
(`{"forces.surface_tension.floor": 0.5}`). Nothing else is touched.

  make_pipeline.py --run examples/runs/run_II.json --study workflow/config/reduced.yaml \\
      --shear build/shear --relax OUT_relax.json --sweep OUT_sweep.json --state ../relax_II/relaxed_state.json

--state is written into the sweep pipeline as given: a path relative to the sweep pipeline's
folder. The workflow puts pipelines/, relax_<run>/ and run_<run>/ side by side, so the same
relative path also holds from run_<run>/pipeline.json, which a resumed sweep reads.
"""
import argparse
import copy
import json
import subprocess
import sys


def fail(msg):
    print(f"make_pipeline.py: error: {msg}", file=sys.stderr)
    sys.exit(2)


def load_study(path):
    if path.endswith(".json"):
        with open(path) as f:
            return json.load(f)
    import yaml  # Snakemake depends on PyYAML, so it is there wherever the workflow runs
    with open(path) as f:
        return yaml.safe_load(f)


def apply_preset_in_place_of_run_values(pipeline, name, shear):
    """Removes the run's own values of every key the preset sets, then names the preset: the
    engine then fills them in and records them under preset_applied."""
    table = json.loads(subprocess.run([shear, "--list-presets"], check=True, capture_output=True, text=True).stdout)
    preset = next((p for p in table if p["name"] == name), None)
    if preset is None:
        fail(f"study preset '{name}' is not one of {', '.join(p['name'] for p in table)}")
    for v in preset["values"]:
        if v["section"] in ("forces", "post_step"):  # lists of modules: every entry of the type
            for f in pipeline.get(v["section"], []):
                if f.get("type") == v["type"]:
                    f.pop(v["key"], None)
        else:
            pipeline.get(v["section"], {}).pop(v["key"], None)
    for section in preset["absent"]:
        pipeline.pop(section, None)
    pipeline["preset"] = name


def set_path(pipeline, path, value, where):
    """pipeline[a][b]... = value for path "a.b...": every step but the last must be an object of
    the pipeline, or a list of modules (forces, post_step) entered by a module's type, the next
    step: "forces.surface_tension.floor" is the floor of the list's one surface_tension module (a
    type the list holds twice or not at all is refused, and so is a module's type itself). A
    preset's own value may not be overridden (the engine would refuse the mix)."""
    keys = path.split(".")
    node, i = pipeline, 0
    while i < len(keys) - 1:
        child = node.get(keys[i])
        if isinstance(child, list) and i + 2 < len(keys):
            typ = keys[i + 1]
            hits = [m for m in child if isinstance(m, dict) and m.get("type") == typ]
            if len(hits) != 1:
                fail(f"{where}: '{path}': {'.'.join(keys[:i + 1])} holds {len(hits)} modules of type '{typ}', "
                     f"not one (it holds {', '.join(str(m.get('type')) for m in child) or 'none'})")
            node, i = hits[0], i + 2
            continue
        if not isinstance(child, dict):
            fail(f"{where}: '{path}': {'.'.join(keys[:i + 1])} is not an object of the pipeline")
        node, i = child, i + 1
    if "type" in node and keys[-1] == "type" and node is not pipeline:
        fail(f"{where}: '{path}': a module's type is not changed here (name another run file)")
    if pipeline.get("preset") and keys[0] == "integrator":
        fail(f"{where}: '{path}' beside the preset {pipeline['preset']}, which sets the integrator itself")
    node[keys[-1]] = value


def set_observables(pipeline, settings):
    """settings: {type: {key: value}}; an observable the run does not list is added."""
    for typ, values in (settings or {}).items():
        entry = next((o for o in pipeline["observables"] if o.get("type") == typ), None)
        if entry is None:
            entry = {"type": typ}
            pipeline["observables"].append(entry)
        entry.update(values)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--run", required=True, help="the run's pipeline (examples/runs/run_<name>.json)")
    ap.add_argument("--study", required=True, help="the study's config (workflow/config/*.yaml)")
    ap.add_argument("--shear", required=True, help="the shear app (reads its preset table)")
    ap.add_argument("--relax", required=True, help="relaxation pipeline to write")
    ap.add_argument("--sweep", required=True, help="sweep pipeline to write")
    ap.add_argument("--state", required=True, help="relaxed state, relative to the sweep pipeline's folder")
    ap.add_argument("--name", required=True,
                    help="the run's name (I ... VI): picks its preset_for, protocol_for and foam_for entries")
    a = ap.parse_args()
    study = load_study(a.study)
    with open(a.run) as f:
        base = json.load(f)
    base.pop("output", None)  # the workflow names the folders
    preset = (study.get("preset_for") or {}).get(a.name, study.get("preset"))
    if preset:
        apply_preset_in_place_of_run_values(base, preset, a.shear)
    if "threads" in study:
        base["threads"] = int(study["threads"])
    if "foam" in study:  # e.g. a tiny study's bubble count
        base["scene"]["foam"].update(study["foam"])
    # One run's own foam keys, e.g. a second seed of the same pipeline (foam_for: {name: {seed: 2}}).
    base["scene"]["foam"].update((study.get("foam_for") or {}).get(a.name, {}))
    if "box" in study:
        base["scene"]["box"].update(study["box"])
    set_observables(base, study.get("observables"))
    base["protocol"] = copy.deepcopy(study["protocol"])
    base["protocol"].update(copy.deepcopy((study.get("protocol_for") or {}).get(a.name, {})))

    relax = copy.deepcopy(base)
    relax["description"] = f"{base.get('description', '')} [study {study['name']}: relaxation only]"
    # The relaxation's own time step (relax_dt), the sweep keeping the run's: the polydisperse
    # foams do not settle at 1e-6 s, where two nodes facing each other across a film sit at the
    # explicit limit and keep a pair oscillating, and do at 5e-7 s (docs/polydisperse.md,
    # "Relaxing a polydisperse foam"). The relaxed state has no velocities, step or time, so the
    # sweep does not see which step made it.
    if "relax_dt" in study:
        if preset:
            sys.exit(f"make_pipeline.py: error: {a.study}: relax_dt with a preset ({preset}), which sets the time "
                     "step itself; give the run's integrator a dt instead")
        relax.setdefault("integrator", {})["dt"] = float(study["relax_dt"])
    sweep = copy.deepcopy(base)
    start = (f"the state of {study['start_state']}" if study.get("start_state") else "the relaxed state")
    sweep["description"] = f"{base.get('description', '')} [study {study['name']}: sweep from {start}]"
    del sweep["scene"]["foam"]
    sweep["scene"]["state"] = a.state
    sweep.pop("foam_relaxation", None)
    # How the sweep writes its series (output.compress, output.precision; docs/pipeline.md): the
    # workflow names the folder itself, so only these two keys are taken from the study.
    out = {k: v for k, v in (study.get("output") or {}).items() if k in ("compress", "precision")}
    if set(study.get("output") or {}) - set(out):
        sys.exit(f"make_pipeline.py: error: {a.study}: output takes compress and precision only "
                 f"(got {sorted(study['output'])})")
    if out:
        sweep["output"] = out
    # Post-step modules the study adds to the sweep only (e.g. break-up, docs/breakup.md): the
    # relaxation stays the run's own, so its relaxed state is the same as in any other study.
    # (A preset without post-step modules, seed_v1, keeps the sweep without the section.)
    added = copy.deepcopy(study.get("post_step_add") or [])
    if added or "post_step" in sweep:
        sweep["post_step"] = sweep.get("post_step", []) + added
    for where, values in (("sweep_set", study.get("sweep_set")),
                          (f"sweep_set_for.{a.name}", (study.get("sweep_set_for") or {}).get(a.name))):
        for path, value in (values or {}).items():
            set_path(sweep, path, value, f"{a.study}: {where}")
        if values:
            sweep["description"] += f" [{where}: " + ", ".join(f"{k} = {v}" for k, v in values.items()) + "]"
    for path, p in ((a.relax, relax), (a.sweep, sweep)):
        with open(path, "w") as f:
            json.dump(p, f, indent=2)
            f.write("\n")


if __name__ == "__main__":
    main()
