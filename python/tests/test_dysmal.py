"""The Python package against what is known independently (docs/python.md): Laplace's law for a
relaxed regular polygon, the views aliasing the engine's memory, the loader's errors naming the
JSON path. Run by ctest: /usr/bin/python3 -m pytest python/tests (PYTHONPATH=build/python)."""
import json
import math
import os

import numpy as np
import pytest

import dysmal

HERE = os.path.dirname(os.path.abspath(__file__))
SIGMA, P_OUT, DEPTH = 0.014, 1e5, 0.002


def one_bubble(nodes=40, radius=0.98e-3, damping=1e5, dt=1e-6):
    """One bubble of `nodes` nodes, started 2 % smaller than its nominal 1 mm (as the C++ test)."""
    return {"materials": {"surface_tension": SIGMA, "viscosity": 1.8e-3, "density": 1000, "p_out": P_OUT},
            "scene": {"box": {"depth": DEPTH},
                      "bubbles": [{"center": [0, 0], "radius": radius, "nominal_radius": 1e-3, "nodes": nodes}]},
            "forces": [{"type": "surface_tension"}, {"type": "ideal_gas_pressure"},
                       {"type": "node_damping", "rate": damping}],
            "integrator": {"type": "velocity_verlet", "dt": dt},
            "run": {"steps": 4000}}


@pytest.mark.parametrize("n", [10, 40])
def test_laplace_law_of_the_relaxed_polygon(n):
    # A regular n-gon of circumradius r under tension sigma balances p_in - p_out =
    # sigma / (r cos(pi/n)) (the polygon's Laplace law; tests/test_bubble_forces.cc derives it).
    sim = dysmal.Simulation(one_bubble(nodes=n))
    sim.run()
    x, y = sim.nodes("x"), sim.nodes("y")
    r = np.hypot(x - x.mean(), y - y.mean()).mean()
    dp = sim.pressures()[0] - P_OUT
    exact = SIGMA / (r * math.cos(math.pi / n))
    # the residual after 4 ms of damping is ~1e-12 of the pressure jump in the C++ test; the
    # centroid here is the nodes' mean, exact for a regular polygon
    assert dp == pytest.approx(exact, rel=1e-8)
    assert sim.time == pytest.approx(4000 * 1e-6, rel=1e-12)


def test_views_alias_the_engines_memory():
    sim = dysmal.Simulation(one_bubble(damping=1e5))
    sim.run()  # at rest in equilibrium: every node's force is ~0
    fx = sim.nodes("fx")
    assert np.abs(fx).max() < 1e-9
    x = sim.nodes("x")
    assert not x.flags["OWNDATA"]  # a view, not a copy
    k = int(np.argmax(x))  # the node furthest along +x: moving it outward stretches its segments
    x[k] += 1e-6
    assert sim.nodes("x")[k] == x[k]  # a new view sees the write
    sim.step(1)
    # the tension pulls the moved node back (inward, -x), far above the equilibrium's residual
    assert sim.nodes("fx")[k] < -1e-6
    # a copy is not the engine's memory: changing it changes nothing
    before = sim.nodes("x").copy()
    c = sim.nodes("x").copy()
    c[:] = 0
    assert np.array_equal(sim.nodes("x"), before)


def test_dict_string_and_file_give_the_same_run(tmp_path):
    p = one_bubble()
    path = tmp_path / "p.json"
    path.write_text(json.dumps(p))
    runs = [dysmal.Simulation(p), dysmal.Simulation(json.dumps(p)), dysmal.Simulation(str(path)),
            dysmal.Simulation(path)]
    for s in runs:
        s.step(500)
    for s in runs[1:]:
        assert np.array_equal(s.nodes("x"), runs[0].nodes("x"))
    assert runs[0].pipeline["integrator"]["dt"] == 1e-6


