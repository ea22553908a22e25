# Break-up with the top-decade study's 2-s holds (issue 36, item 2): the low criterion's study
# (workflow/config/breakup_low.yaml: criterion 0.4, min_radius 0.5 mm, 116 -> 11.6 1/s at 10 per
# decade) for one run, run II, with every hold 2 s long instead of 0.5 s. The break-up study
# held 0.5 s per rate (0.375 s averaged) to afford the broken foam's 1.7 times the nodes; this
# says whether the shorter holds changed its answer (no transition located, no layers, S
# falling steadily to 0.64-0.74 at 11.6 1/s: docs/breakup.md, "The answer"). One trajectory.
# Its first 0.5 s of each hold is the break-up study's protocol only at 116 1/s (the later
# holds start from a foam sheared longer), so the comparison is hold against hold, and the
# 116 1/s hold's first 0.5 s against breakup_low's run II.
# 22 s of simulated time: about 6-8 h of one thread at the broken foam's 700-1000 steps/s,
# in pieces across sessions (checkpoints every 20 ms, as the break-up study's):
#   nice -n 19 snakemake --cores 1 --config study=workflow/config/breakup_long.yaml shear=build-r5/shear \
#     -- workflow/results/breakup_long/run_II/summary.csv
# Runs on build-r5 (0ddfff2, sources 51b16f9872996a5f); every piece keeps it. A first start at
# 21:39 on 2026-12-24 wrote plain CSV (breakup_low's output settings): 3 MB by t = 1.56 s, some 40
# MB by the end, past the results policy's 30 MB for runs in progress; it was stopped and
# discarded, and the series are now compressed (output below). Pieces (each on build-r5, 1 thread,
# nice 19): 2026-12-24 23:20 -> 2026-12-25 01:56, t = 0 -> 8.22 s (stopped by SIGTERM at a
# checkpoint, workflow/scripts/pause_runs.py); 2026-12-25 02:40-05:07, -> 22 s: finished, and
# brought under the results policy (raw series at 33c9bdc; docs/breakup.md, "The holds").
name: breakup_long
results: workflow/results/breakup_long
runs: [II]
run_configs: examples/runs
preset: seed
threads: 1
# The series compressed at 9 digits (docs/pipeline.md "output"), as breakup_control's.
output: {compress: true, precision: 9}
protocol:
  rates: [116.0, 92.14207522801665, 73.19105195970242, 58.13771910076358, 46.18043178420567, 36.682420857953204, 29.13788260551113, 23.145042853639005, 18.384761032548916, 14.60353477681234, 11.6]
  holds: [2, 2, 2, 2, 2, 2, 2, 2, 2, 2, 2]
  transient: 0.25
  # every 20 ms (some 5 MB, every 10-20 s of wall time): a fold sends the sweep back to its last
  # checkpoint with a perturbation (workflow/scripts/sweep.sh; docs/breakup.md, "Retrying a fold"),
  # and the folds of the pilots came 4-60 ms after the hold started
  checkpoint_every: 0.02
post_step_add:
  - {type: breakup, criterion: capillary, critical_capillary: 0.4, check_every: 100, cooldown: 0.01, min_radius: 5.0e-4}
observables:
  wall_stress: {every: 250}
  velocity_profile: {every: 1000}
  deformation: {every: 1000}
  layering: {every: 1000, series_every: 10000}
  health: {every: 1000}
  snapshots: {every: 0, at_hold_ends: [116.0, 11.6]}
resources:
  sweep: {mem_mb: 2000, runtime: 360}
  relax: {mem_mb: 2000, runtime: 10}
