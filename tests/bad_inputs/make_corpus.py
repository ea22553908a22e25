#!/usr/bin/python3
"""Writes the bad-input corpus (issue 12): one directory per case under tests/bad_inputs/cases/,
holding the case's files (a pipeline, a state file, a checkpoint, ...) and expect.json:

  {"app": "run" | "shear", "args": [...], "exit": 2, "names": ["integrator.dt", ...]}

`args` are the command line after the program's name, run with the case's directory copied to
a scratch directory as the working directory; `names` are strings the error message (stderr)
must contain: the JSON path, option or file at fault. tests/bad_inputs/run_corpus.py runs them.

The expectations are written here by hand from what each case breaks, not from what the engine
printed: a case fails until the engine names the place. Run this after adding a case:
  /usr/bin/python3 tests/bad_inputs/make_corpus.py
"""
import copy
import json
import math
import os
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
CASES = os.path.join(HERE, "cases")

# A valid two-bubble pipeline for dysmal-run: ten steps.
RUN = {
    "scene": {"box": {"periodic_x": True, "length_x": 0.01, "walls": True, "height_y": 0.004},
              "bubbles": [{"center": [0.0035, 0.002], "radius": 1e-3, "nodes": 24},
                          {"center": [0.0060, 0.002], "radius": 1e-3, "nodes": 24}]},
    "forces": [{"type": "surface_tension"}, {"type": "ideal_gas_pressure"},
               {"type": "segment_contact"}, {"type": "wall_contact"}],
    "integrator": {"type": "euler", "dt": 1e-6},
    "observables": [{"type": "energy", "every": 5}],
    "run": {"steps": 10},
}

# A valid tiny shear sweep for shear (tests/tiny_sweep.py), with short holds.
sys.path.insert(0, os.path.dirname(HERE))
from tiny_sweep import tiny_sweep  # noqa: E402

SHEAR = tiny_sweep(protocol={"hold": 0.002}, foam_relaxation={"ramp": 0.005, "settle": 0.005})


def circle(cx, cy, r, n):
    xs = [cx + r * math.cos(2 * math.pi * k / n) for k in range(n)]
    ys = [cy + r * math.sin(2 * math.pi * k / n) for k in range(n)]
    return xs, ys


def state():
    """A valid state file of two resting 12-node bubbles, written here, not by the engine."""
    bubbles = []
    for cx in (0.0035, 0.0060):
        xs, ys = circle(cx, 0.002, 1e-3, 12)
        bubbles.append({"x": xs, "y": ys, "vx": [0.0] * 12, "vy": [0.0] * 12,
                        "nominal_radius": 1e-3, "gas_constant": 6.28e-4})
    return {"format": "dysmal-state-1", "step": 0, "time": 0.0, "bubbles": bubbles,
            "walls": [{"name": "bottom", "y": 0.0, "velocity_x": 0.0, "velocity_y": 0.0},
                      {"name": "top", "y": 0.004, "velocity_x": 0.0, "velocity_y": 0.0}]}


def with_(base, *edits):
    """base with edits: (path list, value) sets, (path list, DELETE) removes."""
    c = copy.deepcopy(base)
    for path, value in edits:
        node = c
        for key in path[:-1]:
            node = node[key]
        if value is DELETE:
            del node[path[-1]]
        else:
            node[path[-1]] = value
    return c


DELETE = object()
cases = {}


def case(name, app, files, args, names, exit=2):
    assert name not in cases, name
    cases[name] = {"app": app, "args": args, "exit": exit, "names": names, "files": files}


def run_case(name, config, names, extra=(), check=True, exit=2):
    args = ["--config", "p.json", "--out", "out"] + (["--check"] if check else []) + list(extra)
    case(name, "run", {"p.json": config}, args, names, exit)


def shear_case(name, config, names, extra=(), check=True, exit=2):
    args = ["--config", "p.json", "--out", "out"] + (["--check"] if check else []) + list(extra)
    case(name, "shear", {"p.json": config}, args, names, exit)


# --- values out of range or of the wrong type -------------------------------------------
# Overlapping initial bubbles (issue 21): refused at the later bubble of the first pair.
run_case("bubbles_same_centre", with_(RUN, (["scene", "bubbles", 1, "center"], [0.0035, 0.002])),
         ["scene.bubbles[1]", "overlap"])
