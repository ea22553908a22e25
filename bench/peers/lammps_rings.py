#!/usr/bin/python3
"""Our benchmark and LAMMPS side by side, in one run (issue 11, "peers measured side by side").

Runs build/bench/dysmal-bench (the standard scene: 240 bubbles x 40 nodes sheared at 116 1/s,
film law, semi-implicit Euler) on 1 and 2 threads, then Debian's `lmp` on the closest scene
LAMMPS can do: the same 9600 nodes as 240 rings (the node positions of a relaxed 240-bubble foam,
by default run III's final state of the reduced study), each ring held by harmonic bonds between
neighbours and harmonic angles at every node, a short-range repulsive pair force (`pair soft`,
A [1 + cos(pi r / r_c)] with r_c = 1.2 bead spacings, A = 1: finite at r = 0, since the foam's films put
beads of neighbouring rings 0.06 spacings apart, where a Lennard-Jones core would blow the scene
apart) between beads of different rings and of the same ring beyond its neighbours, 2D, periodic, NVE
with a small temperature so neighbour lists are rebuilt. 1 and 2 MPI ranks. Prints node-steps/s
(ours) and atom-steps/s (LAMMPS) and their ratios.

What each side computes, so the ratio is read fairly:
  ours:   per node, surface tension along both segments, gas pressure on the polygon, the film
          law against the nearest segment of every other bubble within d_int (node-segment
          pairs, with viscous and elastic parts), wall contacts, outline redistribution every
          2 steps (every step in the study's pipeline, --study, the default since issue 19), the
          guard, the observables; double precision.
  LAMMPS: per bead, 2 bonds (ring and spoke to the ring's centre atom, the spokes standing in
          for the gas pressure so that the rings stay pressed together), 1 angle, soft pairs
          within 1.2 bead spacings (atom-atom pairs, neighbour skin 0.3), velocity Verlet; no
          walls, no redistribution, no observables; double precision. Rates are per bead.
Ours does more per node; LAMMPS's pair loop is the more tuned. Units: LAMMPS lj units, lengths
scaled so that the mean bead spacing is 1 sigma.

  /usr/bin/python3 bench/peers/lammps_rings.py [--build build] [--state FILE] [--steps 4000]
Needs: apt-get install lammps (and mpi-default-bin, which it pulls in).
"""
import argparse
import gzip
import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def ours(build, threads, steps, study=None):
    cmd = [os.path.join(os.path.abspath(build), "bench", "dysmal-bench"), str(steps), "--threads",
           str(threads)]
    if study:
        cmd += ["--study", os.path.abspath(study)]
    out = subprocess.run(cmd, capture_output=True, text=True, cwd=tempfile.gettempdir())
    if out.returncode != 0:
        sys.exit(f"lammps_rings.py: error: dysmal-bench failed: {out.stderr.strip()[-500:]}")
    m = re.findall(r"node-steps/s: ([0-9.e+]+) \(threads=(\d+)\)", out.stdout)
    if not m:
        sys.exit("lammps_rings.py: error: no 'node-steps/s:' line from dysmal-bench")
    return float(m[-1][0])


def write_data(state_path, path, length_x):
    with (gzip.open(state_path, "rt") if state_path.endswith(".gz") else open(state_path)) as f:
        state = json.load(f)
    rings = [(b["x"], b["y"]) for b in state["bubbles"]]
    spacing = []
    for xs, ys in rings:
        n = len(xs)
        spacing += [math.hypot(xs[(i + 1) % n] - xs[i], ys[(i + 1) % n] - ys[i]) for i in range(n)]
    scale = 1.0 / (sum(spacing) / len(spacing))  # mean bead spacing = 1 sigma
    # The foam's own box: periodic in x with the seed's period, walls at the state's walls in y
    # (a box with room to spare lets the packing spread out and the films open).
    y0 = min(w["y"] for w in state["walls"])
    x0 = 0.0
    lx = length_x * scale
    ly = (max(w["y"] for w in state["walls"]) - y0) * scale
    # The rings' beads, then one centre atom per ring (type 2) tied to each bead by a harmonic
    # spoke at the bead's initial distance: the spokes stand in for our gas pressure and keep
    # the rings inflated and pressed together across their films, as in our foam (without them
    # the rings drift apart: the previous version of this script ended with 0.43 pair
    # neighbours per atom; the script prints the counts at the start, after the warm-up and at
    # the end).
    atoms, bonds, angles, bond_types = [], [], [], []
    k = 0
    beads = sum(len(xs) for xs, _ in rings)
    for mol, (xs, ys) in enumerate(rings, start=1):
        n = len(xs)
        first = k + 1
        px = [(x - x0) * scale for x in xs]  # LAMMPS maps x back into the period
        py = [(y - y0) * scale for y in ys]
        for i in range(n):
            k += 1
            atoms.append(f"{k} {mol} 1 {px[i]:.6f} {py[i]:.6f} 0.0")
        cx, cy = sum(px) / n, sum(py) / n
        centre = beads + mol
        atoms.append(f"{centre} {mol} 2 {cx:.6f} {cy:.6f} 0.0")
        ring_type, spoke_type = 2 * mol - 1, 2 * mol
        side = sum(math.hypot(px[(i + 1) % n] - px[i], py[(i + 1) % n] - py[i]) for i in range(n)) / n
        radius = sum(math.hypot(px[i] - cx, py[i] - cy) for i in range(n)) / n
        bond_types += [(ring_type, side), (spoke_type, radius)]
        for i in range(n):
            a, b, c = first + (i - 1) % n, first + i, first + (i + 1) % n
            bonds.append(f"{len(bonds) + 1} {ring_type} {b} {c}")
            bonds.append(f"{len(bonds) + 1} {spoke_type} {centre} {b}")
            angles.append(f"{len(angles) + 1} 1 {a} {b} {c}")
    atoms.sort(key=lambda line: int(line.split()[0]))
    with open(path, "w") as f:
        f.write(f"{len(rings)} rings of beads with centre atoms, from {os.path.relpath(state_path, ROOT)}\n\n")
        f.write(f"{len(atoms)} atoms\n{len(bonds)} bonds\n{len(angles)} angles\n")
        f.write(f"2 atom types\n{len(bond_types)} bond types\n1 angle types\n\n")
        f.write(f"0 {lx:.6f} xlo xhi\n0 {ly:.6f} ylo yhi\n-0.5 0.5 zlo zhi\n\n")
        f.write("Masses\n\n1 1.0\n2 1.0\n\nAtoms # molecular\n\n" + "\n".join(atoms) + "\n\n")
        f.write("Bond Coeffs # harmonic\n\n" + "\n".join(f"{t} 100.0 {r0:.6f}" for t, r0 in bond_types) + "\n\n")
        f.write("Bonds\n\n" + "\n".join(bonds) + "\n\nAngles\n\n" + "\n".join(angles) + "\n")
    return beads
    return len(atoms)


