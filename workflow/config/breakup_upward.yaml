# Break-up from below (docs/breakup.md): run V from its state at the end of the top decade's
# 11.6 1/s hold (t = 22 s, rebuilt exactly: the lower decade's start/), swept UP to 116 1/s at
# 10 rates per decade with the break-up study's criterion 0.6 and its 0.5-s holds
# (workflow/config/breakup_high.yaml, whose module this adds). Swept down from 116 1/s the foam
# broke at once and never reached the unbroken transition's stress (tau<d>/sigma 0.54 at most,
# against 0.59-0.61 last in D); from below, the ordered foam's stress rises through the
# transition's while the rate rises, so this says whether the foam breaks before, at or after
# the stress where the unbroken foam leaves region D. One trajectory. 10 holds, 5 s of
# simulated time, about 1.5 h of one core (more as the bubbles multiply):
#   nice -n 19 snakemake --cores 1 --config study=workflow/config/breakup_upward.yaml
# Ran 2026-12-24 20:35-21:35 on build-r5 (0ddfff2, sources 51b16f9872996a5f): finished, under the
# results policy (docs/breakup.md, "The answer", item 3).
name: breakup_upward
results: workflow/results/breakup_upward
runs: [V]
snapshot_run: V
layering_run: V
run_configs: examples/runs
start_state: "workflow/results/lower_decade/start/state_{run}.json.gz"
preset: seed
threads: 1
figures: none
output: {compress: true, precision: 9}
protocol:
  rates: [14.60353477681234, 18.384761032548916, 23.145042853639005, 29.13788260551113, 36.682420857953204, 46.18043178420567, 58.13771910076358, 73.19105195970242, 92.14207522801665, 116.0]
  holds: [0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5]
  transient: 0.25
  checkpoint_every: 0.02
post_step_add:
  - {type: breakup, criterion: capillary, critical_capillary: 0.6, check_every: 100, cooldown: 0.01, min_radius: 5.0e-4}
observables:
  wall_stress: {every: 250}
  velocity_profile: {every: 1000}
  deformation: {every: 1000}
  layering: {every: 1000, series_every: 10000}
  health: {every: 1000}
  snapshots: {every: 0, at_hold_ends: [46.18043178420567, 116.0]}
resources:
  sweep: {mem_mb: 2000, runtime: 360}
  relax: {mem_mb: 500, runtime: 5}
