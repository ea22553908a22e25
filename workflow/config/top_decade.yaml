# The seed's protocol over its top decade (issue 20, docs/study.md "The top decade"): all six
# runs of 240 bubbles at the seed's settings (preset `seed`: semi-implicit Euler, dt = 1 us; the
# runs' own k_e = 1e5 Pa; model version 2.1), every run from 116 1/s:
#  - 116 -> 11.6 1/s at 10 per decade (11 rates), each held 2 s as in the seed;
#  - below, the reduced study's rates (5.38, 2.50, 1.16 1/s) and holds (a wall strain of 2,
#    0.2 s at least, 1 s at most: 0.37145, 0.80027 and 1.0 s).
# About 24 s of simulated time per run, some 3 h per run on one quiet thread here
# (docs/study.md): far longer than one session, so each sweep checkpoints every 0.1 s and the
# results folder (checkpoints included) is committed between sessions; a sweep resumes from its
# checkpoint. Snapshots only at the end of the 116 and 11.6 1/s holds (Fig. 4).
name: top_decade
results: workflow/results/top_decade
runs: [I, II, III, IV, V, VI]
snapshot_run: V        # Fig. 4 from run V, the seed's choice (its 116 and 11.6 1/s hold ends)
run_configs: examples/runs
preset: seed
threads: 1            # two runs side by side on 2 cores
protocol:
  rates: [116.0, 92.14207522801665, 73.19105195970242, 58.13771910076358, 46.18043178420567, 36.682420857953204, 29.13788260551113, 23.145042853639005, 18.384761032548916, 14.60353477681234, 11.6, 5.384243046990824, 2.4991442404369844, 1.16]
  holds: [2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 0.37145, 0.80027, 1]
  transient: 0.25
  checkpoint_every: 0.1
observables:
  wall_stress: {every: 250}
  velocity_profile: {every: 1000}
  deformation: {every: 1000}
  layering: {every: 1000, series_every: 10000}
  health: {every: 1000}
  snapshots: {every: 0, at_hold_ends: [116.0, 11.6]}
resources:
  # minutes of wall time for one sweep job: 24 s simulated at the measured 2300 steps/s on one
  # thread (docs/performance.md: run V's pipeline) is about 3 h; twice that to spare. A job stopped
  # at its limit resumes from its checkpoint.
  sweep: {mem_mb: 2000, runtime: 360}
  relax: {mem_mb: 2000, runtime: 10}