run_case("bubbles_overlap_partly", with_(RUN, (["scene", "bubbles", 1, "center"], [0.0050, 0.002])),
         ["scene.bubbles[1]", "overlap"])
run_case("bubbles_overlap_across_period",
         with_(RUN, (["scene", "bubbles", 0, "center"], [0.0005, 0.002]),
               (["scene", "bubbles", 1, "center"], [0.0095, 0.002])), ["scene.bubbles[1]", "overlap"])
run_case("d_int_below_d_e", with_(RUN, (["forces", 2, "d_int"], 5e-6)), ["forces[2].d_int", "d_e"])
# Accepted with a warning (a measured accuracy limit, not a stability bound): the gradient law
# above docs/model.md's 0.5 us.
run_case("gradient_law_dt_above_advice",
         with_(RUN, (["forces", 2, "elastic_law"], "gradient")), ["forces[2]", "5e-07 s"], exit=0)
run_case("dt_negative", with_(RUN, (["integrator", "dt"], -1e-6)), ["integrator.dt"])
run_case("dt_zero", with_(RUN, (["integrator", "dt"], 0)), ["integrator.dt"])
run_case("dt_string", with_(RUN, (["integrator", "dt"], "fast")), ["integrator.dt"])
run_case("dt_huge", with_(RUN, (["integrator", "dt"], 1e300)), ["integrator.dt"])
run_case("dt_above_stability", with_(RUN, (["integrator", "dt"], 1e-5)), ["integrator.dt"])
run_case("dt_tiny_duration_huge",
         with_(RUN, (["integrator", "dt"], 1e-300), (["run"], {"duration": 1e300})), ["run"])
run_case("duration_negative", with_(RUN, (["run"], {"duration": -1})), ["run.duration"])
run_case("duration_shorter_than_dt", with_(RUN, (["run"], {"duration": 1e-7})), ["run.duration"])
run_case("steps_zero", with_(RUN, (["run"], {"steps": 0})), ["run.steps"])
run_case("steps_fraction", with_(RUN, (["run"], {"steps": 2.5})), ["run.steps"])
run_case("steps_and_duration", with_(RUN, (["run"], {"steps": 10, "duration": 1e-5})), ["run"])
run_case("integrator_unknown", with_(RUN, (["integrator", "type"], "rk4")), ["integrator.type"])
run_case("euler_variant_bad", with_(RUN, (["integrator", "variant"], "backward")),
         ["integrator.variant"])
run_case("integrator_missing", with_(RUN, (["integrator"], DELETE)), ["integrator"])
run_case("k_e_negative", with_(RUN, (["forces", 2, "k_e"], -1e5)), ["forces[2].k_e"])
run_case("d_e_zero", with_(RUN, (["forces", 2, "d_e"], 0)), ["forces[2].d_e"])
run_case("elastic_law_bad", with_(RUN, (["forces", 2, "elastic_law"], "hooke")),
         ["forces[2].elastic_law"])
run_case("wall_law_bad", with_(RUN, (["forces", 3, "elastic_law"], "eq5")),
         ["forces[3].elastic_law"])
run_case("force_type_misspelled", with_(RUN, (["forces", 0, "type"], "surface_tensoin")),
         ["forces[0].type", "surface_tension"])
run_case("force_not_object", with_(RUN, (["forces", 0], 1)), ["forces[0]"])
run_case("forces_not_array", with_(RUN, (["forces"], {"type": "surface_tension"})), ["forces"])
run_case("force_unknown_key", with_(RUN, (["forces", 2, "k_ee"], 1)), ["forces[2].k_ee"])
run_case("bubble_radius_negative", with_(RUN, (["scene", "bubbles", 0, "radius"], -1e-3)),
         ["scene.bubbles[0].radius"])
run_case("bubble_nodes_two", with_(RUN, (["scene", "bubbles", 0, "nodes"], 2)),
         ["scene.bubbles[0].nodes"])
run_case("bubble_nodes_huge", with_(RUN, (["scene", "bubbles", 0, "nodes"], 1e9)),
         ["scene.bubbles[0].nodes"])
run_case("bubble_center_short", with_(RUN, (["scene", "bubbles", 0, "center"], [0.003])),
         ["scene.bubbles[0].center"])
