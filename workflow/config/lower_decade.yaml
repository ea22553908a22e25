# The seed's protocol over its lower decade (docs/study.md, "The lower decade"): all six runs of
# 240 bubbles, each from its own state at the end of its 11.6 1/s hold in the top-decade study
# (t = 22 s), rebuilt exactly from the committed history by workflow/scripts/rebuild_state.py
# and kept gzipped in the results folder's start/ (start_state below). From there 10 per decade
# at the paper's 2-s holds, 9.21 -> 1.16 1/s (the top decade's rates over ten), so that with the
# top decade's 11 holds every run has the paper's 21 rates.
#
# The settings are the lower decade's preset (low_rates below; docs/performance.md, "Round 4"), which
# the equivalence protocol's paired low-rate test found within 0.3 % of the seed's stress on each
# trajectory at 3.67 and 1.16 1/s, not the seed's: the top decade ran at `seed`. About 2.4 times
# the seed's simulated time per wall hour at these rates: 20 s per run, 40-50 min of one core.
name: lower_decade
results: workflow/results/lower_decade
runs: [I, II, III, IV, V, VI]
snapshot_run: V
# The study's figures are the 21 rates' (this study joined to the top decade): figures.py --then,
# not the workflow's six-run rule, which draws one study alone (docs/study.md, "The lower decade").
figures: none
run_configs: examples/runs
start_state: "workflow/results/lower_decade/start/state_{run}.json.gz"
preset: low_rates       # k_e 1e4 Pa, dt 2 us, redistribution every 4 steps (support/Presets.cc)
threads: 1            # two runs side by side on 2 cores
# The series compressed (.csv.gz) at 9 digits, so that a run stopped between sessions commits
# little (docs/pipeline.md "output"; a finished run keeps none of them, docs/study.md "What is kept").
output: {compress: true, precision: 9}
protocol:
  rates: [9.214207522801665, 7.319105195970242, 5.813771910076358, 4.618043178420567, 3.6682420857953204, 2.913788260551113, 2.3145042853639004, 1.8384761032548915, 1.4603534776812341, 1.16]
  holds: [2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0]
  transient: 0.25
  checkpoint_every: 0.1
observables:
  # every N steps at the preset's dt of 2 us: the top decade's sampling in time (0.25 ms for the
  # wall stress, 1 ms for the rest, 10 ms for the layering series)
  wall_stress: {every: 125}
  velocity_profile: {every: 500}
  deformation: {every: 500}
  layering: {every: 500, series_every: 5000}
  health: {every: 500}
  wall_slip: {every: 500}
  snapshots: {every: 0, at_hold_ends: [5.813771910076358, 1.16]}
resources:
  sweep: {mem_mb: 2000, runtime: 360}
  relax: {mem_mb: 500, runtime: 5}