def test_bad_pipeline_names_the_json_path():
    p = one_bubble()
    p["integrator"]["dt"] = -1
    with pytest.raises(dysmal.ConfigError, match=r"integrator\.dt"):
        dysmal.Simulation(p)
    p = one_bubble()
    p["forces"][0]["tension_law"] = "x"  # an unknown key
    with pytest.raises(dysmal.ConfigError, match=r"forces\[0\]"):
        dysmal.Simulation(p)
    with pytest.raises(dysmal.ConfigError, match="not valid JSON"):
        dysmal.Simulation("{not json")


def test_read_csv_reads_plain_and_compressed_series(tmp_path):
    for compress in (False, True):
        p = one_bubble()
        p["observables"] = [{"type": "energy", "every": 100}]
        p["output"] = {"dir": str(tmp_path / f"run_{compress}"), "compress": compress}
        sim = dysmal.Simulation(p)
        sim.run()
        e = dysmal.read_csv(str(tmp_path / f"run_{compress}" / "energy.csv"))
        assert e["step"][0] == 0 and e["step"][-1] == 4000 and len(e["step"]) == 41


def elongated_bubble_that_splits():
    """One bubble drawn with aspect 3 and a break-up module whose criterion is an aspect of 2: it
    splits at the first check (step 10)."""
    return {"scene": {"box": {"depth": DEPTH},
                      "bubbles": [{"center": [0, 0], "radius": 1e-3, "aspect": 3.0, "nodes": 60}]},
            "forces": [{"type": "surface_tension"}, {"type": "ideal_gas_pressure"},
                       {"type": "node_damping", "rate": 1e4}],
            "integrator": {"type": "velocity_verlet", "dt": 1e-6},
            "post_step": [{"type": "breakup", "criterion": "aspect", "critical_aspect": 2.0, "check_every": 10}],
            "run": {"steps": 100}}


def test_a_view_taken_before_a_split_raises_instead_of_reading_freed_memory():
    sim = dysmal.Simulation(elongated_bubble_that_splits())
    x, first = sim.nodes("x"), sim.bubbles("first")
    assert len(x) == 60 and sim.bubble_count == 1
    sim.step(5)  # no split yet: the view still holds and sees the engine's memory
    assert x[3] == sim.nodes("x")[3] and sim.generation == 0
    sim.step(95)
    assert sim.bubble_count == 2 and sim.generation == 1  # the split resized the arrays
    for use in (lambda: x[0], lambda: x + 1.0, lambda: np.asarray(x), lambda: x.mean(), lambda: len(first)):
        with pytest.raises(dysmal.StaleView, match="take it again"):
            use()
    with pytest.raises(dysmal.StaleView):
        x[0] = 0.0
    assert "stale" in repr(x)
    fresh = sim.nodes("x")  # a view taken again is of the new arrays
    assert len(fresh) == sim.node_count and sim.node_count != 60
    assert int(sim.bubbles("count").sum()) == sim.node_count


def one_bubble_between_walls(dt=1e-6):
    """One 1-mm bubble in a 2.02-mm gap, 10 um from each wall (the wall films' d_e, inside their
    viscous range d_int = 20 um), the top wall moving at 0.02 m/s: the walls do work, the wall
    films dissipate, the outline settles."""
    return {"scene": {"box": {"depth": DEPTH, "periodic_x": True, "length_x": 0.006, "walls": True,
                              "height_y": 0.00202, "wall_velocity": [0.0, 0.02]},
                      "bubbles": [{"center": [0.003, 0.00101], "radius": 1e-3, "nodes": 60}]},
            "forces": [{"type": "surface_tension"}, {"type": "ideal_gas_pressure"}, {"type": "wall_contact"}],
            "integrator": {"type": "velocity_verlet", "dt": dt},
            "observables": [{"type": "wall_stress", "every": 10}],
            "run": {"steps": 20000}}


