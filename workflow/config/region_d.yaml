# Region D with error bars (docs/study.md, "What sets the transition"): more trajectories of runs
# IV and V over the transition out of region D, each a foam of another seed (a trajectory of its
# own from its relaxation on, not a perturbation of the committed one). Run IV's materials
# (2 mu0, 2 sigma0) already have two trajectories in the top decade (III: foam seed 1, IV: seed
# 2), run V's (2 mu0, sigma0) one (seed 1); with IV_s3 and V_s2, V_s3 each has three.
# The top decade's protocol from 116 1/s at 10 rates per decade with 2-s holds, down to 29.1 1/s:
# two rate steps and more below the latest transition of the committed runs (V's, at 46.2 1/s),
# at the seed's settings (the top decade's, whose equivalence protocol accepts no faster one in
# this decade: docs/performance.md, "Round 4"). 14 s of simulated time per run, about 1.3 h of
# one quiet core each (4 core-hours for the three), in pieces across sessions:
#   nice -n 19 snakemake --cores 2 --config study=workflow/config/region_d.yaml
# Each sweep checkpoints every 0.1 s and resumes (workflow/scripts/sweep.sh); commit the results
# folder, checkpoints included, between sessions, and bring each finished run under the results
# policy (workflow/scripts/finish_runs.py).
# Runs V_s2 and V_s3 finished on 2026-12-24 (00aa4d4's engine, build-rd/), IV_s3 the same day
# (03:41-05:47, the same engine); the study is finished and under the policy (its hold-end
# snapshots, which nothing here reads, are not kept: the manifest's note).
name: region_d
results: workflow/results/region_d
runs: [IV_s3, V_s2, V_s3]
run_configs: examples/runs
run_file_for: {IV_s3: IV, V_s2: V, V_s3: V}
foam_for: {IV_s3: {seed: 3}, V_s2: {seed: 2}, V_s3: {seed: 3}}
snapshot_run: V_s2
layering_run: V_s2
# Its tables and figure are workflow/scripts/region_d.py's (the trajectories with the top decade's
# III, IV and V), not the six-run Figs. 2-5, whose Fig. 4 wants snapshots this protocol does not
# take (the end of the last hold): the study ends at its summary and manifest.
figures: none
preset: seed
threads: 1            # two runs side by side on 2 cores
output: {compress: true, precision: 9}
protocol:
  rates: [116.0, 92.14207522801665, 73.19105195970242, 58.13771910076358, 46.18043178420567, 36.682420857953204, 29.13788260551113]
  holds: [2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0]
  transient: 0.25
  checkpoint_every: 0.1
observables:
  wall_stress: {every: 250}
  velocity_profile: {every: 1000}
  deformation: {every: 1000}
  layering: {every: 1000, series_every: 10000}
  health: {every: 1000}
  wall_slip: {every: 1000}
  snapshots: {every: 0, at_hold_ends: [116.0, 46.18043178420567]}
resources:
  sweep: {mem_mb: 2000, runtime: 360}
  relax: {mem_mb: 2000, runtime: 10}
