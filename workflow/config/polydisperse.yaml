# The polydisperse study (issue 22, docs/polydisperse.md): 240 bubbles in the seed's box with run
# II's parameters (examples/polydisperse/): the seed's nearly uniform foam (polydispersity 0.05
# nominal, +-5 % uniform), lognormal foams of polydispersity 0.2 and 0.35, and a bidisperse foam
# (radius ratio 1.4, equal areas); each with foam seeds 1 and 2 (the "_s2" runs: the same
# pipeline, foam_for sets the seed). The rates of regions B and C (11.6, 5.38, 2.50 1/s), each
# held for a wall strain of 20 (1.72, 3.71 and 8.0 s; the first quarter a transient): 13.4 s of
# simulated time per foam, about 1.5-2 h on one quiet thread, 12-16 core-hours in all.
# Each sweep checkpoints every 0.1 s and resumes (workflow/scripts/sweep.sh), so the study runs
# in pieces across sessions, the results folder committed between them:
#   nice -n 19 snakemake --cores 2 --config study=workflow/config/polydisperse.yaml
# It ends at study_summary.csv (figures: none); the comparison's figures are
# scripts/polydisperse_figures.py's (docs/polydisperse.md).
name: polydisperse
results: workflow/results/polydisperse
runs: [uniform_005, lognormal_020, lognormal_035, bidisperse_14,
       uniform_005_s2, lognormal_020_s2, lognormal_035_s2, bidisperse_14_s2]
run_configs: examples/polydisperse
run_file: "{run}.json"
run_file_for: {uniform_005_s2: uniform_005, lognormal_020_s2: lognormal_020,
               lognormal_035_s2: lognormal_035, bidisperse_14_s2: bidisperse_14}
foam_for: {uniform_005_s2: {seed: 2}, lognormal_020_s2: {seed: 2},
           lognormal_035_s2: {seed: 2}, bidisperse_14_s2: {seed: 2}}
figures: none
threads: 1            # two runs side by side on 2 cores (docs/performance.md: the faster way)
# The relaxation at half the sweep's time step: at 1e-6 s the lognormal and bidisperse foams do not
# settle (a pair of nodes facing each other across a film keeps oscillating at 0.2 m/s); at
# 5e-7 s lognormal 0.35 settles in about 0.1 s (docs/polydisperse.md, "Relaxing a polydisperse
# foam"). The sweeps keep 1e-6 s.
relax_dt: 5.0e-7
protocol:
  rates: [11.6, 5.384243046990824, 2.4991442404369844]
  hold_strain: 20
  transient: 0.25
  checkpoint_every: 0.1
resources:
  sweep: {mem_mb: 2000, runtime: 360}
  relax: {mem_mb: 2000, runtime: 10}