def books_residual(dt):
    """The budget's books against the energy measured on the state over 10 ms (after 5 ms):
    walls + post-step + nonconservative - films - (change of the total energy), over the largest
    of those terms."""
    sim = dysmal.Simulation(one_bubble_between_walls(dt))
    sim.step(round(0.005 / dt))
    e0, b0 = sim.energy()["total"], sim.budget()
    sim.step(round(0.01 / dt))
    e1, b1 = sim.energy()["total"], sim.budget()
    d = {k: b1[k] - b0[k] for k in b1}
    assert d["walls"] > 0 and d["films"] > 0  # both channels are at work
    terms = [d["walls"], d["films"], d["nonconservative"], e1 - e0]
    res = d["walls"] + d["post_kinetic"] + d["post_stored"] + d["nonconservative"] - d["films"] - (e1 - e0)
    return abs(res) / max(abs(t) for t in terms)


def test_the_budgets_channels_close_on_the_energy_of_the_state():
    # Measured (2026-12-22): 5.6e-4 of the largest term at dt = 1 us, 1.9e-4 at 0.5 us: the
    # integrator's error, falling with dt. The bound is 4 times the measured value at 1 us.
    at_dt, at_half = books_residual(1e-6), books_residual(5e-7)
    assert at_dt < 2.5e-3
    assert at_half < at_dt


def test_window_means_are_the_means_of_the_series(tmp_path):
    p = one_bubble_between_walls()
    p["output"] = {"dir": str(tmp_path / "w")}
    sim = dysmal.Simulation(p)
    sim.step(3000)
    assert sim.averaging is False
    sim.begin_window()
    start = sim.step_count
    sim.step(2000)
    sim.finish()
    (kind, values), = sim.window()
    assert kind == "wall_stress"
    series = dysmal.read_csv(str(tmp_path / "w" / "wall_stress.csv"))
    taken = series["step"] > start  # the samples taken while averaging (every 10 steps)
    assert values["stress_samples"] == taken.sum() == 200
    # the running mean against numpy's mean of the written rows (12 significant digits)
    assert values["shear_stress"] == pytest.approx(series["stress_mean"][taken].mean(), rel=1e-10)
    assert values["stress_bottom"] == pytest.approx(series["stress_bottom"][taken].mean(), rel=1e-10)


def two_bubbles_colliding():
    """Two bubbles 0.5 mm apart moving at each other at 0.2 m/s: their films engage after about
    1.25 ms (the contact's neighbour lists, the films' dissipation)."""
    return {"scene": {"box": {"periodic_x": True, "length_x": 0.01, "walls": True, "height_y": 0.004},
                      "bubbles": [{"center": [0.0035, 0.002], "radius": 1e-3, "nodes": 40, "velocity": [0.2, 0.0]},
                                  {"center": [0.0060, 0.002], "radius": 1e-3, "nodes": 40, "velocity": [-0.2, 0.0]}]},
            "forces": [{"type": "surface_tension"}, {"type": "ideal_gas_pressure"},
                       {"type": "segment_contact"}, {"type": "wall_contact"}],
            "integrator": {"type": "euler", "dt": 1e-6},
            "observables": [{"type": "wall_stress", "every": 10}],
            "run": {"steps": 3500}}


def test_checkpoint_and_restore_continue_bit_for_bit(tmp_path):
    a = dysmal.Simulation(two_bubbles_colliding())
    a.step(500)
    a.begin_window()
    a.step(500)
    a.checkpoint(tmp_path / "c.dat")
    a.step(2500)  # through the collision
    assert a.budget()["films"] > 0
    b = dysmal.Simulation(two_bubbles_colliding(), checkpoint=tmp_path / "c.dat")
    assert b.step_count == 1000 and b.averaging
    b.step(2500)
    for k in ("x", "y", "vx", "vy", "fx", "fy"):
        assert np.array_equal(np.asarray(a.nodes(k)), np.asarray(b.nodes(k))), k
    assert a.window() == b.window() and a.budget() == b.budget()
    # another pipeline is refused, naming the hashes
    other = two_bubbles_colliding()
    other["integrator"]["dt"] = 5e-7
    with pytest.raises(dysmal.ConfigError, match="another pipeline"):
        dysmal.Simulation(other, checkpoint=tmp_path / "c.dat")
    (tmp_path / "bad.dat").write_text("not a checkpoint")
    with pytest.raises(dysmal.ConfigError, match="bad.dat"):
        dysmal.Simulation(two_bubbles_colliding(), checkpoint=tmp_path / "bad.dat")


