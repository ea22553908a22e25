# What in the model moves region D (docs/study.md, "What sets region D"): run V's foam (seed 1,
# the top decade's relaxed state, made anew: the same bits) under one changed model setting per
# run, the sweep only (sweep_set_for: the relaxation is run V's own), each set beside the top
# decade's run V, which ran the same protocol at the model's defaults (surface_tension's
# bounded_material law, floor 0.8, cap 3; redistribution at rate 1e5 1/s every step):
#   V_floor050, V_floor065  the bounded tension's floor 0.5 and 0.65 (0.8 is run V's own), and
#   V_cap2, V_cap10         its cap 2 and 10 (3 is run V's own): the 116 1/s hold, 2 s; how S,
#                           a/b - 1 and the stress in D move, and which settings hold 2 s;
#   V_redist_half, V_redist_quarter  the redistribution's rate halved and quartered: 116, 92.1
#                           and 73.2 1/s; the share of the walls' power that redistribution
#                           takes (summary.csv's power_post_step over power_in) and how much
#                           tau<d>/sigma, S and a/b - 1 move with it: is D made by the remesher?
#   V_stretch               version 2's tension (law stretch) with version 2.1's redistribution,
#                           the top decade's rates down to 29.1 1/s, as far as it gets;
#   V_v1                    the version-1 preset (seed_v1: Eq. 4 films, masses from current
#                           lengths, no redistribution), the same rates, as far as it gets;
#                           the preset is the run's, so its relaxation is version 1's too.
# A run the guard stops has its message and last good state in its folder (the sweep's log);
# that is a result here, not a failure to redo. At most 48 s of simulated time in all, about
# 4.5 h of one quiet core, in pieces across sessions:
#   nice -n 19 snakemake --cores 2 --config study=workflow/config/region_d_causes.yaml
name: region_d_causes
results: workflow/results/region_d_causes
# V_floor050 and V_cap10 ran on 2026-12-24 and the guard stopped each in its 116 1/s hold (at
# t = 0.141 s a film squeezed through; at t = 0.793 s an outline folded: docs/study.md, "What
# sets region D"): results, kept in their run folders (log and last valid state), and no longer
# in `runs`, so that the workflow does not run them again (each stop repeats to the bit).
# V_redist_half held its three holds (2026-12-24, 03:45-04:44) and is under the policy;
# V_redist_quarter was stopped by the guard at t = 1.051 s of its 116 1/s hold (an outline folded
# where a segment held 4.11 times its share of the surface material): a result, kept as
# V_floor050's is, and out of `runs`. V_stretch was stopped at t = 0.342 s of its first hold (a
# film squeezed through; its last valid state is not kept: run_V_stretch/last_valid_state.sha256
# says how to remake it) and is out of `runs` too, as is V_v1, stopped at t = 0.045 s (an outline
# across itself where its nodes had bunched; run_V_v1/last_valid_state.sha256). Every configured
# run has now run.
runs: [V_floor065, V_cap2, V_redist_half]
run_configs: examples/runs
run_file_for: {V_floor050: V, V_floor065: V, V_cap2: V, V_cap10: V, V_redist_half: V,
               V_redist_quarter: V, V_stretch: V, V_v1: V}
snapshot_run: V_floor050
layering_run: V_floor050
figures: none
preset: seed
preset_for: {V_v1: seed_v1}
threads: 1
sweep_set_for:
  V_floor050: {forces.surface_tension.floor: 0.5}
  V_floor065: {forces.surface_tension.floor: 0.65}
  V_cap2: {forces.surface_tension.cap: 2.0}
  V_cap10: {forces.surface_tension.cap: 10.0}
  V_redist_half: {post_step.redistribute.rate: 50000.0}
  V_redist_quarter: {post_step.redistribute.rate: 25000.0}
  V_stretch: {forces.surface_tension.law: stretch}
output: {compress: true, precision: 9}
protocol:
  rates: [116.0, 92.14207522801665, 73.19105195970242, 58.13771910076358, 46.18043178420567, 36.682420857953204, 29.13788260551113]
  holds: [2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0]
  transient: 0.25
  checkpoint_every: 0.1
protocol_for:
  V_floor050: {rates: [116.0], holds: [2.0]}
  V_floor065: {rates: [116.0], holds: [2.0]}
  V_cap2: {rates: [116.0], holds: [2.0]}
  V_cap10: {rates: [116.0], holds: [2.0]}
  V_redist_half: {rates: [116.0, 92.14207522801665, 73.19105195970242], holds: [2.0, 2.0, 2.0]}
  V_redist_quarter: {rates: [116.0, 92.14207522801665, 73.19105195970242], holds: [2.0, 2.0, 2.0]}
observables:
  wall_stress: {every: 250}
  velocity_profile: {every: 1000}
  deformation: {every: 1000}
  layering: {every: 1000, series_every: 10000}
  health: {every: 1000}
  wall_slip: {every: 1000}
  snapshots: {every: 0, at_hold_ends: [116.0]}
resources:
  sweep: {mem_mb: 2000, runtime: 360}
  relax: {mem_mb: 2000, runtime: 10}
