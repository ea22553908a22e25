// Loads a JSON pipeline into a ready Simulation: plugins, materials, scene, forces, integrator,
// observables, run length, output and guard. Everything is validated before any work starts.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "engine/JsonFile.h"
#include "engine/Params.h"
#include "engine/Simulation.h"

namespace dysmal {

struct PipelineOptions {
  PipelineOptions(std::string dir = "", bool run = true)  // NOLINT: {dir} and {dir, run} convert
      : config_dir(std::move(dir)), read_run(run) {}
  std::string config_dir;  // base for relative paths in the pipeline (plugins, scene.state)
  bool read_run = true;    // false: the app sets the run length itself (shear: "protocol")
  // The files the driver writes itself into the output folder (the shear study's summary.csv,
  // ...): no observable may write one of them, nor one of the engine's own (pipeline.json,
  // final_state.json, last_valid_state.json, the checkpoints, unsettled_state.json).
  std::vector<std::string> driver_files;
};

// The pipeline hash written into every output: FNV-1a of the resolved pipeline without
// "threads" and "output" (neither changes the physics), so a resumed run can check it.
std::string pipeline_hash(const json& resolved);

struct LoadedPipeline {
  std::unique_ptr<Simulation> sim;
  long long steps = 0;  // run length in steps
  long long checkpoint_every = 0;  // steps between checkpoints (output.checkpoint_every), 0: none
  bool overwrite = false;
};

// Reads every section of root except those an app handles itself; the caller reads its own
// sections, then calls root.finish() and sets the pipeline hash.
LoadedPipeline load_pipeline(Params& root, const PipelineOptions& options);

// Applies "a.b.c=value" to j (value parsed as JSON, else taken as a string).
void apply_override(json& j, const std::string& assignment);

// dlopen()s each shared library; their static registrars add modules. Fails naming path.
void load_plugins(const std::vector<std::string>& files, const std::string& config_dir,
                  const std::string& path);

}  // namespace dysmal
