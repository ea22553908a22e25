# Region D's end at a finer rate step (docs/study.md, "What sets region D"): run V's foam (seed 1,
# the top decade's trajectory: its relaxation made anew, the same bits) swept down from 116 1/s
# at the top decade's 10 rates per decade to 73.2 1/s, then at 20 per decade over the factor of
# 2 that holds its transition (58.1 -> 46.2 1/s in the top decade), 73.2 -> 36.7 1/s, then 29.1
# 1/s: 2-s holds, the seed's settings. Its first three holds are the top decade's run V's to
# the digit if the build keeps the study's bits (a check on the build), and the later ones put
# the transition's tau<d>/sigma to half a rate step (a factor 1.12).
# 20 s of simulated time, about 1.9 h of one quiet core, in pieces across sessions:
#   nice -n 19 snakemake --cores 2 --config study=workflow/config/region_d_fine.yaml
# Checkpoints every 0.1 s; commit the results folder, checkpoints included, between sessions,
# and bring the finished run under the results policy (workflow/scripts/finish_runs.py).
# Started 2026-12-24 12:33 on 32da433's engine (build-r4/, the top decade's bits by
# reproduce_run.py); every piece keeps that engine:
#   nice -n 19 snakemake --cores 1 --nolock --config study=workflow/config/region_d_fine.yaml shear=build-r4/shear
name: region_d_fine
results: workflow/results/region_d_fine
runs: [V_fine]
run_configs: examples/runs
run_file_for: {V_fine: V}
snapshot_run: V_fine
layering_run: V_fine
figures: none
preset: seed
threads: 1
output: {compress: true, precision: 9}
protocol:
  rates: [116.0, 92.14207522801665, 73.19105195970242, 65.23159372208049, 58.13771910076358, 51.815296689511726, 46.18043178420567, 41.15835315109476, 36.682420857953204, 29.13788260551113]
  holds: [2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0]
  transient: 0.25
  checkpoint_every: 0.1
observables:
  wall_stress: {every: 250}
  velocity_profile: {every: 1000}
  deformation: {every: 1000}
  layering: {every: 1000, series_every: 10000}
  health: {every: 1000}
  wall_slip: {every: 1000}
  snapshots: {every: 0, at_hold_ends: [58.13771910076358, 46.18043178420567]}
resources:
  sweep: {mem_mb: 2000, runtime: 360}
  relax: {mem_mb: 2000, runtime: 10}
