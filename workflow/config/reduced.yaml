# The reduced six-run study run on the project's 2-core machine (docs/study.md): all six runs at
# full size (240 bubbles, the seed's box and phi), with
#  - 7 rates (3 per decade) from 116 to 1.16 1/s instead of 21 (10 per decade);
#  - each rate held for a wall strain of 2, at least 0.2 s and at most 1 s, instead of 2 s;
#  - the `fast` preset (films ten times softer, k_e = 1e4 Pa, and dt = 2 us) instead of the
#    seed's k_e = 1e5 Pa and dt = 1 us, for runs I, III and IV (preset_for below).
# What each costs is measured in docs/study.md ("What the reduction costs").
name: reduced
results: workflow/results/reduced
runs: [I, II, III, IV, V, VI]
run_configs: examples/runs
preset: fast
# Runs II, V and VI at the seed's settings (k_e = 1e5 Pa, dt = 1 us) instead: with `fast` each
# stopped in its first (116 1/s) hold, a film squeezed through (docs/study.md, "What the
# reduction costs"); runs I, III and IV ran through at `fast`.
preset_for: {II: seed, V: seed, VI: seed}
# Runs V and VI start at the second rate, 53.8 1/s: at 116 1/s both stopped with a film squeezed
# through at the seed's settings too (V at t = 0.117 s, VI at 0.145 s; docs/study.md). Their
# other six rates are the study's (116 x 10^(-k/3), k = 1..6).
protocol_for:
  V: {rates: [53.84243046990824, 24.991442404369852, 11.600000000000001, 5.384243046990824, 2.4991442404369844, 1.16]}
  VI: {rates: [53.84243046990824, 24.991442404369852, 11.600000000000001, 5.384243046990824, 2.4991442404369844, 1.16]}
threads: 1            # two runs side by side on 2 cores (measured faster than one run on two threads)
protocol:
  rates: {from: 116, to: 1.16, per_decade: 3}
  hold_strain: 2
  hold_min: 0.2
  hold_max: 1.0
  transient: 0.25
  checkpoint_every: 0.05
observables:
  wall_stress: {every: 250}
  velocity_profile: {every: 1000}
  deformation: {every: 1000}
  layering: {every: 1000, series_every: 5000}
  health: {every: 1000}
  snapshots: {every: 100000}
# Per-job resources for a cluster (Snakemake's SLURM support reads them); minutes of wall time
# for one sweep, from the speed measured here (docs/study.md) with a factor of 2 to spare.
resources:
  sweep: {mem_mb: 2000, runtime: 90}
  relax: {mem_mb: 2000, runtime: 10}