run_case("bubble_center_string", with_(RUN, (["scene", "bubbles", 0, "center"], "middle")),
         ["scene.bubbles[0].center"])
run_case("bubble_outside_box", with_(RUN, (["scene", "bubbles", 1, "center"], [0.006, 0.0035])),
         ["scene.bubbles[1]"])
run_case("box_length_negative", with_(RUN, (["scene", "box", "length_x"], -0.01)),
         ["scene.box.length_x"])
run_case("box_height_missing", with_(RUN, (["scene", "box", "height_y"], DELETE)),
         ["scene.box.height_y"])
run_case("scene_bubbles_and_foam",
         with_(RUN, (["scene", "foam"], {"count": 4, "packing_fraction": 0.5})), ["scene"])
run_case("materials_tension_negative", with_(RUN, (["materials"], {"surface_tension": -0.014})),
         ["materials.surface_tension"])
run_case("materials_mass_bad", with_(RUN, (["materials"], {"mass": "heavy"})), ["materials.mass"])
run_case("top_key_misspelled", with_(RUN, (["integratr"], RUN["integrator"]),
                                     (["integrator"], DELETE)), ["integratr", "integrator"])
run_case("threads_zero_json", with_(RUN, (["threads"], 0)), ["threads"])
run_case("observable_unknown", with_(RUN, (["observables", 0, "type"], "entropy")),
         ["observables[0].type"])
run_case("observable_every_zero", with_(RUN, (["observables", 0, "every"], 0)),
         ["observables[0].every"])
run_case("observable_file_escapes", with_(RUN, (["observables", 0, "file"], "../x.csv")),
         ["observables[0].file"])
run_case("observable_file_engine", with_(RUN, (["observables", 0, "file"], "pipeline.json")),
         ["observables[0].file"])
run_case("observable_file_twice",
         with_(RUN, (["observables"], [{"type": "energy", "file": "a.csv"},
                                       {"type": "contacts", "file": "a.csv"}])),
         ["observables[1].file"])
run_case("plugin_registers_nothing", with_(RUN, (["plugins"], ["/lib/x86_64-linux-gnu/libm.so.6"])), ["plugins[0]", "registers no module"])
run_case("plugin_missing", with_(RUN, (["plugins"], ["./nothere.so"])), ["plugins[0]", "nothere.so"])
run_case("post_step_unknown", with_(RUN, (["post_step"], [{"type": "smooth"}])),
         ["post_step[0].type"])
run_case("redistribute_rate_negative",
         with_(RUN, (["post_step"], [{"type": "redistribute", "rate": -1}])), ["post_step[0].rate"])
run_case("breakup_no_critical_value",
         with_(RUN, (["post_step"], [{"type": "breakup"}])), ["post_step[0].critical_capillary"])
run_case("breakup_critical_of_another_criterion",
         with_(RUN, (["post_step"], [{"type": "breakup", "criterion": "aspect", "critical_stress": 5}])),
         ["post_step[0]", "critical_aspect"])
run_case("breakup_aspect_not_above_one",
         with_(RUN, (["post_step"], [{"type": "breakup", "criterion": "aspect", "critical_aspect": 1.0}])),
         ["post_step[0].critical_aspect"])

# --- files that are not pipelines ----------------------------------------------------------
case("config_top_array", "run", {"p.json": "[]"}, ["--config", "p.json", "--check"], ["p.json"])
case("config_not_json", "run", {"p.json": "{\"forces\": ["}, ["--config", "p.json", "--check"],
     ["p.json"])
case("config_empty", "run", {"p.json": ""}, ["--config", "p.json", "--check"], ["p.json"])
case("config_nan_literal", "run", {"p.json": json.dumps(RUN).replace("1e-06", "NaN")},
     ["--config", "p.json", "--check"], ["p.json"])
case("config_duplicate_key", "run",
     {"p.json": json.dumps(RUN).replace('"dt": 1e-06', '"dt": 1e-06, "dt": 2e-06')},
     ["--config", "p.json", "--check"], ["integrator.dt"])
case("config_missing_file", "run", {}, ["--config", "nothere.json", "--check"], ["nothere.json"])
case("config_directory", "run", {"d/keep": ""}, ["--config", "d", "--check"], ["d"])
case("config_dev_zero", "run", {}, ["--config", "/dev/zero", "--check"], ["/dev/zero"])
case("shear_config_top_array", "shear", {"p.json": "[1, 2]"}, ["--config", "p.json", "--check"],
     ["p.json"])

