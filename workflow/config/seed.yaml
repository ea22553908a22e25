# The published protocol (spec section 5, the seed's study): the six runs of 240 bubbles, 21 wall
# shear rates from 116 down to 1.16 1/s (10 per decade), each held 2 s, the first quarter a
# transient, at the seed's settings (preset `seed`: semi-implicit Euler, dt = 1 us; the runs'
# own k_e = 1e5 Pa). About 2.4e12 node-steps in all. Meant for a cluster (docs/study.md, "On a
# cluster"): one job per run, 2 threads each; measured here at about 16 min of wall time per 2-s
# hold on 2 threads, i.e. about 5.6 h per run (docs/study.md).
name: seed
results: workflow/results/seed
runs: [I, II, III, IV, V, VI]
run_configs: examples/runs
preset: seed
threads: 2
# The series compressed (.csv.gz) at 9 digits (docs/pipeline.md "output"; docs/study.md "What is
# kept": a finished study keeps none of them in git, only their digests in its manifest).
output: {compress: true, precision: 9}
protocol:
  rates: {from: 116, to: 1.16, per_decade: 10}
  hold: 2.0
  transient: 0.25
  checkpoint_every: 0.1
observables:
  layering: {every: 1000, series_every: 10000}
  snapshots: {every: 100000}
resources:
  # runtime in minutes: twice the measured 5.6 h; a job the scheduler stops at its limit is
  # retried and resumes from its checkpoint (the rule's retries), so a shorter limit also works.
  sweep: {mem_mb: 4000, runtime: 720}
  relax: {mem_mb: 2000, runtime: 20}