INPUT = """units lj
dimension 2
boundary p f p
atom_style molecular
bond_style harmonic
angle_style harmonic
read_data rings.data
angle_coeff 1 20.0 171.0
pair_style soft 1.2
pair_coeff 1 1 1.0
pair_coeff 1 2 0.0
pair_coeff 2 2 0.0
special_bonds lj 0.0 1.0 1.0
neighbor 0.3 bin
neigh_modify exclude type 1 2 exclude type 2 2
comm_modify cutoff 12.0
neigh_modify every 1 delay 0 check yes
velocity all create 0.05 12345
fix 1 all nve
fix 2 all enforce2d
fix 3 all wall/reflect ylo EDGE yhi EDGE
timestep 0.002
thermo 1000
run 0
run 500
run {steps}
"""


def lammps(workdir, ranks, steps, beads):
    with open(os.path.join(workdir, "in.rings"), "w") as f:
        f.write(INPUT.format(steps=steps))
    cmd = ["lmp", "-in", "in.rings", "-log", f"log.{ranks}"]
    if ranks > 1:
        cmd = ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", str(ranks)] + cmd
    out = subprocess.run(cmd, capture_output=True, text=True, cwd=workdir)
    if out.returncode != 0:
        sys.exit(f"lammps_rings.py: error: lmp failed ({ranks} ranks): {(out.stdout + out.stderr)[-800:]}")
    loops = re.findall(r"Loop time of ([0-9.e+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms", out.stdout)
    t, _, n, _ = loops[-1]
    neighs = [float(v) for v in re.findall(r"Ave neighs/atom = ([0-9.e+-]+)", out.stdout)]
    # Rates per bead (the centre atoms are bookkeeping for the spokes, like our bubbles).
    return int(n) * beads / float(t), neighs


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--state", default=os.path.join(ROOT, "workflow/results/reduced/run_III/final_state.json.gz"))
    ap.add_argument("--steps", type=int, default=4000, help="steps of each side's timed part")
    ap.add_argument("--length", type=float, default=47e-3, help="the state's period along x (m)")
    ap.add_argument("--study", default=os.path.join(ROOT, "examples/runs/run_V.json"),
                    help="ours runs dysmal-bench --study FILE, the study's own pipeline (issue 19: "
                         "redistribution every step, the study's observables); '' for the standard scene")
    a = ap.parse_args()
    if not shutil.which("lmp"):
        sys.exit("lammps_rings.py: error: lmp not found: apt-get install lammps")
    work = tempfile.mkdtemp(prefix="dysmal-peers-")
    n = write_data(a.state, os.path.join(work, "rings.data"), a.length)
    print(f"# {n} atoms; ours first, then LAMMPS, {a.steps} steps each", flush=True)
    print(f"# ours: " + (f"the study's pipeline, {a.study}" if a.study else "the standard scene"), flush=True)
    o1 = ours(a.build, 1, a.steps, a.study)
    o2 = ours(a.build, 2, a.steps, a.study)
    l1, neighs = lammps(work, 1, a.steps, n)
    l2, _ = lammps(work, 2, a.steps, n)
    print("# LAMMPS: " + ", then ".join(f"{v:.2f}" for v in neighs) +
          " pair neighbours per atom at the start, after the warm-up and at the end (half list,"
          " cutoff + skin = 1.5 spacings; the centre atoms, 2.4 % of the atoms, have none)")
    print("| side | 1 thread / rank | 2 threads / ranks | 2 over 1 |")
    print("|---|---|---|---|")
    print(f"| dysmal (node-steps/s) | {o1:.3g} | {o2:.3g} | {o2 / o1:.2f} |")
    print(f"| LAMMPS (atom-steps/s) | {l1:.3g} | {l2:.3g} | {l2 / l1:.2f} |")
    print(f"| ours / LAMMPS | {o1 / l1:.2f} | {o2 / l2:.2f} | |")
    shutil.rmtree(work)


if __name__ == "__main__":
    main()
