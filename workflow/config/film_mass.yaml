# The film-mass hypothesis as a sweep (docs/study.md, "What sets the transition"): trial holds
# at 116 1/s found the ordered flow lasting with the films' mass halved and falling into region
# D at the model's mass and at twice it. Here run IV's top decade, 116 -> 29.1 1/s at 10 rates
# per decade with 2-s holds, at half, the model's and double the film mass
# (materials.mass_thickness 5e-6, 1e-5 and 2e-5 m), all at one time step, 0.7 us (the half
# mass's omega dt at 1 us would be 2, the explicit limit), for two trajectories: run IV's foam
# (seed 2) and run III's (seed 1, the same materials). Does the sweep-down transition move with
# the mass, and does region D exist at half of it? The relaxation is each run's own (dt 1 us, the
# model's mass: the top decade's relaxed foams), so the three masses start from one foam.
# 14 s of simulated time per run, 2e7 steps, about 2 h of one quiet core each (12 core-hours for
# the six), in pieces across sessions:
#   nice -n 19 snakemake --cores 2 --config study=workflow/config/film_mass.yaml
# Started 2026-12-24 06:10 (IV_half first) on 32da433's engine (build-r4/). Every run keeps
# that engine (shear=build-r4/shear, a worktree of 32da433 built by scripts/build.sh). Between
# sessions the checkpoints are committed packed (workflow/scripts/pack_checkpoints.py, then
# git add; sweep.sh unpacks them): docs/study.md, "What is kept".
# IV_half finished 2026-12-24 09:27, IV_model 11:57, III_half 14:48, IV_double 17:30, III_model
# 18:38 and III_double 20:34: the study is finished, all on build-r4. Each finished run was brought under the
# results policy on its own once its derived records are written (summarize.py --runs RUN ...,
# region_d.py --trajectory X=workflow/results/film_mass:RUN), then
# workflow/scripts/finish_runs.py --results workflow/results/film_mass --runs run_RUN
# --raw-last-in COMMIT (the commit holding its final series). Snapshots are no longer ignored
# (git add of the results folder takes them). When the last run ends, the workflow's finish rule
# stops with an error until that run's final series are committed: then finish_runs.py
# --raw-last-in COMMIT as for the others.
# A second job beside the first: snakemake --cores 1 --nolock ... -- RESULTS/run_RUN/summary.csv
# (a target the first instance is not running; both pick from one DAG, so at most two, by hand).
name: film_mass
results: workflow/results/film_mass
runs: [IV_half, IV_model, IV_double, III_half, III_model, III_double]
run_configs: examples/runs
run_file_for: {IV_half: IV, IV_model: IV, IV_double: IV, III_half: III, III_model: III, III_double: III}
# Its tables are region_d.py's (--trajectory per mass): the six-run figures of the top decade do
# not apply (their Fig. 4 wants an 11.6 1/s snapshot that this protocol never reaches).
figures: none
threads: 1            # two runs side by side on 2 cores
sweep_set: {integrator.dt: 7.0e-7}
sweep_set_for:
  IV_half: {materials.mass_thickness: 5.0e-6}
  IV_model: {materials.mass_thickness: 1.0e-5}
  IV_double: {materials.mass_thickness: 2.0e-5}
  III_half: {materials.mass_thickness: 5.0e-6}
  III_model: {materials.mass_thickness: 1.0e-5}
  III_double: {materials.mass_thickness: 2.0e-5}
output: {compress: true, precision: 9}
protocol:
  rates: [116.0, 92.14207522801665, 73.19105195970242, 58.13771910076358, 46.18043178420567, 36.682420857953204, 29.13788260551113]
  holds: [2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0]
  transient: 0.25
  checkpoint_every: 0.1
observables:
  # every N steps at 0.7 us: the top decade's sampling in time (0.25 ms for the wall stress,
  # 1 ms for the rest, 10 ms for the layering series; to 0.03 %)
  wall_stress: {every: 357}
  velocity_profile: {every: 1429}
  deformation: {every: 1429}
  layering: {every: 1429, series_every: 14290}
  health: {every: 1429}
  wall_slip: {every: 1429}
  snapshots: {every: 0, at_hold_ends: [116.0]}
resources:
  sweep: {mem_mb: 2000, runtime: 360}
  relax: {mem_mb: 2000, runtime: 10}