# --- overrides and options -----------------------------------------------------------------
for name, s in [("set_trailing_dot", "integrator.dt.=1"),
                ("set_unclosed_bracket", "forces[2.k_e=1"),
                ("set_leading_dot", ".integrator.dt=1"),
                ("set_no_value", "integrator.dt"),
                ("set_huge_index", "forces[99999999999999999999].k_e=1"),
                ("set_index_past_end", "forces[9].k_e=1"),
                ("set_empty_key", "integrator..dt=1")]:
    run_case(name, RUN, [s.split("=")[0]], extra=["--set", s])
run_case("set_bad_value", RUN, ["integrator.dt"], extra=["--set", "integrator.dt=abc"])
run_case("option_threads_zero", RUN, ["--threads"], extra=["--threads", "0"])
run_case("option_threads_negative", RUN, ["--threads"], extra=["--threads", "-1"])
run_case("option_unknown", RUN, ["--fast"], extra=["--fast"])
shear_case("option_stop_at_step_negative", SHEAR, ["--stop-at-step"],
           extra=["--stop-at-step", "-1"], check=False)
# (not "out/": the repository's .gitignore would leave the file out of a clone)
case("output_exists", "run", {"p.json": RUN, "results/keep.txt": "keep"},
     ["--config", "p.json", "--out", "results"], ["results", "--overwrite"])

# --- state files -----------------------------------------------------------------------------
def state_case(name, st, names):
    c = with_(RUN, (["scene"], {"box": RUN["scene"]["box"], "state": "s.json"}))
    case(name, "run", {"p.json": c, "s.json": st}, ["--config", "p.json", "--out", "out", "--check"],
         names)


good = state()
state_case("state_null_coordinate", with_(good, (["bubbles", 0, "x", 3], None)), ["s.json", "x"])
state_case("state_string_coordinate", with_(good, (["bubbles", 1, "y", 0], "0.002")),
           ["s.json", "y"])
state_case("state_wrong_format", with_(good, (["format"], "dysmal-state-9")), ["s.json", "format"])
state_case("state_lengths_differ", with_(good, (["bubbles", 0, "y"], good["bubbles"][0]["y"][:11])),
           ["s.json", "bubbles[0]"])
state_case("state_two_nodes", with_(good, (["bubbles", 0, "x"], [0.003, 0.004]),
                                    (["bubbles", 0, "y"], [0.002, 0.002]),
                                    (["bubbles", 0, "vx"], [0.0, 0.0]),
                                    (["bubbles", 0, "vy"], [0.0, 0.0])), ["s.json", "bubbles[0]"])
state_case("state_bubbles_overlap", with_(good, (["bubbles", 1, "x"], good["bubbles"][0]["x"]),
                                         (["bubbles", 1, "y"], good["bubbles"][0]["y"])),
           ["scene.state", "bubbles 0 and 1 overlap"])
state_case("state_time_string", with_(good, (["time"], "soon")), ["s.json", "time"])
state_case("state_top_array", [good], ["s.json"])
state_case("state_not_json", "{\"format\": ", ["s.json"])
state_case("state_huge_coordinate", with_(good, (["bubbles", 0, "x", 0], 1e300)), ["s.json"])
c = with_(RUN, (["scene"], {"box": RUN["scene"]["box"], "state": "missing.json"}))
case("state_missing_file", "run", {"p.json": c}, ["--config", "p.json", "--check"],
     ["scene.state", "missing.json"])

c = with_(RUN, (["scene"], {"box": RUN["scene"]["box"], "state": "/dev/zero"}))
case("state_dev_zero", "run", {"p.json": c}, ["--config", "p.json", "--check"],
     ["scene.state", "/dev/zero"])

# --- shear protocol ----------------------------------------------------------------------------
shear_case("rates_negative", with_(SHEAR, (["protocol", "rates"], [20.0, -5.0])), ["protocol.rates"])
shear_case("rates_empty", with_(SHEAR, (["protocol", "rates"], [])), ["protocol.rates"])
shear_case("per_decade_huge",
           with_(SHEAR, (["protocol", "rates"], {"from": 116, "to": 1.16, "per_decade": 1e9})),
           ["protocol.rates.per_decade"])
