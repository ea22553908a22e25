// Shear study orchestration: load (or resume), relax the foam, sweep, report.
#include "studies/shear/ShearRun.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "engine/BuildInfo.h"
#include "engine/FoamRelaxation.h"
#include "engine/Lifecycle.h"
#include "engine/Output.h"
#include "engine/Simd.h"
#include "engine/StopSignal.h"
#include "studies/shear/ShearDriver.h"
#include "support/AppSupport.h"

#ifndef DYSMAL_EXAMPLES_DIR
#define DYSMAL_EXAMPLES_DIR "examples"
#endif

namespace dysmal {

const std::vector<std::string>& shear_required_observables() {
  static const std::vector<std::string> list{"wall_stress", "velocity_profile", "deformation",
                                             "layering", "health"};
  return list;
}

namespace {
void add_missing_observables(json& config) {
  if (!config.contains("observables")) config["observables"] = json::array();
  if (!config["observables"].is_array()) return;  // validation reports it
  for (const auto& type : shear_required_observables()) {
    bool listed = false;
    for (const auto& o : config["observables"])
      listed |= o.is_object() && o.value("type", "") == type;
    if (!listed) config["observables"].push_back({{"type", type}});
  }
}
}  // namespace

namespace {
// A test hook (tests/polite_stop.py): DYSMAL_TEST_SIGNAL_AT=<phase> raises SIGTERM in the process
// itself when the run reaches that phase ("load": the pipeline loaded and the foam generated;
// "relax": the relaxation's first steps; "relaxed": the relaxed state written), so that the stop
// in each phase is tested without racing a signal against a phase of milliseconds.
void test_signal_at(const char* phase) {
  const char* at = std::getenv("DYSMAL_TEST_SIGNAL_AT");
  if (at && std::strcmp(at, phase) == 0) std::raise(SIGTERM);
}

int stopped_before_sweep(const std::string& when, const std::string& kept) {
  spdlog::warn("stopped by {} {}: {}; exit status {}", signal_name(*stop_flag()), when, kept,
               kStoppedBySignal);
  return kStoppedBySignal;
}
}  // namespace

namespace {
// --check: the sweep's rates and holds, after the resolved pipeline.
void print_protocol(const ShearProtocol& protocol, double dt) {
  if (!protocol.holds.empty()) {
    double total = 0;
    for (double h : protocol.holds) total += h;
    std::printf(
        "# %zu rates from %g to %g 1/s, holds from %g to %g s (%g s in all), transient %g\n",
        protocol.rates.size(), protocol.rates.front(), protocol.rates.back(),
        protocol.holds.front(), protocol.holds.back(), total, protocol.transient);
  } else if (protocol.hold_strain > 0) {
    double total = 0;
    for (std::size_t i = 0; i < protocol.rates.size(); ++i) total += protocol.hold_for(i);
    std::printf(
        "# %zu rates from %g to %g 1/s, each for a wall strain of %g (%g to %g s, floor %g s, "
        "cap %g s; "
        "%g s in all), transient %g\n",
        protocol.rates.size(), protocol.rates.front(), protocol.rates.back(), protocol.hold_strain,
        protocol.hold_for(0), protocol.hold_for(protocol.rates.size() - 1), protocol.hold_min,
        protocol.hold_max, total, protocol.transient);
  } else
    std::printf("# %zu rates from %g to %g 1/s, %g s each (%lld steps), transient %g\n",
                protocol.rates.size(), protocol.rates.front(), protocol.rates.back(), protocol.hold,
                std::llround(protocol.hold / dt), protocol.transient);
}

// --resume: the checkpoint restores the state and the modules, the files are trimmed back to it,
// and the sweep goes on. Returns the step it resumed at.
long long resume_sweep(Simulation& sim, ShearDriver& driver, const ShearProtocol& protocol,
                       const ShearOptions& o) {
  if (!std::filesystem::exists(driver.checkpoint_path()))
    throw ConfigError(
        "--resume",
        fmt::format("{} has no checkpoint: the run stopped before its first one (during "
                    "the foam's relaxation or its first {:g} s); start it again with "
                    "--overwrite",
                    o.resume, protocol.checkpoint_every));
  const json c =
      read_run_checkpoint(sim, driver.checkpoint_path(), "shear", "--resume", o.allow_other_build);
  const long long first_step = sim.state.step;
  const auto index = c.at("driver").at("rate_index").get<std::size_t>();
  // A run killed after its last checkpoint but before its final files is finished here (the
  // sweep loop has nothing left to do; finish() writes them); one with them is done.
  if (index >= protocol.rates.size() && std::filesystem::exists(o.resume + "/final_state.json"))
    throw ConfigError("--resume",
                      fmt::format("{} finished its {} rates: there is nothing to resume", o.resume,
                                  protocol.rates.size()));
  // The rows of the holds finished before the checkpoint stay; those of the unfinished go.
  const std::vector<double> completed(
      protocol.rates.begin(), protocol.rates.begin() + std::min(index, protocol.rates.size()));
  trim_outputs_for_resume(
      o.resume, sim.state.step,
      [&](double rate) {
        for (double r : completed)
          if (std::abs(r - rate) <= 1e-9 * r) return true;
        return false;
      },
      sim.observables);
  CsvWriter::set_append_existing(true);
  if (index >= protocol.rates.size())
    spdlog::info(
        "resuming {} at step {} (t = {:.6g} s): every rate is done; writing the final files",
        o.resume, sim.state.step, sim.state.time);
  else
    spdlog::info("resuming {} at step {} (t = {:.6g} s), rate {}/{}", o.resume, sim.state.step,
                 sim.state.time, index + 1, protocol.rates.size());
  perturb_run(sim, o.perturb_seed, o.perturb_size);  // --perturb (none for seed 0)
  sim.start(true);
  sim.stop_flag = stop_flag();  // from here a SIGTERM or SIGINT ends the run with a checkpoint
  driver.resume(restore_modules(sim, c, driver.checkpoint_path()));
  return first_step;
}

// A new sweep: the foam's relaxation (unless the scene is a relaxed state), then the sweep from
// its first rate. Returns the exit code where it stops before the sweep (a signal, or
// --relax-only done); first_step is the step the sweep starts at.
std::optional<int> start_sweep(Simulation& sim, ShearDriver& driver, const FoamRelaxation& relax,
                               const json& raw, const ShearOptions& o, long long& first_step) {
  if (o.relax_only && !relax.enabled)
    throw ConfigError("foam_relaxation.enabled",
                      "--relax-only asks for the foam's relaxation, which this pipeline "
                      "does not run (a scene from a state file is not relaxed by default)");
  // A scene of listed bubbles may give them velocities (scene.bubbles[i].velocity): the sweep
  // starts from them as given, unless a relaxation (which ends at rest) runs first.
  if (raw["scene"].contains("bubbles")) {
    std::size_t moving = 0;
    for (std::size_t b = 0; b < sim.state.bubble_count(); ++b) {
      const int f = sim.state.bubbles.first[b];
      moving += sim.state.nodes.vx[f] != 0 || sim.state.nodes.vy[f] != 0;
    }
    if (moving > 0)
      spdlog::info("scene.bubbles: {} of {} bubbles are given a velocity; {}", moving,
                   sim.state.bubble_count(),
                   relax.enabled
                       ? "the relaxation runs first and ends at rest, so they are not used"
                       : "the sweep starts from them as given");
  }
  test_signal_at("load");
  sim.stop_flag = stop_flag();
  if (sim.stop_requested())
    return stopped_before_sweep("while loading the pipeline and placing the foam",
                                "nothing saved; start it again");
  if (relax.enabled) {
    try {
      test_signal_at("relax");
      relax_foam(sim, relax);
    } catch (const RelaxationStopped& e) {
      return stopped_before_sweep(
          fmt::format("during the foam's relaxation (step {})", e.step),
          "nothing saved (the relaxation has no checkpoint); start it again");
    }
    write_state_file(sim.state, sim.output_dir + "/relaxed_state.json");
    test_signal_at("relaxed");
    if (o.relax_only) {  // its work is done, even when a signal came after it: exit 0
      if (sim.stop_requested())
        spdlog::warn("{} after the relaxation had finished: the relaxed state is complete",
                     signal_name(*stop_flag()));
      spdlog::info("relaxed state: {}/relaxed_state.json", sim.output_dir);
      return kOk;
    }
    if (sim.stop_requested())
      return stopped_before_sweep(
          "after the foam's relaxation, before the sweep",
          fmt::format("{}/relaxed_state.json is kept (a sweep can start from it with "
                      "scene.state); start the run again for the whole of it",
                      sim.output_dir));
  }
  perturb_run(sim, o.perturb_seed, o.perturb_size);  // --perturb (none for seed 0)
  // A scene from a state file starts at that state's step: count this run's steps only.
  first_step = sim.state.step;
  driver.run();
  return std::nullopt;
}

}  // namespace

int run_shear_study(const ShearOptions& o) {
  const bool resuming = !o.resume.empty();
  // From the start a SIGTERM or SIGINT stops the run politely (exit 75): during loading and the
  // foam's generation and relaxation nothing is saved but the relaxed state once it is written;
  // in the sweep, a checkpoint at the step reached.
  if (!o.check) install_stop_handlers();
  std::string config_path = resuming ? o.resume + "/pipeline.json" : o.config;
  if (config_path.empty()) {
    config_path = std::string(DYSMAL_EXAMPLES_DIR) + "/shear_small.json";
    spdlog::info("no --config given: running the small default study {}", config_path);
  }
  if (resuming && !o.sets.empty()) throw ConfigError("", "--set cannot change a run being resumed");
  if (resuming && !o.config.empty())
    throw ConfigError(
        "--config",
        fmt::format("--resume continues {} with its own pipeline.json; drop --config {}", o.resume,
                    o.config));
  std::vector<std::string> sets = o.sets;
  if (!o.out.empty() && !resuming) sets.push_back("output.dir=" + json(o.out).dump());
  if (resuming) sets.push_back("output.dir=" + json(o.resume).dump());
  if (o.threads > 0) sets.push_back("threads=" + std::to_string(o.threads));
  json raw = load_config(config_path, sets);
  add_missing_observables(raw);
  json resolved;
  Params root(raw, "", &resolved);
  PipelineOptions options;
  options.config_dir = directory_of(config_path), options.read_run = false;
  options.driver_files = {"summary.csv", "relaxed_state.json", "bubble_sizes.csv"};
  LoadedPipeline lp = load_pipeline(root, options);
  const ShearProtocol protocol = read_protocol(root.object("protocol"));
  const FoamRelaxation relax =
      read_relaxation(root.object("foam_relaxation"), raw["scene"].contains("foam"));
  Simulation& sim = *lp.sim;
  if (resuming) {
    finish_loading_for_resume(root, resolved, lp, o.resume);
  } else {
    finish_loading(root, resolved, lp, o.check, o.overwrite);
    if (o.check) {
      print_protocol(protocol, sim.dt());
      return kOk;
    }
  }
  ShearDriver driver(sim, protocol);
  driver.stop_at_step(o.stop_at_step);
  driver.keep_previous_checkpoint(o.keep_previous_checkpoint);
  spdlog::info("engine: dysmal {} (sources {}, kernels: {})", engine_commit(), engine_sources(),
               simd::active_name());
  spdlog::info("{} bubbles, {} nodes, dt {:g} s, {} threads; output in {}",
               sim.state.bubble_count(), sim.state.node_count(), sim.dt(), sim.pool.size(),
               sim.output_dir);
  spdlog::info("stability: {}", sim.stability_hint());
  const auto t0 = std::chrono::steady_clock::now();
  long long first_step = 0;
  if (resuming) {
    first_step = resume_sweep(sim, driver, protocol, o);
  } else if (const auto stopped = start_sweep(sim, driver, relax, raw, o, first_step)) {
    return *stopped;
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (driver.stop_signal()) {
    spdlog::warn(
        "stopped by {} at step {} (t = {:.6g} s) after writing its checkpoint; continue "
        "with --resume {} (exit status {})",
        signal_name(driver.stop_signal()), sim.state.step, sim.state.time, sim.output_dir,
        kStoppedBySignal);
    return kStoppedBySignal;
  }
  if (driver.stopped_early()) {
    spdlog::info("stopped at step {} as asked; continue with --resume {}", sim.state.step,
                 sim.output_dir);
    return kOk;
  }
  sim.finish();
  spdlog::info("{}", sim.performance_line(sim.state.step - first_step, wall));
  spdlog::info("summary: {}/summary.csv", sim.output_dir);
  return kOk;
}

}  // namespace dysmal
