# Region D's hysteresis (docs/study.md, "What sets the transition"): run IV from its state at the
# end of the top decade's 11.6 1/s hold (t = 22 s, rebuilt exactly: the lower decade's start/),
# swept UP at 10 rates per decade with 2-s holds to 116 1/s, then down again to 11.6 1/s, at the
# seed's settings (the top decade's). The top decade measured where region D ends on the way
# down (run IV: between 116 and 92.1 1/s); this finds where it begins on the way up and whether
# the way down from a foam that entered D here ends it where the top decade did: the loop's width
# in rate and in tau<d>/sigma. One trajectory. 20 holds, 40 s of simulated time, about 4 h of
# one quiet core at the seed's speed, in pieces across sessions (checkpoints every 0.1 s):
#   nice -n 19 snakemake --cores 1 --config study=workflow/config/hysteresis.yaml
# Started 2026-12-24 06:10 on 32da433's engine (build-r4/, the same bits as the top decade's by
# scripts/same-bits.sh and reproduce_run.py). Between sessions its checkpoint is committed
# packed (workflow/scripts/pack_checkpoints.py, then git add; sweep.sh unpacks it): docs/study.md,
# "What is kept".
# Finished 2026-12-24 at 11:58 (4.8 core-hours in three pieces, all on build-r4/) and under the
# results policy; its loop: workflow/scripts/hysteresis.py, docs/study.md "The hysteresis loop".
name: hysteresis
results: workflow/results/hysteresis
runs: [IV]
snapshot_run: IV
layering_run: IV
run_configs: examples/runs
start_state: "workflow/results/lower_decade/start/state_{run}.json.gz"
preset: seed
threads: 1
figures: none
output: {compress: true, precision: 9}
protocol:
  rates: [14.60353477681234, 18.384761032548916, 23.145042853639005, 29.13788260551113, 36.682420857953204, 46.18043178420567, 58.13771910076358, 73.19105195970242, 92.14207522801665, 116.0,
          92.14207522801665, 73.19105195970242, 58.13771910076358, 46.18043178420567, 36.682420857953204, 29.13788260551113, 23.145042853639005, 18.384761032548916, 14.60353477681234, 11.6]
  holds: [2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0]
  transient: 0.25
  checkpoint_every: 0.1
observables:
  wall_stress: {every: 250}
  velocity_profile: {every: 1000}
  deformation: {every: 1000}
  layering: {every: 1000, series_every: 10000}
  health: {every: 1000}
  wall_slip: {every: 1000}
  snapshots: {every: 0, at_hold_ends: [116.0]}
resources:
  sweep: {mem_mb: 2000, runtime: 360}
  relax: {mem_mb: 500, runtime: 5}
