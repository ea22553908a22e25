# Was the swirl length capped by the gap? (docs/polydisperse.md): the lognormal 0.35 foam (seed 1)
# in a box twice as wide in the gap (height 34.5 mm, 480 bubbles; the period unchanged), over
# the polydisperse study's protocol (11.6, 5.38 and 2.50 1/s, each for a wall strain of 20) at
# its settings. The study's foams have a correlation length of 0.72-1.38 <d> in a gap of about
# 9 <d>; if the gap capped it, it grows here. 13.4 s of simulated time on twice the nodes: about
# 4 h of one quiet core, in pieces across sessions.
# Ran 2026-12-25 09:51-12:19 on build-r5 (0ddfff2, sources 51b16f9872996a5f), 1 thread, nice 19,
# in one piece (stopped at 10:24:44 and resumed from its checkpoint 13 s later, to change its
# snakemake target): finished, raw series at 858d983 (docs/polydisperse.md, "`polydisperse_wide`").
#   nice -n 19 snakemake --cores 1 --config study=workflow/config/polydisperse_wide.yaml
name: polydisperse_wide
results: workflow/results/polydisperse_wide
runs: [lognormal_035]
run_configs: examples/polydisperse
run_file: "{run}.json"
foam: {count: 480}
box: {height_y: 0.0345}
figures: none
threads: 1
relax_dt: 5.0e-7       # as the polydisperse study (its relaxations settle at 5e-7 s, not at 1e-6)
output: {compress: true, precision: 9}
protocol:
  rates: [11.6, 5.384243046990824, 2.4991442404369844]
  hold_strain: 20
  transient: 0.25
  checkpoint_every: 0.1
resources:
  sweep: {mem_mb: 3000, runtime: 360}
  relax: {mem_mb: 2000, runtime: 20}
