# "Gradual" at every rate (issue 36, docs/polydisperse.md, "At which polydispersity"): the scan's
# three lognormal foams (polydispersity 0.07, 0.10, 0.13, seed 1) continued from their final
# states (the end of their 11.6 1/s hold, workflow/results/polydisperse_scan) at the polydisperse
# study's two lower rates, 5.38 and 2.50 1/s, each for a wall strain of 20 (3.7 and 8.0 s), at the
# scan's settings. The scan measured the layers only at 11.6 1/s; with these its foams have all
# three of the study's rates. 11.7 s of simulated time per foam at dt 1 us: about 1 h of one quiet
# core each, in pieces across sessions (checkpoints every 0.1 s).
#   nice -n 19 snakemake --cores 2 --config study=workflow/config/polydisperse_scan_low.yaml shear=build-r5/shear
# Runs on build-r5 (0ddfff2, sources 51b16f9872996a5f), the build of issue 36's other runs; every
# piece keeps it. Pieces (each 1 thread, nice 19, one foam at a time, lognormal_007 first):
# 2026-12-25 05:07-05:27, lognormal_007 t = 1.9 -> 5.85 s (its 5.38 1/s hold done; paused by
# pause_runs.py in its 2.50 1/s hold); 06:15-07:02, -> 13.44 s: lognormal_007 finished (raw series
# at 4307166). lognormal_010: 07:02-08:03, finished (raw series at 605d0e3). lognormal_013:
# 08:03-08:51, t = 1.72 -> 10.86 s (its 5.38 1/s hold done; paused by pause_runs.py in its 2.50
# 1/s hold); 08:52-09:06, -> 13.44 s: finished (raw series at ed1951d). The study is finished.
name: polydisperse_scan_low
results: workflow/results/polydisperse_scan_low
runs: [lognormal_007, lognormal_010, lognormal_013]
run_configs: examples/polydisperse
run_file: "{run}.json"
run_file_for: {lognormal_007: lognormal_020, lognormal_010: lognormal_020, lognormal_013: lognormal_020}
foam_for: {lognormal_007: {polydispersity: 0.07}, lognormal_010: {polydispersity: 0.10},
           lognormal_013: {polydispersity: 0.13}}
start_state: "workflow/results/polydisperse_scan/run_{run}/final_state.json.gz"
figures: none
threads: 1
output: {compress: true, precision: 9}
protocol:
  rates: [5.384243046990824, 2.4991442404369844]
  hold_strain: 20
  transient: 0.25
  checkpoint_every: 0.1
resources:
  sweep: {mem_mb: 2000, runtime: 120}
  relax: {mem_mb: 500, runtime: 5}