shear_case("hold_and_hold_strain", with_(SHEAR, (["protocol", "hold_strain"], 3)), ["protocol"])
shear_case("hold_min_without_hold_strain", with_(SHEAR, (["protocol", "hold_min"], 0.1)), ["protocol.hold_min"])
shear_case("hold_max_below_hold_min",
           with_(SHEAR, (["protocol", "hold"], DELETE), (["protocol", "hold_strain"], 2),
                 (["protocol", "hold_min"], 1.0), (["protocol", "hold_max"], 0.5)), ["protocol.hold_max"])
case("relax_only_with_resume", "shear", {}, ["--resume", "nothere", "--relax-only"], ["--relax-only"])
shear_case("transient_one", with_(SHEAR, (["protocol", "transient"], 1.0)), ["protocol.transient"])
shear_case("foam_count_huge", with_(SHEAR, (["scene", "foam", "count"], 1e9)), ["scene.foam.count"])
shear_case("foam_period_narrow", with_(SHEAR, (["scene", "box", "length_x"], 1e-5),
                                       (["scene", "box", "height_y"], 1e20)), ["scene.foam", "period"])
shear_case("foam_radius_ratio_huge",
           with_(SHEAR, (["scene", "foam", "sizes"], "bidisperse"), (["scene", "foam", "radius_ratio"], 1e9)),
           ["scene.foam.radius_ratio"])
shear_case("foam_size_key_of_another_distribution",
           with_(SHEAR, (["scene", "foam", "sizes"], "lognormal"), (["scene", "foam", "polydispersity"], 0.2),
                 (["scene", "foam", "radius_spread"], 0.1)), ["scene.foam.radius_spread", "lognormal"])
shear_case("packing_fraction_above_one", with_(SHEAR, (["scene", "foam", "packing_fraction"], 1.5)),
           ["scene.foam.packing_fraction"])
# Below one but above what the films leave: 12 bubbles of about 1 mm in 8 mm x 6 mm with films of
# 10 um take about 1.2 % of the box (the bound is near 0.988).
shear_case("packing_fraction_no_room_for_films", with_(SHEAR, (["scene", "foam", "packing_fraction"], 0.995)),
           ["scene.foam.packing_fraction", "films"])
shear_case("foam_without_walls", with_(SHEAR, (["scene", "box", "walls"], False),
                                       (["scene", "box", "height_y"], DELETE)), ["scene.box.walls"])
case("resume_missing_dir", "shear", {}, ["--resume", "nothere"], ["nothere"])
case("resume_with_config", "shear", {"p.json": SHEAR, "run/pipeline.json": SHEAR},
     ["--resume", "run", "--config", "p.json"], ["--config"])
case("resume_without_checkpoint", "shear", {"run/pipeline.json": with_(SHEAR, (["output"], {"dir": "run"}))},
     ["--resume", "run"], ["checkpoint", "--overwrite"])
case("resume_corrupt_checkpoint", "shear",
     {"run/pipeline.json": with_(SHEAR, (["output"], {"dir": "run"})),
      "run/checkpoint.dat": "dysmal-checkpoint garbage\n"},
     ["--resume", "run"], ["checkpoint"])


def main():
    shutil.rmtree(CASES, ignore_errors=True)
    for name, c in sorted(cases.items()):
        d = os.path.join(CASES, name)
        os.makedirs(d)
        for rel, content in c["files"].items():
            path = os.path.join(d, rel)
            os.makedirs(os.path.dirname(path), exist_ok=True)
            with open(path, "w") as f:
                f.write(content if isinstance(content, str) else json.dumps(content, indent=1))
        with open(os.path.join(d, "expect.json"), "w") as f:
            json.dump({k: c[k] for k in ("app", "args", "exit", "names")}, f, indent=1)
            f.write("\n")
    # A file the repository ignores would be missing from a clone (CI): refuse to write one.
    written = [os.path.join(d, f) for d, _, fs in os.walk(CASES) for f in fs]
    r = subprocess.run(["git", "-C", HERE, "check-ignore", "--stdin"], input="\n".join(written),
                       capture_output=True, text=True)
    if r.stdout.strip():
        raise SystemExit(f"these corpus files are git-ignored, rename them:\n{r.stdout}")
    print(f"{len(cases)} cases in {CASES}")


if __name__ == "__main__":
    main()
