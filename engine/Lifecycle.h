// A run's life beyond its step loop, for every driver (the shear study, dysmal-run): the
// checkpoint (the state, every module's saved fields keyed by the module's place and type, and
// the driver's own object), resuming from it, and trimming a run's files back to it.
//
// Checkpoint format 2 (kCheckpointFormat) holds
//   {"format": 2, "pipeline_hash", "state", "driver",
//    "modules": {"forces": [{"type", "saved"}...], "integrator": {"type", "saved"},
//                "post_step": [...], "observables": [...]}}
// Format 1 (no "format" key; the shear driver's until 2026-12-23) had "observables" as a list
// of each observable's save() and nothing for the other modules; it is still read.
#pragma once

#include <functional>
#include <string>

#include "engine/Params.h"
#include "engine/Simulation.h"

namespace dysmal {

constexpr int kCheckpointFormat = 2;

// dir/checkpoint.dat
std::string checkpoint_path(const std::string& dir);

// The checkpoint of sim as it stands, with the driver's own object.
json checkpoint_payload(const Simulation& sim, const json& driver);

// Writes sim's checkpoint to path, atomically: every output file is flushed first, so that a
// run killed after the checkpoint finds every row up to it on disk; with keep_previous, the
// checkpoint it replaces is kept beside it as checkpoint.prev.dat. The driver's object names its
// program ("program": "shear", "dysmal-run", "python"), which resuming checks.
void write_run_checkpoint(const Simulation& sim, const json& driver, const std::string& path,
                          bool keep_previous = false);

// Resuming is two calls around Simulation::start(true), which opens the modules:
// read_run_checkpoint reads the checkpoint at path, checks its format, its program and its
// pipeline hash against sim's and restores the state; returns the payload. restore_modules then
// restores every module from it and returns the driver's object. Both throw ConfigError (at
// `option`, the command line's or API's name for the checkpoint) naming the file and what is
// wrong: damaged, of another program or pipeline, of a format this build does not know, or saved
// by other modules. A format-1 checkpoint's program is told by its driver's key ("driver":
// shear, "python": the Python package).
//
// A checkpoint names the build that wrote it ("engine": its commit and the digest of its
// sources, engine/BuildInfo.h). A build of other sources continues a run on other bits, so that
// the run's holds would mix two builds without a trace in its outputs: read_run_checkpoint
// refuses it, naming both builds, unless allow_other_build (the programs' --allow-other-build),
// and then warns. The same sources under another commit (a commit of docs or results) resume.
// A checkpoint written before builds were recorded resumes with a warning that it names none.
json read_run_checkpoint(Simulation& sim, const std::string& path, const std::string& program,
                         const std::string& option = "--resume", bool allow_other_build = false);
json restore_modules(Simulation& sim, const json& payload, const std::string& path,
                     const std::string& option = "--resume");

// Runs sim on to step end_step, writing its checkpoint to path every `every` steps (0: none; at
// steps that are multiples of it, so that a resumed run checkpoints where the straight one did),
// once more where it stops early: at stop_at_step (>= 0) or at a stop signal (sim.stop_flag), and
// at end_step.
// driver() gives the driver's object for each checkpoint.
enum class RunEnd { kFinished, kStopStep, kSignal };
struct CheckpointPolicy {
  std::string path;
  long long every = 0;
  long long stop_at_step = -1;
  bool keep_previous = false;
  // Whether reaching end_step writes one: a driver that runs a protocol in pieces (a shear hold's
  // transient, then its window) saves at its own boundaries instead.
  bool at_end = true;
  std::string label;  // the progress line's label (Simulation::run_steps)
};
RunEnd run_to_step(Simulation& sim, long long end_step, const CheckpointPolicy& policy,
                   const std::function<json()>& driver);

// A neighbouring trajectory (a driver's --perturb): moves every node by up to `size` (m) in a
// direction drawn from `seed` (>= 1; 0 moves nothing and records nothing), appends the step, time,
// seed, size and largest move made to OUTPUT_DIR/perturbations.csv, so that a results folder says
// which trajectory it followed, and warns on stderr. Returns the largest move (0 for seed 0).
double perturb_run(Simulation& sim, long long seed, double size);

// Prepares sim's output files in dir for continuing from a checkpoint at `step`: time-series
// rows past the step go; in each observable's window_files, the rows of windows whose label
// keep_window() refuses go (the windows not finished at the checkpoint).
void trim_outputs_for_resume(const std::string& dir, long long step,
                             const std::function<bool(double)>& keep_window,
                             const std::vector<std::unique_ptr<Observable>>& observables);

}  // namespace dysmal
