# Break-up over the top decade (issue 23, docs/breakup.md): runs II and V of the seed study at the
# top-decade study's settings (workflow/config/top_decade.yaml: preset seed, 116 -> 11.6 1/s at
# 10 per decade) with the breakup post-step module added to the sweep. A bubble
# splits when its capillary number of stress, tau_b R_b / sigma (tau_b its outline stress,
# R_b its nominal radius), passes 0.4. The two configs, 0.4 and 0.6, bracket the bubbles at
# the end of run V's 116 1/s hold without break-up (tau_b R / sigma: median 0.31, 99th
# percentile 0.62; tau_b: 4.4 and 8.7 Pa, the largest 9.1 Pa) and so the seed's wall stresses
# there (8.5-8.8 Pa, tau R / sigma = 0.61-0.63): the seed says the critical stress of its
# reference is "close to" the stresses it reached.
# min_radius 0.5 mm: no daughter below half the seed's radius (two generations), the size at which
# a daughter keeps 20 nodes at the foam's spacing, the count that folds in the dense foam
# (docs/performance.md); without it the 0.4 pilot cascaded to 0.17-mm, 12-node bubbles and
# stopped at 55 ms (docs/breakup.md, "Mass per length, and a resolution limit").
# Holds of 0.5 s, not the top-decade study's 2 s (issue 23 allows shorter holds with the reason):
# the foam that breaks grows to about 710 bubbles (1.7 times the nodes) in its first 0.1 s at
# 116 1/s, so 2-s holds would cost some 8 h per run on one thread; 0.5 s per rate is 5.5 s of
# simulated time per run, about 1.5 h. The comparison without break-up takes the same windows
# (each hold's first 0.5 s, less its first quarter) from the top-decade runs' time series.
name: breakup_low
results: workflow/results/breakup_low
runs: [II, V]
run_configs: examples/runs
preset: seed
threads: 1            # two runs side by side on 2 cores
protocol:
  rates: [116.0, 92.14207522801665, 73.19105195970242, 58.13771910076358, 46.18043178420567, 36.682420857953204, 29.13788260551113, 23.145042853639005, 18.384761032548916, 14.60353477681234, 11.6]
  holds: [0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5]
  transient: 0.25
  # every 20 ms (some 5 MB, every 10-20 s of wall time): a fold sends the sweep back to its last
  # checkpoint with a perturbation (workflow/scripts/sweep.sh; docs/breakup.md, "Retrying a fold"),
  # and the folds of the pilots came 4-60 ms after the hold started
  checkpoint_every: 0.02
post_step_add:
  - {type: breakup, criterion: capillary, critical_capillary: 0.4, check_every: 100, cooldown: 0.01, min_radius: 5.0e-4}
observables:
  wall_stress: {every: 250}
  velocity_profile: {every: 1000}
  deformation: {every: 1000}
  layering: {every: 1000, series_every: 10000}
  health: {every: 1000}
  snapshots: {every: 0, at_hold_ends: [116.0, 11.6]}
resources:
  sweep: {mem_mb: 2000, runtime: 360}
  relax: {mem_mb: 2000, runtime: 10}
