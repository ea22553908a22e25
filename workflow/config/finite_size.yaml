# Finite size (issue 36, item 5; docs/study.md, "What is still owed"): every result so far is one
# box, the paper's (240 bubbles, a gap of about 8.6 bubble diameters). Here run V's materials
# (2 mu0, sigma0) in a box of twice the gap and twice the period, 94 mm x 34.5 mm with 960
# bubbles (the same packing fraction and sizes, so the same bubble radius), swept down from 116
# to 29.1 1/s as the region-D study's trajectories (2-s holds, the seed's settings), so that the
# transition's tau<d>/sigma can be set against run V's three trajectories in the paper's box
# (0.630 +- 0.011 at the located point, 0.595 +- 0.014 at the last hold in D). Does it move with
# the gap, and by more than their spread?
# 14 s of simulated time on 38,400 nodes: about 5 h of one quiet core (28.4 ns per node-step at
# 960 bubbles on one thread, docs/performance.md, plus 12 % in region D), in pieces across
# sessions:
#   nice -n 19 snakemake --cores 1 --config study=workflow/config/finite_size.yaml shear=build-r5/shear
# Runs on build-r5 (0ddfff2, sources 51b16f9872996a5f), the build of issue 36's other runs in
# progress; every piece keeps it (the round's final engine gives its bits at one thread and is no
# faster there: docs/performance.md, "The round's end"). Pieces (1 thread, nice 19): 2026-12-25
# 12:19-12:27 (relaxed in 58 s; to t = 0.23 s, 580 steps/s beside another run; paused by
# pause_runs.py), 13:09-15:41 (-> t = 4.96 s: its 116 and 92.1 1/s holds done, in its 73.2 1/s
# hold; 430-620 steps/s beside another run, 520 on average; paused by pause_runs.py). Left: 9.04 s,
# about 4.8 h at 520 steps/s, 2.7 h on a quiet core. Resume with a run target:
#   nice -n 19 snakemake --cores 1 --nolock --rerun-incomplete --config study=workflow/config/finite_size.yaml \
#     shear=build-r5/shear -- workflow/results/finite_size/run_V_wide/summary.csv
# Checkpoints every 0.1 s (about 2.9 MB packed); commit them packed between sessions
# (workflow/scripts/pack_checkpoints.py), and finish the run under the results policy.
name: finite_size
results: workflow/results/finite_size
runs: [V_wide]
run_configs: examples/runs
run_file_for: {V_wide: V}
box: {length_x: 0.094, height_y: 0.0345}
foam: {count: 960}
snapshot_run: V_wide
layering_run: V_wide
# Its tables are region_d.py's (--trajectory V=workflow/results/finite_size:V_wide beside run V's
# three): the six-run figures do not apply.
figures: none
preset: seed
threads: 1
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
  sweep: {mem_mb: 4000, runtime: 360}
  relax: {mem_mb: 4000, runtime: 30}
