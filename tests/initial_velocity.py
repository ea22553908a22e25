#!/usr/bin/python3
"""The shear driver and a scene of listed bubbles with velocities (scene.bubbles[i].velocity):
the sweep starts from them as given and the log says so. Two bubbles apart between resting walls
(rate 0 would be refused, so 1e-9 1/s), one moving at 1 cm/s: after 1000 steps of 1 us it has
moved 10 um (no force acts on it: it touches nothing), the other not at all.

  initial_velocity.py SHEAR WORKDIR
"""
import json
import os
import shutil
import statistics
import subprocess
import sys

shear, work = sys.argv[1], os.path.abspath(sys.argv[2])
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
cfg = {"scene": {"box": {"periodic_x": True, "length_x": 8e-3, "walls": True, "height_y": 6e-3},
                 "bubbles": [{"center": [0.002, 0.003], "radius": 0.001, "velocity": [0.01, 0]},
                             {"center": [0.0055, 0.003], "radius": 0.001}]},
       "forces": [{"type": "surface_tension"}, {"type": "ideal_gas_pressure"},
                  {"type": "segment_contact"}, {"type": "wall_contact"}],
       "integrator": {"type": "euler", "dt": 1e-6},
       "protocol": {"rates": [1e-9], "hold": 0.001, "transient": 0.25}}
path = os.path.join(work, "two.json")
json.dump(cfg, open(path, "w"))
p = subprocess.run([shear, "--config", path, "--out", os.path.join(work, "run")], capture_output=True, text=True)
if p.returncode != 0:
    sys.exit(f"initial_velocity.py: the run failed: {p.stderr[-400:]}")
final = json.load(open(os.path.join(work, "run", "final_state.json")))
moved = [statistics.mean(b["x"]) - c for b, c in zip(final["bubbles"], (0.002, 0.0055))]
said = "1 of 2 bubbles are given a velocity; the sweep starts from them as given" in p.stdout + p.stderr
# 1000 steps x 1e-6 s x 0.01 m/s = 1e-5 m; tension and pressure of a circle cancel to rounding
ok = said and abs(moved[0] - 1e-5) < 1e-9 and abs(moved[1]) < 1e-12
print(f"{'ok' if ok else 'FAIL'}: moved {moved[0]:.6g} m and {moved[1]:.3g} m; the log says so: {said}")
sys.exit(0 if ok else 1)
