"""dysmal: the DySMaL engine for two-dimensional wet foam, from Python (docs/python.md).

    import dysmal
    sim = dysmal.Simulation({"scene": ..., "forces": [...], "integrator": {...}})
    sim.step(1000)
    x, y = sim.nodes("x"), sim.nodes("y")     # NumPy views of the engine's arrays, no copy

A pipeline is given as a dict, a JSON string or a file path; it is validated by the programs'
own loader, and a bad one raises dysmal.ConfigError with the JSON path in its message. From
Python nothing is written unless the pipeline names output.dir.
"""
import json
import os

import numpy as np

from .io import open_text, read_rows, read_rows_growing, read_snapshot, read_state, series_path  # noqa: F401
from .io import read_csv  # noqa: F401

try:
    from . import _dysmal
    from ._dysmal import ConfigError  # noqa: F401  (a ValueError naming the JSON path)
except ImportError as e:  # the source tree (python/dysmal/) without the build: the readers work
    _dysmal, _MISSING = None, e

    class ConfigError(ValueError):
        pass

__all__ = ["Simulation", "ConfigError", "StaleView", "View", "engine_commit", "engine_sources", "read_csv", "read_rows", "read_rows_growing", "read_state",
           "read_snapshot", "open_text", "series_path"]


def _module():
    if _dysmal is None:
        raise ImportError(f"the engine's module is not built here ({_MISSING}): build with scripts/build.sh and use "
                          f"PYTHONPATH=build/python; the readers (dysmal.io) work without it")
    return _dysmal

NODE_ARRAYS = ("x", "y", "vx", "vy", "fx", "fy")
BUBBLE_ARRAYS = ("first", "count", "gas_constant", "nominal_radius")


class StaleView(RuntimeError):
    """A view taken before the engine's arrays were resized (a break-up split): its memory is
    gone, so it refuses to be read or written; take the view again."""


class View(np.lib.mixins.NDArrayOperatorsMixin):
    """A NumPy view of one of the engine's arrays that knows when it goes stale.

    It reads and writes the engine's memory (no copy): indexing, slicing, assignment, NumPy
    functions and arithmetic all go to the array the engine holds now. A break-up split resizes
    the arrays; after it, every use of a view taken before raises StaleView instead of touching
    freed memory. np.asarray(view) gives the plain ndarray (fast, unchecked: do not keep it
    across a step that may split a bubble)."""

    __slots__ = ("_owner", "_name", "_generation")

    def __init__(self, owner, name):
        self._owner, self._name, self._generation = owner, name, owner._sim.generation

    def _array(self):
        sim = self._owner._sim
        if sim.generation != self._generation:
            raise StaleView(f"the view of {self._name!r} was taken before the engine's arrays were resized "
                            f"(a break-up split, now at step {sim.step_count}): take it again, "
                            f"e.g. sim.nodes({self._name!r})")
        return sim._view(self._name)

    def __array__(self, dtype=None, copy=None):
        a = self._array()
        return a if dtype is None else a.astype(dtype)

    def __array_ufunc__(self, ufunc, method, *inputs, **kwargs):
        inputs = tuple(x._array() if isinstance(x, View) else x for x in inputs)
        if "out" in kwargs:
            kwargs["out"] = tuple(x._array() if isinstance(x, View) else x for x in kwargs["out"])
        return getattr(ufunc, method)(*inputs, **kwargs)

    def __array_function__(self, func, types, args, kwargs):
        unwrap = lambda v: v._array() if isinstance(v, View) else v  # noqa: E731
        args = tuple(unwrap(a) for a in args)
        kwargs = {k: unwrap(v) for k, v in kwargs.items()}
        return func(*args, **kwargs)

    def __getitem__(self, key):
        return self._array()[key]

    def __setitem__(self, key, value):
        self._array()[key] = value

    def __len__(self):
        return len(self._array())

    def __iter__(self):
        return iter(self._array())

    def __getattr__(self, attr):  # shape, dtype, flags, mean(), copy(), ...
        return getattr(self._array(), attr)

    def __repr__(self):
        try:
            return f"dysmal.View({self._name!r}, {self._array()!r})"
        except StaleView:
            return f"dysmal.View({self._name!r}, stale)"


def engine_commit():
    """The git commit the engine was built from ("-dirty" with uncommitted changes)."""
    return _module().engine_commit()


def engine_sources():
    """16 hex digits of the digest of the sources and toolchain the engine was built from
    (cmake/BuildInfo.cmake); a checkpoint records it, and another build's resume is refused."""
    return _module().engine_sources()


