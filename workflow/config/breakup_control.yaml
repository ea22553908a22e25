# The control of the break-up study (issue 23, docs/breakup.md, "The answer"): runs II and V at
# the break-up study's protocol (116 -> 11.6 1/s at 10 per decade, 0.5-s holds) with a foam of the
# sizes the low criterion's broken foam ends with, which never breaks (no breakup module):
# examples/breakup_control/ (712 bubbles, bidisperse, radius ratio 1.42, 35 % large, 23 nodes at
# the mean radius). If this foam layers below a transition as the unbroken seed foams do, the
# break-up study's missing transition comes from the breaking; if it does not, from the sizes.
# About 1.5 h per run on one thread (the broken foam's speed, 700-1000 steps/s). Started
# 2026-12-24 18:40 (run II) on build-r5: a worktree of 0ddfff2 built by scripts/build.sh, sources
# 51b16f9872996a5f, the same bits as build-r4 (32da433) by scripts/same-bits.sh at 1 and 2
# threads. Every run keeps that build (shear=build-r5/shear); its checkpoints name it, and
# shear --resume refuses another build's sources (docs/shear.md, "The build"):
#   nice -n 19 snakemake --cores 1 --nolock --config study=workflow/config/breakup_control.yaml \
#     shear=build-r5/shear -- workflow/results/breakup_control/run_V/summary.csv
# Both runs finished on 2026-12-24 (II at 21:05, V at 22:45) and are under the results policy;
# the tables: scripts/breakup_compare.py --breakup workflow/results/breakup_control workflow/results/breakup_low.
name: breakup_control
results: workflow/results/breakup_control
runs: [II, V]
run_configs: examples/breakup_control
preset: seed
threads: 1            # two runs side by side on 2 cores
# The series compressed (.csv.gz) at 9 digits (docs/pipeline.md "output"; docs/study.md "What is
# kept": a finished study keeps none of them in git, only their digests in its manifest).
output: {compress: true, precision: 9}
protocol:
  rates: [116.0, 92.14207522801665, 73.19105195970242, 58.13771910076358, 46.18043178420567, 36.682420857953204, 29.13788260551113, 23.145042853639005, 18.384761032548916, 14.60353477681234, 11.6]
  holds: [0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5]
  transient: 0.25
  checkpoint_every: 0.1   # (no break-up, so no fold retries: the top-decade study's interval)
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
