# The history effect (issue 35, docs/study.md "The lower decade"): the same foam reached by two
# protocols at 5.38 and 2.50 1/s. The top decade held these rates for a wall strain of 2 each
# (0.37 and 0.80 s) after its 11.6 1/s hold; this study holds them for a wall strain of 20
# (3.7 and 8.0 s) from the same state (the end of that 11.6 1/s hold, the lower decade's start/),
# at the lower decade's settings (preset low_rates). If the short holds were steady, the long
# holds' last windows give the same stress, S and foam rate.
name: history
results: workflow/results/history
runs: [IV]
snapshot_run: IV
run_configs: examples/runs
start_state: "workflow/results/lower_decade/start/state_{run}.json.gz"
preset: low_rates
threads: 1
figures: none
output: {compress: true, precision: 9}
protocol:
  rates: [5.384243046990824, 2.4991442404369844]
  hold_strain: 20
  transient: 0.25
  checkpoint_every: 0.1
observables:
  wall_stress: {every: 125}
  velocity_profile: {every: 500}
  deformation: {every: 500}
  layering: {every: 500, series_every: 5000}
  health: {every: 500}
  wall_slip: {every: 500}
  snapshots: {every: 0, at_hold_ends: [2.4991442404369844]}
resources:
  sweep: {mem_mb: 2000, runtime: 120}
  relax: {mem_mb: 500, runtime: 5}