class Simulation:
    """One simulation: a pipeline loaded, stepped from Python.

    step(n) runs n steps (the first call starts the run); run() runs the pipeline's "run" length
    and finishes (flushes the observables' files). time, dt, step_count, node_count and
    bubble_count read the state; pipeline is the resolved pipeline (every default filled in).
    Simulation(pipeline, checkpoint=PATH) continues a run that checkpoint(PATH) saved, with the
    same pipeline (refused, naming both hashes, with another); step(n) goes on from there. A
    checkpoint of a build of other sources is refused too (the run would mix two builds), unless
    allow_other_build=True.
    """

    def __init__(self, pipeline, checkpoint=None, allow_other_build=False):
        if isinstance(pipeline, dict):
            text, base = json.dumps(pipeline), os.getcwd()
        elif isinstance(pipeline, os.PathLike) or (isinstance(pipeline, str) and not pipeline.lstrip().startswith("{")):
            path = os.fspath(pipeline)
            with open(path) as f:
                text = f.read()
            base = os.path.dirname(os.path.abspath(path))
        elif isinstance(pipeline, str):
            text, base = pipeline, os.getcwd()
        else:
            raise TypeError(f"a pipeline is a dict, a JSON string or a file path, not {type(pipeline).__name__}")
        if allow_other_build and not checkpoint:
            raise ValueError("allow_other_build is for a run continued from a checkpoint")
        self._sim = _module().Simulation(text, base, os.fspath(checkpoint) if checkpoint else "",
                                         bool(allow_other_build))

    def checkpoint(self, path):
        """Writes the state (with its forces and masses), the observables' windows and the
        averaging switch to path (the engine's checkpoint format: header, length, checksum;
        written atomically). Simulation(pipeline, checkpoint=path) continues from it bit for bit."""
        self._sim.checkpoint(os.fspath(path))

    def step(self, n=1):
        """Runs n steps; returns how many ran (fewer only after SIGINT or SIGTERM)."""
        return self._sim.step(int(n))

    def run(self):
        """Runs the pipeline's run length ("run": steps or duration) and finishes the run."""
        done = self._sim.step(self._sim.run_steps)
        self._sim.finish()
        return done

    def finish(self):
        self._sim.finish()

    time = property(lambda self: self._sim.time, doc="simulated time (s)")
    dt = property(lambda self: self._sim.dt, doc="time step (s)")
    step_count = property(lambda self: self._sim.step_count)
    node_count = property(lambda self: self._sim.node_count)
    bubble_count = property(lambda self: self._sim.bubble_count)

    @property
    def pipeline(self):
        """The resolved pipeline, every default filled in, as a dict."""
        return json.loads(self._sim.resolved_text)

    def _view(self, name, allowed):
        if name not in allowed:
            raise KeyError(f"no array {name!r}: the arrays are {', '.join(allowed)}")
        return View(self, name)

    generation = property(lambda self: self._sim.generation,
                          doc="how many times the engine's arrays were resized (a view of an older one is stale)")

    def nodes(self, name):
        """A node array (x, y, vx, vy, fx, fy) as a view of the engine's memory (dysmal.View):
        writing it between steps changes the state the next step starts from. A break-up split
        resizes the arrays; a view taken before then raises dysmal.StaleView when used."""
        return self._view(name, NODE_ARRAYS)

    def bubbles(self, name):
        """A bubble array (first, count: each bubble's node range; gas_constant, nominal_radius)."""
        return self._view(name, BUBBLE_ARRAYS)

    def budget(self):
        """The power budget's channels (spec 6), J accumulated since the run started: walls (the
        walls' work on the foam), films (dissipated in the films), nonconservative (the forces'
        work beyond their stored energies' change), post_kinetic and post_stored (what post-step
        modules changed). Their sum is the change of energy()["total"], up to the integrator's
        error (docs/model.md, the budget)."""
        return dict(self._sim.budget())

    def energy(self):
        """The energy the budget keeps, J: kinetic, and total (kinetic plus every force's stored
        energy)."""
        return dict(self._sim.energy())

    averaging = property(lambda self: self._sim.averaging,
                         lambda self, on: setattr(self._sim, "averaging", bool(on)),
                         doc="whether the observables add their samples to the window (the shear driver sets it "
                             "after each hold's transient)")

    def begin_window(self, averaging=True):
        """Starts a new averaging window in every observable (the shear driver does it at each hold)
        and, by default, switches averaging on."""
        self._sim.begin_window()
        self.averaging = averaging

    def window(self):
        """Each observable's results over the window so far, as a list of (type, {name: value}) in
        the pipeline's order: wall_stress gives shear_stress, shear_stress_std, ...; deformation
        gives deformation and nematic_order; as the summary's columns (docs/shear.md)."""
        return [(t, dict(v)) for t, v in self._sim.window()]

    def areas(self):
        """Each bubble's area (m^2), computed now."""
        return np.array(self._sim.areas())

    def pressures(self):
        """Each bubble's gas pressure (Pa), the ideal gas's w_b / (A dz)."""
        return np.array(self._sim.pressures())