def rewrite_checkpoint(path, edit):
    """The checkpoint at path with its payload changed by edit, in the engine's file format
    (engine/Checkpoint.cc: a header with the payload's length and its 64-bit FNV-1a, written
    here from that description), so that it reads as another build's. The engine's offset basis
    is 1469598103934665603, one digit short of FNV's published 14695981039346656037; a checksum
    either way, and the files' format, so it is the one used here."""
    body = json.loads(open(path, "rb").read().split(b"\n", 1)[1])
    edit(body)
    text = json.dumps(body, separators=(",", ":")).encode()
    h = 1469598103934665603
    for c in text:
        h = ((h ^ c) * 0x100000001b3) & 0xFFFFFFFFFFFFFFFF
    open(path, "wb").write(b"dysmal-checkpoint-1 %d %016x\n" % (len(text), h) + text)


def test_a_checkpoint_of_other_sources_is_refused_unless_allowed(tmp_path):
    a = dysmal.Simulation(two_bubbles_colliding())
    a.step(500)
    a.checkpoint(tmp_path / "c.dat")
    record = json.loads(open(tmp_path / "c.dat", "rb").read().split(b"\n", 1)[1])["engine"]
    assert record == {"commit": dysmal.engine_commit(), "sources": dysmal.engine_sources()}
    a.step(1000)
    rewrite_checkpoint(tmp_path / "c.dat", lambda p: p["engine"].update(sources="0123456789abcdef"))
    with pytest.raises(dysmal.ConfigError, match="sources 0123456789abcdef.*allow_other_build=True"):
        dysmal.Simulation(two_bubbles_colliding(), checkpoint=tmp_path / "c.dat")
    b = dysmal.Simulation(two_bubbles_colliding(), checkpoint=tmp_path / "c.dat", allow_other_build=True)
    b.step(1000)  # the same code underneath: it goes on bit for bit
    assert np.array_equal(np.asarray(a.nodes("x")), np.asarray(b.nodes("x")))
    with pytest.raises(ValueError, match="allow_other_build"):
        dysmal.Simulation(two_bubbles_colliding(), allow_other_build=True)


SHEAR = os.environ.get("DYSMAL_SHEAR", os.path.join(HERE, "..", "..", "build", "shear"))


def tree(d):
    """Every file under d (the folder lock left out) with its bytes."""
    out = {}
    for root, _, names in os.walk(d):
        for n in names:
            if n != ".dysmal.lock":
                p = os.path.join(root, n)
                out[os.path.relpath(p, d)] = open(p, "rb").read()
    return out


