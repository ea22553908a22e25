#!/usr/bin/python3
"""Writes examples/shear_paper.json (run II) and examples/runs/run_*.json, the six runs of the
spec's table (section 5): the seed's scene (240 bubbles, mean radius 1 mm +-5 %, 40 nodes,
47 mm x 17.25 mm, dz = 2 mm, phi = 0.93) and protocol (116 -> 1.16 1/s, 10 per decade, 2 s each).
Run it again after changing the template below."""
import json
import os

MU0, SIGMA0 = 1.8e-3, 0.014
# Model version 2.1 (docs/model.md, "Model version 2.1"): outline redistribution that keeps up
# with the surface at the top rates (1e5 1/s, at most 5 um every step: 5 m/s along the outline)
# and surface_tension's default law "bounded_material" (a segment's tension never below 0.8 of
# Eq. 1's, whatever material it holds), so the surface material is no longer relaxed.
REDISTRIBUTE = {"type": "redistribute", "rate": 1e5, "max_step": 5e-6, "every": 1}
RUNS = {"I": (1, 2, 1), "II": (1, 1, 1), "III": (2, 2, 1), "IV": (2, 2, 2), "V": (2, 1, 1), "VI": (4, 2, 1)}


def pipeline(name, mu_factor, sigma_factor, seed):
    return {
        "description": f"Run {name} of the seed study: mu = {mu_factor} mu0, sigma = {sigma_factor} sigma0, foam seed {seed}; "
                       "the seed's protocol (21 rates from 116 to 1.16 1/s, 2 s each) with model version 2.1: the film law, "
                       "outline redistribution that keeps up with the surface, and a tension that cannot go slack "
                       "(surface_tension's default law, bounded_material; docs/model.md, 'Model version 2.1'). "
                       "\"forces.0.law\": \"stretch\" with the redistribution of version 2 runs version 2; "
                       "\"preset\": \"seed_v1\" (after removing post_step) runs version 1's letter.",
        "materials": {"surface_tension": SIGMA0 * sigma_factor, "viscosity": MU0 * mu_factor, "density": 1000, "p_out": 1e5,
                      "mass": "initial"},
        "scene": {
            "box": {"periodic_x": True, "length_x": 0.047, "walls": True, "height_y": 0.01725, "depth": 0.002},
            "foam": {"count": 240, "packing_fraction": 0.93, "radius_spread": 0.05, "nodes": 40, "seed": seed},
        },
        "forces": [
            {"type": "surface_tension"},
            {"type": "ideal_gas_pressure"},
            {"type": "segment_contact", "k_e": 1e5, "d_e": 1e-5, "d_int": 2e-5, "elastic_law": "film"},
            {"type": "wall_contact", "k_e": 1e5, "d_e": 1e-5, "d_int": 2e-5, "elastic_law": "film"},
        ],
        "post_step": [REDISTRIBUTE],
        "integrator": {"type": "euler", "variant": "semi_implicit", "dt": 1e-6},
        "threads": 2,
        "protocol": {"rates": {"from": 116, "to": 1.16, "per_decade": 10}, "hold": 2.0, "transient": 0.25,
                     "checkpoint_every": 0.1},
        "foam_relaxation": {"ramp": 0.06, "settle": 0.05, "damping": 3000},
        "observables": [
            {"type": "wall_stress", "every": 100},
            {"type": "velocity_profile", "every": 1000, "bins": 20, "exclude_bins": 1},
            {"type": "deformation", "every": 1000},
            {"type": "layering", "every": 1000, "bins": 60},
            {"type": "health", "every": 1000},
            {"type": "snapshots", "every": 100000},
        ],
        "output": {"dir": f"out/run_{name}"},
    }


def main():
    root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "examples")
    os.makedirs(os.path.join(root, "runs"), exist_ok=True)
    for name, (m, s, seed) in RUNS.items():
        with open(os.path.join(root, "runs", f"run_{name}.json"), "w") as f:
            json.dump(pipeline(name, m, s, seed), f, indent=2)
            f.write("\n")
    paper = pipeline("II", 1, 1, 1)
    paper["output"]["dir"] = "out/shear_paper"
    with open(os.path.join(root, "shear_paper.json"), "w") as f:
        json.dump(paper, f, indent=2)
        f.write("\n")


if __name__ == "__main__":
    main()
