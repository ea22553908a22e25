"""The tiny shear sweep the Python tests run (12 bubbles of 24 nodes between walls, two rates),
the same scene as tests/ShearRunHelpers.h's tiny_sweep(): each test adds its protocol and
observables."""
import copy

BASE = {
    "scene": {"box": {"periodic_x": True, "length_x": 8e-3, "walls": True, "height_y": 6e-3},
              "foam": {"count": 12, "packing_fraction": 0.85, "nodes": 24, "seed": 3}},
    "forces": [{"type": "surface_tension"}, {"type": "ideal_gas_pressure"},
               {"type": "segment_contact"}, {"type": "wall_contact"}],
    "integrator": {"type": "euler", "dt": 1e-6},
    "protocol": {"rates": [20.0, 5.0], "hold": 0.004, "transient": 0.25},
    "foam_relaxation": {"ramp": 0.01, "settle": 0.05},
}
BUBBLES, NODES = 12, 24


def tiny_sweep(protocol=None, observables=None, **extra):
    """BASE with protocol keys updated, the observables list given, and other top-level keys."""
    c = copy.deepcopy(BASE)
    c["protocol"].update(protocol or {})
    if observables is not None:
        c["observables"] = observables
    c.update(copy.deepcopy(extra))
    return c