@pytest.mark.skipif(not os.path.exists(SHEAR), reason="the shear program is not built")
@pytest.mark.parametrize("threads", [1, 2])
def test_the_python_shear_run_writes_the_programs_files_byte_for_byte(tmp_path, threads):
    import subprocess
    import sys
    import dysmal.shear
    sys.path.insert(0, os.path.join(HERE, "..", "..", "tests"))
    from tiny_sweep import tiny_sweep
    p = tiny_sweep(observables=[{"type": "snapshots", "every": 2000}, {"type": "energy", "every": 500}])
    path = tmp_path / "tiny.json"
    path.write_text(json.dumps(p))
    prog = subprocess.run([SHEAR, "--config", str(path), "--out", str(tmp_path / "program"), "--threads",
                           str(threads)], capture_output=True, text=True)
    assert prog.returncode == 0, prog.stderr[-500:]
    assert dysmal.shear.run(path, out=tmp_path / "python", threads=threads) == 0
    a, b = tree(tmp_path / "program"), tree(tmp_path / "python")
    assert sorted(a) == sorted(b) and "summary.csv" in a and "final_state.json" in a
    # pipeline.json records the output folder it was given; every other byte is the same
    pa, pb = json.loads(a.pop("pipeline.json")), json.loads(b.pop("pipeline.json"))
    assert pa["output"].pop("dir").endswith("program") and pb["output"].pop("dir").endswith("python")
    assert pa == pb
    differ = [k for k in a if a[k] != b[k]]
    assert differ == [], f"files that differ: {differ}"
    # a second run into the same folder is refused as the program refuses it
    with pytest.raises(dysmal.ConfigError, match="overwrite"):
        dysmal.shear.run(path, out=tmp_path / "python", threads=threads)


@pytest.mark.skipif(not os.path.exists(SHEAR), reason="the shear program is not built")
def test_the_readers_read_what_the_run_wrote_plain_and_compressed(tmp_path):
    import gzip
    import shutil
    import subprocess
    import sys
    sys.path.insert(0, os.path.join(HERE, "..", "..", "tests"))
    from tiny_sweep import tiny_sweep
    p = tiny_sweep(observables=[{"type": "snapshots", "every": 4000}])
    path = tmp_path / "tiny.json"
    path.write_text(json.dumps(p))
    run = tmp_path / "run"
    assert subprocess.run([SHEAR, "--config", str(path), "--out", str(run), "--threads", "1"],
                          capture_output=True).returncode == 0
    state = dysmal.read_state(run / "final_state.json")
    last = sorted((run / "snapshots").iterdir())[-1]
    assert last.name == f"snap_{state['step']:010d}.vtp"  # the final step's snapshot
    for name in ("final_state.json", f"snapshots/{last.name}"):  # compressed as a finished study keeps them
        with open(run / name, "rb") as src, gzip.open(str(run / name) + ".gz", "wb") as dst:
            shutil.copyfileobj(src, dst)
    snap, snap_gz = dysmal.read_snapshot(last), dysmal.read_snapshot(str(last) + ".gz")
    assert np.array_equal(snap.points, snap_gz.points)
    assert dysmal.read_state(str(run / "final_state.json") + ".gz") == state
    x = np.concatenate([b["x"] for b in state["bubbles"]])
    y = np.concatenate([b["y"] for b in state["bubbles"]])
    n = len(x)
    assert len(snap.polygons) == len(state["bubbles"]) == 12 and len(snap.lines) == 2
    assert sum(len(r) for r in snap.polygons) == n and snap.points.shape == (n + 4, 2)
    # the snapshot writes 9 significant digits: positions to 1e-9 of the box
    assert np.abs(snap.points[:n, 0] - x).max() < 1e-8 * 8e-3 and np.abs(snap.points[:n, 1] - y).max() < 1e-8 * 6e-3
    assert snap.bubble("area").shape == (12,) and (snap.bubble("area") > 0).all()
    assert (snap.cell["area"][:2] == 0).all()  # the walls' lines come first and have no area
    # a CSV with empty cells (the velocity profile's empty bins) reads them as NaN
    rows = dysmal.read_rows(run / "velocity_profile.csv")
    cols = dysmal.read_csv(run / "velocity_profile.csv")
    assert len(rows) == len(next(iter(cols.values())))


