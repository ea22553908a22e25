# Swirls where the paper saw them (docs/polydisperse.md, "The answer"): the polydisperse study's
# lognormal 0.35 foams (both seeds) continued from their final states (the end of their 2.5 1/s
# holds) down to 1.16 and 0.5 1/s, each for a wall strain of 20 (17.2 and 40 s), with the study's
# own settings and observables (the swirl correlation length among them). The polydisperse study
# stopped at 2.5 1/s, where the paper's swirls are a lower-rate phenomenon. 57 s of simulated time
# per foam at dt 1 us: about 6 h of one quiet core each (12 core-hours), in pieces across sessions
# (checkpoints every 0.1 s). A faster preset (low_rates) was put to the paired equivalence test on
# these two foams on 2026-12-24 (scripts/equivalence.py --protocol poly_low): it passes at 1.16
# 1/s and fails at 0.5 1/s on the seed-1 foam (S +7.7 %, a/b - 1 +2.1 %), where the jitter control
# (a step 1 ppm longer) moves the same foam by 0.2 %: the change is the setting's, so this study
# runs at the seed's settings (docs/performance.md, "The fourth run"). Runs on build-r5 (0ddfff2,
# sources 51b16f9872996a5f), lognormal_035 first; every run keeps it. (A first start at 21:01 on
# 2026-12-24 was stopped at t = 22.6 s and discarded for its sampling: see observables;
# restarted at 22:22.) Pieces (each on build-r5, 1 thread, nice 19): 2026-12-24 22:22-22:45, t = 13.4
# -> 17.9 s; 23:20-23:35, -> 19.8 s (its rows recovered from the process's open files after a git
# stash replaced them: docs/study.md, "Pausing a study"); 23:36 -> 2026-12-25 01:56, -> 39.0 s
# (the 1.16 1/s hold ended at 30.7 s); 02:40-05:06, -> 70.4 s: lognormal_035 finished (raw series
# at 5c3196a). lognormal_035_s2: 2026-12-25 05:07-05:27, t = 13.4 -> 16.8 s (of its 1.16 1/s hold; paused by
# pause_runs.py); 06:15-08:51, -> 45.7 s (the 1.16 1/s hold ended at 30.7 s; paused in the 0.5 1/s
# hold); 09:49-11:59, -> 70.4 s: lognormal_035_s2 finished (raw series at 735e574), and the study
# with it (study_summary.csv, manifest.json). Its plug holds' non-affine measures are the
# remesher's (docs/model.md, "The remesher at rest").
#   nice -n 19 snakemake --cores 1 --nolock --config study=workflow/config/polydisperse_low.yaml \
#     shear=build-r5/shear -- workflow/results/polydisperse_low/run_lognormal_035_s2/summary.csv
# Before a commit: workflow/scripts/pack_checkpoints.py workflow/results/polydisperse_low.
name: polydisperse_low
results: workflow/results/polydisperse_low
runs: [lognormal_035, lognormal_035_s2]
run_configs: examples/polydisperse
run_file: "{run}.json"
run_file_for: {lognormal_035_s2: lognormal_035}
foam_for: {lognormal_035_s2: {seed: 2}}
start_state: "workflow/results/polydisperse/run_{run}/final_state.json.gz"
figures: none
threads: 1
output: {compress: true, precision: 9}
observables:
  # Sampled more sparsely than the polydisperse study's (wall stress every 100 steps, health every
  # 1000): at 1.16 and 0.5 1/s a hold is 17-40 s, so every 1 ms and 5 ms still give 17,000-40,000
  # and 3,400-8,000 samples per hold, and a foam's series stay near 6 MB compressed instead of 25
  # (the first start, 2026-12-24 21:01-22:21, wrote 4 MB in its first 9.2 s and was discarded).
  wall_stress: {every: 1000}
  health: {every: 5000}
protocol:
  rates: [1.16, 0.5]
  hold_strain: 20
  transient: 0.25
  checkpoint_every: 0.1
resources:
  sweep: {mem_mb: 2000, runtime: 360}
  relax: {mem_mb: 500, runtime: 5}
