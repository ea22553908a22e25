find_package(doctest REQUIRED)
include(doctest)

file(GLOB TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cc)
add_executable(dysmal_tests main.cc ReferenceKernel.cc ${TEST_SOURCES})
target_link_libraries(dysmal_tests PRIVATE dysmal_app_support dysmal_core doctest::doctest)
set_target_properties(dysmal_tests PROPERTIES ENABLE_EXPORTS ON)
target_compile_definitions(dysmal_tests PRIVATE
  DYSMAL_PLUGIN_PATH="$<TARGET_FILE:harmonic_anchor>"
  DYSMAL_ZERO_MOMENTUM_PATH="$<TARGET_FILE:zero_momentum>"
  DYSMAL_CENTRE_OF_MASS_PATH="$<TARGET_FILE:centre_of_mass>"
  DYSMAL_HEUN_PATH="$<TARGET_FILE:heun>"
  DYSMAL_RUN_PATH="$<TARGET_FILE:dysmal-run>"
  DYSMAL_SHEAR_PATH="$<TARGET_FILE:shear>"
  DYSMAL_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(dysmal_tests harmonic_anchor zero_momentum centre_of_mass heun dysmal-run shear)
# Each test case becomes one ctest entry filtered by name: keep commas, semicolons and glob
# characters out of TEST_CASE names, or the filter matches nothing and the entry passes empty.
doctest_discover_tests(dysmal_tests)

# Crash safety (issue 12): a real shear run killed with SIGKILL at random moments and resumed
# must leave every file byte-identical to an uninterrupted run's. Debian's interpreter by path
# (the python3 first on PATH may be another one); the script needs only the standard library.
find_program(DYSMAL_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
# A test run by Debian's interpreter: python_check("name" script.py [ARGS...]) runs this folder's
# script; an argument WORK stands for the test's own work folder (the script's name without
# .py, under the build's tests/).
function(python_check name script)
  get_filename_component(stem ${script} NAME_WE)
  set(args)
  foreach(a IN LISTS ARGN)
    if(a STREQUAL "WORK")
      list(APPEND args ${CMAKE_CURRENT_BINARY_DIR}/${stem})
    else()
      list(APPEND args ${a})
    endif()
  endforeach()
  add_test(NAME "${name}" COMMAND ${DYSMAL_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/${script} ${args})
endfunction()
if(DYSMAL_PYTHON3)
  foreach(threads 1 2)
    python_check("kill -9 and resume leave the files of an uninterrupted run at ${threads} threads"
                 kill_resume.py $<TARGET_FILE:shear> ${CMAKE_CURRENT_BINARY_DIR}/kill_resume_${threads} --threads ${threads})
  endforeach()
  # The polite stop (issue 21): SIGTERM, as SLURM sends at a time limit, makes the sweep write a
  # checkpoint at the step it reached and exit 75; resuming still gives the same bytes.
  python_check("SIGTERM writes a checkpoint at the step reached, exits 75, and resume gives the same files"
               kill_resume.py $<TARGET_FILE:shear> ${CMAKE_CURRENT_BINARY_DIR}/kill_resume_term --threads 1 --signal TERM)
  # dysmal-run's checkpoints: split, SIGKILL and SIGTERM runs resume to the straight run's bytes.
  foreach(threads 1 2)
    python_check("dysmal-run: stop, kill -9 and SIGTERM, then --resume, give the straight run's files at ${threads} threads"
                 run_resume.py $<TARGET_FILE:dysmal-run> ${CMAKE_CURRENT_BINARY_DIR}/run_resume_${threads} --threads ${threads})
  endforeach()
  # The same with the bubbles renumbered by a renumber post-step between the splits.
  python_check("dysmal-run: with renumber, stop, kill -9 and SIGTERM, then --resume, give the straight run's files at 2 threads"
               run_resume.py $<TARGET_FILE:dysmal-run> ${CMAKE_CURRENT_BINARY_DIR}/run_resume_renumber --threads 2 --renumber)
  # A resumed run shows the progress line a fresh one does (on a pseudo-terminal; fails on a build
  # before 676ddc8).
  python_check("shear and dysmal-run: a resumed run shows its progress on a terminal as a fresh one"
               progress_resume.py $<TARGET_FILE:shear> $<TARGET_FILE:dysmal-run> WORK)
  # A checkpoint of format 1 (before the keyed modules) resumes bit for bit.
  python_check("a format-1 checkpoint resumes and gives the straight run's files"
               checkpoint_format1.py $<TARGET_FILE:shear> WORK)
  # The include graph against docs/architecture.md's layers (and the check against a tree it
  # breaks on purpose).
  add_test(NAME "layers: every include points down the layer table of docs/architecture.md"
           COMMAND ${DYSMAL_PYTHON3} ${CMAKE_SOURCE_DIR}/scripts/check_layers.py ${CMAKE_SOURCE_DIR})
  add_test(NAME "layers: the check refuses each kind of break"
           COMMAND ${DYSMAL_PYTHON3} ${CMAKE_SOURCE_DIR}/scripts/check_layers.py --self-test)
  # The style sheet's bound on a function (docs/architecture.md), outside tests and bench.
  add_test(NAME "function lengths: no function over 80 lines in the engine, modules and programs"
           COMMAND ${DYSMAL_PYTHON3} ${CMAKE_SOURCE_DIR}/scripts/function_lengths.py)
  add_test(NAME "function lengths: the counter finds each shape of function and a long one"
           COMMAND ${DYSMAL_PYTHON3} ${CMAKE_SOURCE_DIR}/scripts/function_lengths.py --self-test)
  # The bad-input corpus (tests/bad_inputs/cases, written by make_corpus.py): each malformed
  # pipeline, override, state file or checkpoint exits with its code and names its place.
  python_check("bad-input corpus: every case refused with its exit code and the place named"
               bad_inputs/run_corpus.py $<TARGET_FILE:dysmal-run> $<TARGET_FILE:shear> ${CMAKE_CURRENT_BINARY_DIR}/bad_inputs)
  # Outputs read back by VTK's XML reader and by pandas; skipped (77) where python3-vtk9 or
  # python3-pandas is missing: scripts/ci-checks.sh readback installs them and runs it.
  python_check("readback: snapshots by VTK and CSV files by pandas"
               readback.py $<TARGET_FILE:shear> WORK)
  set_tests_properties("readback: snapshots by VTK and CSV files by pandas" PROPERTIES SKIP_RETURN_CODE 77)
  # The swirl picture (issue 22): scripts/plot_nonaffine.py's own reading of snapshots gives the
  # engine's non-affine speed (swirl.csv) at the same steps.
  python_check("swirl picture: plot_nonaffine.py reads the engine's non-affine speed from snapshots"
               nonaffine_picture.py $<TARGET_FILE:shear> WORK)
  # The swirl film (issue 22): scripts/swirl_frames.py's non-affine trajectories on a constructed
  # shear across the periodic boundary, and its continuation of the tiny sweep's final state.
  python_check("swirl film: swirl_frames.py takes out a pure shear and films a continued state"
               swirl_frames_check.py $<TARGET_FILE:shear> WORK)
  # The break-up study's comparison (issue 23): the runs without break-up averaged over the
  # break-up holds' windows, checked on made-up folders with answers known by hand.
  python_check("break-up comparison: breakup_compare.py averages the runs without break-up over the same windows"
               breakup_compare_check.py WORK)
  # The power budget's residual over the committed holds: scripts/budget_residuals.py's fit and
  # ranks on a made-up results folder whose residuals are a known power of redistribution's share.
  python_check("budget residuals: budget_residuals.py fits the residual against redistribution's share as by hand"
               budget_residuals_check.py WORK)
  # The remesher at rest: scripts/remesher_at_rest.py's case pipelines (from the committed
  # studies' pipelines and states) pass shear --check, and its windows' means on made-up series;
  # scripts/remesher_resolution.py's small foams' pipelines and node counts.
  python_check("remesher at rest: remesher_at_rest.py's and remesher_resolution.py's cases pass shear --check as they say, windows and node counts as by hand"
               remesher_at_rest_check.py $<TARGET_FILE:shear> WORK)
  # The polydisperse study's comparison (issue 22): polydispersity and layering contrast by hand.
  python_check("polydisperse comparison: polydisperse_figures.py computes polydispersity and layering contrast"
               polydisperse_figures_check.py WORK)
  # The study's transition locators and the curves' spread (issue 20): flow_curve.py on made-up
  # summaries with a known kink, a known rise of the nematic order and a known spread.
  python_check("study figures: flow_curve.py locates a known transition and a known spread"
               flow_curve_check.py)
  # Regions A and B: the Herschel-Bulkley fit, its intervals and the S step on a made-up summary.
  python_check("study analysis: slow_flow.py fits a known Herschel-Bulkley curve and finds a known S step"
               slow_flow_check.py WORK)
  # Region D's causes: region_d_causes.py on a made-up study with known differences and a stop.
  python_check("study analysis: region_d_causes.py gives a made-up causes study's differences and its stop"
               region_d_causes_check.py WORK)
  # Region D's dimensionless account: d_groups.py on made-up runs with known times and spreads.
  python_check("study analysis: d_groups.py gives made-up runs' times, groups at D's end and onset predictions"
               d_groups_check.py WORK)
  # The film-mass sweep's flow curves: film_mass.py on made-up runs with known ends of D.
  python_check("study analysis: film_mass.py locates made-up runs' ends of D per mass and the foams' difference"
               film_mass_check.py WORK)
  # Region D's hysteresis loop: hysteresis.py on a made-up run up and down with known edges.
  python_check("study analysis: hysteresis.py locates a made-up loop's edges on the way up and down"
               hysteresis_check.py WORK)
  # Where the guard stopped a run: fold_picture.py on made-up stopped runs (a fold, a film, none).
  python_check("study analysis: fold_picture.py draws a stopped run's last state and reads the guard's numbers"
               fold_picture_check.py WORK)
  # What the study's scripts take from the series, read back once they are gone (None included).
  python_check("study workflow: derived() reads back a number, a list and None once the series are gone"
               derived_check.py WORK)
  # Every hold's steadiness in a study's summary: a ramp and a constant with known halves.
  python_check("study summary: summarize.py gives each hold's halves test and drift as by hand"
               summarize_check.py WORK)
  # What a study's sweeps cost (issue 20): compute.py on a made-up sweep.log of a killed, a
  # stopped and a finished piece, with known wall and simulated times.
  python_check("study workflow: compute.py sums a study's pieces, wall time and simulated time"
               compute_check.py)
  # The sweep's retry of a rare fold in a break-up run (issue 23): sweep.sh with a stand-in for
  # shear that blows up as told; seeds, kept states, the retry limit, signals passed on.
  python_check("study workflow: sweep.sh retries a break-up run's fold with a fresh perturbation"
               sweep_retry.py WORK)
  # The end of a session: pause_runs.py kills the snakemakes above a study's runs, stops the runs
  # with SIGTERM (each writes its checkpoint) and packs the checkpoints; other studies go on.
  python_check("study workflow: pause_runs.py stops a study's runs at a checkpoint, its snakemake first, and packs them"
               pause_runs_check.py $<TARGET_FILE:shear> WORK)
  # The study workflow's pipeline maker: presets, per-run settings, sweeps from relaxed states.
  python_check("study workflow: make_pipeline.py puts a study's preset and protocol into a run's pipeline"
               workflow_pipelines.py $<TARGET_FILE:shear> WORK)
  # The polite stop in every phase (loading, relaxation, after it) and one run per folder (two
  # runs started together, a SIGKILL leaving no stale lock).
  python_check("SIGTERM in every phase of a run gives exit 75 and one run per folder is enforced by a lock"
               polite_stop.py $<TARGET_FILE:shear> WORK)
  # The soak: one run interrupted 20 times by SIGTERM, SIGKILL, SIGKILL inside a checkpoint write
  # and a full disk (a tmpfs of its own; root only), resumed each time; then byte-identical.
  python_check("soak: 20 interruptions of four kinds and the files of an uninterrupted run"
               soak.py $<TARGET_FILE:shear> WORK)
  # Memory over a long run: the tiny sweep over 12 rates, its resident size after the first hold
  # bounded at 1 MB of growth (measured 308 kB: about 14 kB per hold, none per step).
  python_check("memory: a 12-rate sweep's resident size grows by at most 1 MB after its first hold"
               memory_growth.py $<TARGET_FILE:shear> WORK)
  # A scene of listed bubbles with velocities: the shear driver starts from them and says so.
  python_check("shear driver: a bubbles scene's initial velocities are used and logged"
               initial_velocity.py $<TARGET_FILE:shear> WORK)
  # The Python package (docs/python.md): pytest on python/tests with the module this build made.
  if(TARGET _dysmal)
    set(PYTEST_NAME "python: Laplace's law, views, the budget, checkpoints, the shear run as the program's (pytest)")
    add_test(NAME "${PYTEST_NAME}"
             COMMAND ${DYSMAL_PYTHON3} -m pytest -q -p no:cacheprovider ${CMAKE_SOURCE_DIR}/python/tests
             WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    # DYSMAL_SHEAR: the program the Python shear run is compared with, byte for byte
    set_tests_properties("${PYTEST_NAME}" PROPERTIES ENVIRONMENT
                         "PYTHONPATH=${DYSMAL_PYTHON_DIR};PYTHONDONTWRITEBYTECODE=1;DYSMAL_SHEAR=$<TARGET_FILE:shear>")
    # The worked example (examples/python/): relax, shear, read back, step from Python, draw.
    add_test(NAME "python: the worked example examples/python/shear_a_foam.py runs"
             COMMAND sh -c "rm -rf '${CMAKE_CURRENT_BINARY_DIR}/python_example' && '${DYSMAL_PYTHON3}' '${CMAKE_SOURCE_DIR}/examples/python/shear_a_foam.py' '${CMAKE_CURRENT_BINARY_DIR}/python_example' && test -s '${CMAKE_CURRENT_BINARY_DIR}/python_example/foam.png'")
    set_tests_properties("python: the worked example examples/python/shear_a_foam.py runs" PROPERTIES
                         ENVIRONMENT "PYTHONPATH=${DYSMAL_PYTHON_DIR};PYTHONDONTWRITEBYTECODE=1")
  endif()
  # The results policy (docs/study.md, "What is kept"): finish_runs.py's manifest and removal and
  # reproduce_run.py's reruns on a tiny study, plain and compressed; then the policy's check, first
  # on planted breaches (each must fail), then on the repository's own results and size.
  python_check("results policy: finish_runs.py removes the raw series and reproduce_run.py remakes them bit for bit"
               finish_reproduce.py $<TARGET_FILE:shear> WORK)
  python_check("results policy: no raw series or checkpoint in a finished study and a tracked tree under its limits (95 MB, and 30 MB for runs in progress)"
               results_policy.py ${CMAKE_SOURCE_DIR})
  # The equivalence protocol's verdicts (scripts/equivalence.py) on made-up runs with known answers.
  python_check("equivalence protocol: a shift within the bounds passes - one past them, or a lost transition, fails"
               equivalence_check.py WORK)
  # The study workflow through a single-node SLURM (issue 10): skipped (77) where slurm-wlm,
  # munge or snakemake is missing; scripts/ci-checks.sh slurm installs them and runs it.
  add_test(NAME "study workflow: tiny study through a single-node SLURM, a sweep killed and resumed"
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm_study.sh ${CMAKE_BINARY_DIR})
  set_tests_properties("study workflow: tiny study through a single-node SLURM, a sweep killed and resumed"
                       PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600 RUN_SERIAL TRUE)
  # A study started from other runs' states (the Snakefile's start_state): skipped (77) without
  # snakemake; scripts/ci-checks.sh slurm runs it where it is installed.
  python_check("study workflow: a study goes on from other runs' states without a relaxation, and joins the first"
               start_state_study.py $<TARGET_FILE:shear> WORK)
  set_tests_properties("study workflow: a study goes on from other runs' states without a relaxation, and joins the first"
                       PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 RUN_SERIAL TRUE)
else()
  message(WARNING "/usr/bin/python3 not found: the kill -9 resume test and the bad-input corpus are not registered")
endif()