def test_the_analysis_against_hand_computed_values():
    from dysmal import analysis
    assert analysis.layering_contrast([0.25] * 4) == 0  # a uniform gap
    assert analysis.layering_contrast([0.0, 0.5, 0.0, 0.5]) == pytest.approx(1.0)  # std 0.25 over mean 0.25
    assert math.isnan(analysis.layering_contrast([])) and math.isnan(analysis.layering_contrast([0, 0]))
    assert analysis.halves([3.0] * 16) == 0 and analysis.halves([1.0] * 7) is None
    # blocks 0,0,0,0,1,1,1,1: m2 - m1 = 1, the blocks' std = sqrt(2/7) (n - 1), so the ratio is
    # 1 / (sqrt(2/7) / sqrt(2)) = sqrt(7); the drift is 1 over the blocks' mean 0.5
    ratio, drift = analysis.halves_drift([0.0] * 8 + [1.0] * 8)
    assert ratio == pytest.approx(math.sqrt(7)) and drift == pytest.approx(2.0)
    # the same blocks' standard error of the mean: sqrt(2/7) / sqrt(8)
    assert analysis.block_standard_error([0.0] * 8 + [1.0] * 8) == pytest.approx(math.sqrt(2 / 7) / math.sqrt(8))
    assert analysis.block_standard_error([1.0] * 7) is None
    # the ellipse of a 400-gon on an ellipse of semi-axes 3 and 1 at 30 degrees
    t = np.linspace(0, 2 * np.pi, 400, endpoint=False)
    c, s = math.cos(math.pi / 6), math.sin(math.pi / 6)
    xs, ys = 5 + 3 * np.cos(t) * c - np.sin(t) * s, -2 + 3 * np.cos(t) * s + np.sin(t) * c
    (cx, cy), a, b, theta = analysis.ellipse_of(list(xs), list(ys))
    assert (cx, cy) == (pytest.approx(5), pytest.approx(-2)) and theta == pytest.approx(math.pi / 6)
    assert a == pytest.approx(3, rel=1e-3) and b == pytest.approx(1, rel=1e-3)  # the polygon's moments


def test_herschel_bulkley_fit_and_its_bootstrap():
    from dysmal import analysis
    rates = [10 ** (k / 10) for k in range(-10, 11)]  # two decades, 10 per decade, as the study's
    # noise-free points give the parameters back (the fit is exact in (tau_y, K) for each n)
    f = analysis.herschel_bulkley(rates, [0.5 + 0.8 * g ** 0.5 for g in rates])
    assert f["tau_y"] == pytest.approx(0.5, abs=1e-6) and f["K"] == pytest.approx(0.8, rel=1e-6)
    assert f["n"] == pytest.approx(0.5, abs=1e-6) and f["rms"] < 1e-8
    # a power law: no yield stress; a curve that would need a negative one is held at tau_y = 0
    assert analysis.herschel_bulkley(rates, [2 * g ** 0.7 for g in rates])["tau_y"] == pytest.approx(0, abs=1e-8)
    held = analysis.herschel_bulkley(rates, [max(2 * g ** 0.7 - 0.05, 0.01) for g in rates])
    assert held["tau_y"] == 0 and held["rms"] > 0
    assert analysis.herschel_bulkley([1, 2], [1, 2]) is None
    # three trajectories with 1 % noise: the 95 % intervals hold the truth, are of the noise's
    # size (a 1 % error over two decades moves n by a few hundredths), and repeat with the seed
    import random
    rng = random.Random(3)
    groups = [[(g, (0.5 + 0.8 * g ** 0.5) * (1 + 0.01 * rng.gauss(0, 1))) for g in rates] for _ in range(3)]

    def fit(pts):
        return analysis.herschel_bulkley([p[0] for p in pts], [p[1] for p in pts])
    ci, ok = analysis.bootstrap(groups, fit, draws=200)
    assert ok == 200
    for key, truth in (("tau_y", 0.5), ("K", 0.8), ("n", 0.5)):
        whole, lo, hi = ci[key]
        assert lo <= truth <= hi and hi - lo < 0.2 * truth
    assert analysis.bootstrap(groups, fit, draws=200) == (ci, ok)
