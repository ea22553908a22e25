# A lognormal point between the scan's 0.13 and the bidisperse foam's 0.167 (issue 36, docs/
# polydisperse.md, "At which polydispersity"): lognormal polydispersity 0.16 (examples/
# polydisperse/lognormal_020.json with scene.foam.polydispersity set), seed 1, at the polydisperse
# study's three rates (11.6, 5.38 and 2.50 1/s), each for a wall strain of 20, at the scan's
# settings. Is the bidisperse foam's contrast at 0.167 that of a lognormal foam there? 13.4 s of
# simulated time: about 1.2 h of one quiet core with its relaxation, in pieces across sessions.
# Pieces (build-r5, 0ddfff2, sources 51b16f9872996a5f; 1 thread, nice 19): 2026-12-25 09:50-09:51
# (relaxed; to t = 0.14 s, stopped by SIGTERM to give its core to polydisperse_wide), 12:00-12:27,
# -> 5.77 s (its 11.6 and 5.38 1/s holds done; paused by pause_runs.py), 13:09-13:51 -> 13.44 s:
# finished (raw series at 191b481; study_summary.csv, manifest.json; docs/polydisperse.md,
# "`polydisperse_scan16`"). It was run with a run target, not the whole study:
#   nice -n 19 snakemake --cores 1 --nolock --rerun-incomplete --config study=workflow/config/polydisperse_scan16.yaml \
#     shear=build-r5/shear -- workflow/results/polydisperse_scan16/run_lognormal_016/summary.csv
name: polydisperse_scan16
results: workflow/results/polydisperse_scan16
runs: [lognormal_016]
run_configs: examples/polydisperse
run_file: "{run}.json"
run_file_for: {lognormal_016: lognormal_020}
foam_for: {lognormal_016: {polydispersity: 0.16}}
figures: none
threads: 1
relax_dt: 5.0e-7      # as the main study: the lognormal foams settle at 5e-7 s, not at 1e-6 s
output: {compress: true, precision: 9}
protocol:
  rates: [11.6, 5.384243046990824, 2.4991442404369844]
  hold_strain: 20
  transient: 0.25
  checkpoint_every: 0.1
resources:
  sweep: {mem_mb: 2000, runtime: 180}
  relax: {mem_mb: 2000, runtime: 10}
