#!/usr/bin/python3
"""A sheared foam from Python, in one script (paste it into a notebook cell as it is).

Builds a small foam from a dict (24 bubbles of 24 nodes between two walls), relaxes it and shears
it at two wall rates with the shear program's own run (dysmal.shear.run), reads the wall stress
and the deformation back, then continues from the final state with dysmal.Simulation for a few
thousand steps, stepping it from Python and looking at its arrays, and draws the foam with
matplotlib.

  PYTHONPATH=build/python /usr/bin/python3 examples/python/shear_a_foam.py [OUT_DIR]

OUT_DIR (default out/python_example) must not exist yet or be empty. About 10 s on one core.
What the numbers mean: the wall stress is the shear stress the walls feel (Pa), averaged over
each hold after its first quarter; a/b - 1 is the bubbles' mean elongation and S their nematic
order (1: all elongated along one direction). A faster wall drags harder and stretches the
bubbles more, so both rise with the rate.
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import dysmal  # noqa: E402
import dysmal.shear  # noqa: E402

out = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else os.path.join("out", "python_example"))
os.makedirs(out, exist_ok=True)

# 1. The pipeline, as a dict: the scene, the forces, the integrator, the protocol.
pipeline = {
    "description": "examples/python/shear_a_foam.py: 24 bubbles sheared at 40 and 10 1/s",
    "scene": {"box": {"periodic_x": True, "length_x": 10e-3, "walls": True, "height_y": 7e-3},
              "foam": {"count": 24, "packing_fraction": 0.9, "nodes": 24, "seed": 1}},
    "forces": [{"type": "surface_tension"}, {"type": "ideal_gas_pressure"},
               {"type": "segment_contact"}, {"type": "wall_contact"}],
    "integrator": {"type": "euler", "dt": 1e-6},
    "foam_relaxation": {"ramp": 0.01, "settle": 0.05},
    "protocol": {"rates": [40.0, 10.0], "hold": 0.02, "transient": 0.25},
    "observables": [{"type": "deformation", "every": 200}],
}
path = os.path.join(out, "pipeline_in.json")
with open(path, "w") as f:
    json.dump(pipeline, f, indent=1)

# 2. Relax and shear: the shear program's own run (its files as `shear --config` writes them).
run_dir = os.path.join(out, "run")
status = dysmal.shear.run(path, out=run_dir, threads=1)
if status != 0:
    sys.exit(f"the run stopped with status {status}")

# 3. Read the outputs back: the per-hold summary and the time series.
summary = dysmal.read_csv(os.path.join(run_dir, "summary.csv"))
stress = dysmal.read_csv(os.path.join(run_dir, "wall_stress.csv"))
shape = dysmal.read_csv(os.path.join(run_dir, "deformation.csv"))
print("wall rate (1/s)   wall stress (Pa)   a/b - 1   S")
for k in range(len(summary["wall_shear_rate"])):
    print(f"{summary['wall_shear_rate'][k]:>14.3g}   {summary['shear_stress'][k]:>16.4g}   "
          f"{summary['deformation'][k]:>7.3f}   {summary['nematic_order'][k]:.3f}")
print(f"series: {len(stress['step'])} wall-stress rows, {len(shape['step'])} deformation rows, "
      f"to t = {stress['time'][-1]:.3g} s")

# 4. Continue from the final state in this process: step it, look at its arrays.
cont = dict(pipeline)
cont["scene"] = {"box": dict(pipeline["scene"]["box"], wall_velocity=[0.0, 10.0 * 7e-3]),
                 "state": os.path.join(run_dir, "final_state.json")}
for key in ("foam_relaxation", "protocol"):
    cont.pop(key)
cont["observables"] = []
cont["run"] = {"steps": 3000}
sim = dysmal.Simulation(cont)
sim.step(3000)
x, y = sim.nodes("x"), sim.nodes("y")  # views of the engine's memory
first, count = sim.bubbles("first"), sim.bubbles("count")
p = sim.pressures() - sim.pipeline["materials"]["p_out"]
print(f"after 3000 more steps at 10 1/s: t = {sim.time:.4g} s, {sim.bubble_count} bubbles, "
      f"pressure above p_out {p.min():.1f} to {p.max():.1f} Pa, fastest node "
      f"{np.hypot(sim.nodes('vx'), sim.nodes('vy')).max():.3g} m/s")

# 5. Draw the foam, each bubble coloured by its pressure.
fig, ax = plt.subplots(figsize=(6, 4.6))
length = sim.pipeline["scene"]["box"]["length_x"]
cmap = plt.get_cmap("viridis")
for b in range(sim.bubble_count):
    i0, n = int(first[b]), int(count[b])
    bx, by = np.append(x[i0:i0 + n], x[i0]), np.append(y[i0:i0 + n], y[i0])
    bx = bx - length * np.floor(bx.mean() / length)  # the bubble's image inside the period
    colour = cmap((p[b] - p.min()) / max(p.max() - p.min(), 1e-12))
    ax.fill(bx * 1e3, by * 1e3, color=colour, alpha=0.8, lw=0.8, ec="k")
ax.axhline(0, color="k"), ax.axhline(7, color="k")
ax.set_aspect("equal"), ax.set_xlabel("x (mm)"), ax.set_ylabel("y (mm)")
ax.set_title(f"t = {sim.time * 1e3:.1f} ms, top wall at 10 1/s (colour: pressure)")
fig.tight_layout()
png = os.path.join(out, "foam.png")
fig.savefig(png, dpi=110)
print(f"figure: {png}")
