# Is the ordered branch below region D converged in the time step? (docs/study.md, "The
# film-mass sweeps": from 73.2 to 29.1 1/s, S at dt 0.7 us is 0.015-0.035 lower than at 1 us on
# run III's foam and 0.040-0.074 on run IV's, the stress 0.5-1.8 % and 1.9-3.4 % lower, more than
# the two foams differ at either step.) A third step, 0.5 us, at the model's film mass: if S and
# the stress at 0.5 us lie with 0.7 us, the 1-us branch is the unconverged one; if they move as
# far again, the branch depends on the step more than on the foam (a trajectory effect after
# D); if they lie with 1 us, 0.7 us is the odd one. The film_mass study's protocol otherwise
# (116 -> 29.1 1/s at 10 per decade, 2-s holds, its sampling in time), on run IV's foam first
# (the larger difference), then run III's. 14 s of simulated time per run, 2.8e7 steps: about
# 2.2 h of one quiet core each (3-4 h beside other jobs), in pieces across sessions:
#   nice -n 19 snakemake --cores 1 --config study=workflow/config/dt_step.yaml shear=build-r5/shear \
#     -- workflow/results/dt_step/run_IV_dt05/summary.csv
# Configured 2026-12-24. Pieces (build-r5, 0ddfff2, sources 51b16f9872996a5f; 1 thread, nice 19):
# 2026-12-25 14:56-15:41, IV_dt05 relaxed and swept to t = 3.61 s (its 116 1/s hold done, in its
# 92.1 1/s hold; 2300-3100 steps/s beside another run; paused by pause_runs.py). Resume with a run
# target, not the whole study (nice -n 19 snakemake --cores 1 --nolock --rerun-incomplete ... --
# workflow/results/dt_step/run_IV_dt05/summary.csv). Compare with film_mass IV_model / III_model (0.7 us) and the
# top decade's IV / III (1 us) by workflow/scripts/film_mass.py --results workflow/results/dt_step.
name: dt_step
results: workflow/results/dt_step
runs: [IV_dt05, III_dt05]
run_configs: examples/runs
run_file_for: {IV_dt05: IV, III_dt05: III}
figures: none
threads: 1
sweep_set: {integrator.dt: 5.0e-7, materials.mass_thickness: 1.0e-5}
output: {compress: true, precision: 9}
protocol:
  rates: [116.0, 92.14207522801665, 73.19105195970242, 58.13771910076358, 46.18043178420567, 36.682420857953204, 29.13788260551113]
  holds: [2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0]
  transient: 0.25
  checkpoint_every: 0.1
observables:
  # every N steps at 0.5 us: the top decade's sampling in time (0.25 ms for the wall stress,
  # 1 ms for the rest, 10 ms for the layering series)
  wall_stress: {every: 500}
  velocity_profile: {every: 2000}
  deformation: {every: 2000}
  layering: {every: 2000, series_every: 20000}
  health: {every: 2000}
  wall_slip: {every: 2000}
  snapshots: {every: 0, at_hold_ends: [116.0]}
resources:
  sweep: {mem_mb: 2000, runtime: 360}
  relax: {mem_mb: 500, runtime: 5}
