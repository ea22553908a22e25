# A tiny study for tests (tests/workflow_local.sh, tests/slurm_study.sh): two runs of 12 bubbles
# of 24 nodes (runs II and V: same surface tension, viscosities 1 and 2 mu0), two rates. It
# exercises every rule of the workflow in seconds; its numbers are not physics.
name: tiny
results: workflow/results/tiny
runs: [II, V]
run_configs: examples/runs
preset: fast
threads: 1
foam: {count: 12, nodes: 24, packing_fraction: 0.85, radius_spread: 0.05}
box: {length_x: 0.008, height_y: 0.006}
# The series compressed (.csv.gz) at 9 digits (docs/pipeline.md "output"; docs/study.md "What is
# kept": a finished study keeps none of them in git, only their digests in its manifest).
output: {compress: true, precision: 9}
protocol:
  rates: [40, 10]
  hold: 0.3
  transient: 0.25
  checkpoint_every: 0.01
observables:
  wall_stress: {every: 100}
  velocity_profile: {every: 1000}
  deformation: {every: 1000}
  layering: {every: 1000, series_every: 5000, bins: 12}
  health: {every: 1000}
  snapshots: {every: 25000}   # 0.05 s: divides the holds (Fig. 4)
layering_run: V
resources:
  sweep: {mem_mb: 500, runtime: 10}
  relax: {mem_mb: 500, runtime: 5}
