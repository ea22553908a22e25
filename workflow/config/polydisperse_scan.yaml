# The polydisperse study's scan (issue 22, docs/polydisperse.md, "At which polydispersity"): where
# between the seed's foam (polydispersity 0.029, layered) and the bidisperse 1.4 foam (0.167,
# unlayered at 11.6 1/s) the layers go. Lognormal foams of polydispersity 0.07, 0.10 and 0.13
# (examples/polydisperse/lognormal_020.json with scene.foam.polydispersity set), seed 1, at the
# study's top rate only: 11.6 1/s for a wall strain of 20 (1.72 s, the first quarter a
# transient), where the seed's foam already shows its layers (contrast 1.71). About 15 minutes
# per foam on one quiet thread, the relaxation included.
#   nice -n 19 snakemake --cores 2 --config study=workflow/config/polydisperse_scan.yaml
# Compared with the main study by scripts/polydisperse_figures.py --results
# workflow/results/polydisperse --results workflow/results/polydisperse_scan.
name: polydisperse_scan
results: workflow/results/polydisperse_scan
runs: [lognormal_007, lognormal_010, lognormal_013]
run_configs: examples/polydisperse
run_file: "{run}.json"
run_file_for: {lognormal_007: lognormal_020, lognormal_010: lognormal_020, lognormal_013: lognormal_020}
foam_for: {lognormal_007: {polydispersity: 0.07}, lognormal_010: {polydispersity: 0.10},
           lognormal_013: {polydispersity: 0.13}}
figures: none
threads: 1
relax_dt: 5.0e-7      # as the main study: the lognormal foams settle at 5e-7 s, not at 1e-6 s
protocol:
  rates: [11.6]
  hold_strain: 20
  transient: 0.25
  checkpoint_every: 0.1
resources:
  sweep: {mem_mb: 2000, runtime: 60}
  relax: {mem_mb: 2000, runtime: 10}
