// dysmal-run: runs any JSON pipeline. Thin: parse options, load (or resume), run, report.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <boost/program_options.hpp>
#include <chrono>
#include <filesystem>
#include <iostream>

#include "engine/BuildInfo.h"
#include "engine/Lifecycle.h"
#include "engine/Output.h"
#include "engine/Params.h"
#include "engine/Registry.h"
#include "engine/Simd.h"
#include "engine/StopSignal.h"
#include "support/AppSupport.h"
#include "support/CommandLine.h"

namespace po = boost::program_options;
using namespace dysmal;

namespace {
void list_modules() {
  auto show = [](const auto& reg) {
    std::cout << reg.kind() << "s:\n";
    for (const auto& [name, entry] : reg.entries()) std::cout << "  " << name << "  " << entry.summary << "\n";
  };
  for_each_registry(show);
}

struct RunOptions {
  std::string config, out, resume;
  int threads = 0;
  std::vector<std::string> sets;
  long long stop_at_step = -1;
  bool check = false, overwrite = false, keep_previous = false, allow_other_build = false;
  PerturbOptions perturb;
};

// A resumed run: its checkpoint restores the state and the modules; the files are trimmed back to
// it. Returns the step the run ends at.
long long resume_run(Simulation& sim, const RunOptions& o) {
  const std::string path = checkpoint_path(o.resume);
  if (!std::filesystem::exists(path))
    throw ConfigError("--resume", fmt::format("{} has no checkpoint: the run stopped before its "
                                              "first one; start it again with --overwrite",
                                              o.resume));
  const json c = read_run_checkpoint(sim, path, "dysmal-run", "--resume", o.allow_other_build);
  const long long end_step = c.at("driver").at("end_step").get<long long>();
  if (sim.state.step >= end_step && std::filesystem::exists(o.resume + "/final_state.json"))
    throw ConfigError("--resume", fmt::format("{} finished at step {}: there is nothing to resume",
                                              o.resume, end_step));
  trim_outputs_for_resume(
      o.resume, sim.state.step, [](double) { return true; }, sim.observables);
  CsvWriter::set_append_existing(true);
  spdlog::info("resuming {} at step {} (t = {:.6g} s) of {}", o.resume, sim.state.step,
               sim.state.time, end_step);
  perturb_run(sim, o.perturb.seed, o.perturb.size);  // --perturb (none for seed 0)
  sim.start(true);
  sim.averaging = restore_modules(sim, c, path).at("averaging").get<bool>();
  return end_step;
}

int run(const RunOptions& o) {
  const bool resuming = !o.resume.empty();
  if (!o.check) install_stop_handlers();  // SIGTERM, SIGINT: a checkpoint, then exit 75
  if (resuming && !o.sets.empty())
    throw ConfigError("--set", "--set cannot change a run being resumed");
  if (resuming && !o.config.empty())
    throw ConfigError("--config", fmt::format("--resume continues {} with its own pipeline.json; "
                                              "drop --config {}",
                                              o.resume, o.config));
  if (!resuming && o.config.empty())
    throw ConfigError("--config", "--config FILE is required (or --resume DIR)");
  const std::string config = resuming ? o.resume + "/pipeline.json" : o.config;
  std::vector<std::string> sets = o.sets;
  const std::string out = resuming ? o.resume : o.out;
  if (!out.empty()) sets.push_back("output.dir=" + json(out).dump());
  if (o.threads > 0) sets.push_back("threads=" + std::to_string(o.threads));
  json raw = load_config(config, sets);
  json resolved;
  Params root(raw, "", &resolved);
  PipelineOptions options;
  options.config_dir = directory_of(config), options.driver_files = {"bubble_sizes.csv"};
  LoadedPipeline lp = load_pipeline(root, options);
  Simulation& sim = *lp.sim;
  if (resuming) {
    finish_loading_for_resume(root, resolved, lp, o.resume);
  } else {
    finish_loading(root, resolved, lp, o.check, o.overwrite);
    if (o.check) return int(kOk);
  }
  spdlog::info("engine: dysmal {} (sources {}, kernels: {})", engine_commit(), engine_sources(),
               simd::active_name());
  spdlog::info("{}: {} bubbles, {} nodes, {} steps of {:g} s; output in {}", config,
               sim.state.bubble_count(), sim.state.node_count(), lp.steps, sim.dt(),
               sim.output_dir);
  spdlog::info("stability: {}", sim.stability_hint());
  const auto t0 = std::chrono::steady_clock::now();
  long long end_step;
  if (resuming) {
    end_step = resume_run(sim, o);
  } else {
    end_step = sim.state.step + lp.steps;  // a scene from a state file starts at its step
    perturb_run(sim, o.perturb.seed, o.perturb.size);  // --perturb (none for seed 0)
    sim.start();
  }
  const long long first_step = sim.state.step;
  sim.stop_flag = stop_flag();
  sim.progress_remaining = [&sim, end_step] { return end_step - sim.state.step; };
  CheckpointPolicy policy;
  policy.path = sim.output_dir.empty() ? "" : checkpoint_path(sim.output_dir);
  policy.every = lp.checkpoint_every, policy.stop_at_step = o.stop_at_step;
  policy.keep_previous = o.keep_previous;
  const RunEnd end = run_to_step(sim, end_step, policy, [&sim, end_step] {
    return json{{"program", "dysmal-run"}, {"end_step", end_step}, {"averaging", sim.averaging}};
  });
  if (end == RunEnd::kSignal) {
    spdlog::warn(
        "stopped by {} at step {} (t = {:.6g} s) after writing its checkpoint; continue "
        "with --resume {} (exit status {})",
        signal_name(*stop_flag()), sim.state.step, sim.state.time, sim.output_dir,
        kStoppedBySignal);
    return int(kStoppedBySignal);
  }
  if (end == RunEnd::kStopStep) {
    spdlog::info("stopped at step {} as asked; continue with --resume {}", sim.state.step,
                 sim.output_dir);
    return int(kOk);
  }
  sim.finish();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  spdlog::info("{}", sim.performance_line(sim.state.step - first_step, wall));
  return int(kOk);
}
}  // namespace

