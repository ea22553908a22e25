// dysmal-run: runs any JSON pipeline. Thin: parse options, load, run, report.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <boost/program_options.hpp>
#include <chrono>
#include <iostream>

#include "engine/BuildInfo.h"
#include "engine/Params.h"
#include "engine/Registry.h"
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
}  // namespace

int main(int argc, char** argv) {
  return guarded_main([&] {
    po::options_description opts("dysmal-run: run a DySMaL pipeline\nOptions");
    std::string config, out;
    int threads = 0;
    std::vector<std::string> sets;
    opts.add_options()("help,h", "show this help")("config,c", po::value(&config),
                                                   "pipeline JSON file")(
        "check", "validate, print the resolved pipeline with defaults, and exit")(
        "out,o", po::value(&out), "output directory (overrides output.dir)")(
        "overwrite", "allow writing into an existing non-empty output directory")(
        "threads,t", po::value(&threads), "worker threads (overrides threads)")(
        "set", po::value(&sets)->composing(),
        "override a pipeline value: --set integrator.dt=5e-7")(
        "list-modules",
        "list the registered forces, integrators, post-step modules and observables");
    po::variables_map vm;
    if (auto stop = parse_command_line(opts, argc, argv, vm)) return *stop;
    if (vm.count("list-modules")) {
      list_modules();
      return int(kOk);
    }
    if (config.empty()) {
      std::cerr << "error: --config FILE is required\n" << opts << "\n";
      return int(kBadConfig);
    }
    if (!out.empty()) sets.push_back("output.dir=" + json(out).dump());
    if (vm.count("threads")) {
      if (threads < 1) throw ConfigError("--threads", fmt::format("expected a thread count >= 1, got {}", threads));
      sets.push_back("threads=" + std::to_string(threads));
    }
    json raw = load_config(config, sets);
    json resolved;
    Params root(raw, "", &resolved);
    LoadedPipeline lp = load_pipeline(root, {directory_of(config)});
    finish_loading(root, resolved, lp, vm.count("check") > 0, vm.count("overwrite") > 0);
    if (vm.count("check")) return int(kOk);
    Simulation& sim = *lp.sim;
    spdlog::info("engine: dysmal {}", engine_commit());
    spdlog::info("{}: {} bubbles, {} nodes, {} steps of {:g} s; output in {}", config,
                 sim.state.bubble_count(), sim.state.node_count(), lp.steps, sim.dt(), sim.output_dir);
    spdlog::info("stability: {}", sim.stability_hint());
    const auto t0 = std::chrono::steady_clock::now();
    sim.start();
    sim.run_steps(lp.steps);
    sim.finish();
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    spdlog::info("{}", sim.performance_line(lp.steps, wall));
    return int(kOk);
  });
}