int main(int argc, char** argv) {
  return guarded_main([&] {
    po::options_description opts("dysmal-run: run a DySMaL pipeline\nOptions");
    RunOptions o;
    opts.add_options()("help,h", "show this help")("config,c", po::value(&o.config),
                                                   "pipeline JSON file")(
        "check", "validate, print the resolved pipeline with defaults, and exit")(
        "out,o", po::value(&o.out), "output directory (overrides output.dir)")(
        "overwrite", "allow writing into an existing non-empty output directory")(
        "threads,t", po::value(&o.threads), "worker threads (overrides threads)")(
        "set", po::value(&o.sets)->composing(),
        "override a pipeline value: --set integrator.dt=5e-7")(
        "resume", po::value(&o.resume),
        "continue the run in this directory from its checkpoint (output.checkpoint_every)")(
        "stop-at-step", po::value(&o.stop_at_step), "write a checkpoint and stop at this step")(
        "keep-previous-checkpoint",
        "keep the checkpoint each new one replaces as checkpoint.prev.dat")(
        "allow-other-build",
        "with --resume: go on even when the checkpoint was written by a build of other sources")(
        "list-modules",
        "list the registered forces, integrators, post-step modules and observables");
    add_perturb_options(opts, o.perturb);
    po::variables_map vm;
    if (auto stop = parse_command_line(opts, argc, argv, vm)) return *stop;
    if (vm.count("list-modules")) {
      list_modules();
      return int(kOk);
    }
    if (vm.count("threads") && o.threads < 1)
      throw ConfigError("--threads",
                        fmt::format("expected a thread count >= 1, got {}", o.threads));
    if (vm.count("stop-at-step") && o.stop_at_step < 1)
      throw ConfigError("--stop-at-step",
                        fmt::format("expected a step >= 1, got {}", o.stop_at_step));
    check_perturb_options(vm, o.perturb);
    o.check = vm.count("check") > 0, o.overwrite = vm.count("overwrite") > 0;
    if (o.perturb.seed && o.check)
      throw ConfigError("--perturb", "moves the nodes of a run; it does nothing with --check");
    o.keep_previous = vm.count("keep-previous-checkpoint") > 0;
    o.allow_other_build = vm.count("allow-other-build") > 0;
    if (o.allow_other_build && o.resume.empty())
      throw ConfigError("--allow-other-build", "is for a run being resumed (--resume DIR)");
    return run(o);
  });
}
