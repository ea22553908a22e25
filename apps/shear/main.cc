// shear: the sheared-foam study. Thin: parse options, hand them to run_shear_study.
#include <fmt/format.h>

#include <boost/program_options.hpp>
#include <iostream>

#include "engine/Params.h"
#include "studies/shear/ShearRun.h"
#include "support/AppSupport.h"
#include "support/CommandLine.h"
#include "support/Presets.h"

namespace po = boost::program_options;
using namespace dysmal;

int main(int argc, char** argv) {
  return guarded_main([&] {
    ShearOptions o;
    po::options_description opts(
        "shear: shear a foam between walls over a sweep of rates (docs/shear.md)\nOptions");
    opts.add_options()("help,h", "show this help")(
        "config,c", po::value(&o.config),
        "pipeline JSON file (default: examples/shear_small.json)")(
        "out,o", po::value(&o.out), "output directory (overrides output.dir)")(
        "resume", po::value(&o.resume), "continue the run in this directory from its checkpoint")(
        "threads,t", po::value(&o.threads), "worker threads")(
        "check", "validate, print the resolved pipeline and the protocol, and exit")(
        "overwrite", "allow writing into an existing non-empty output directory")(
        "set", po::value(&o.sets)->composing(), "override a value: --set protocol.hold=0.5")(
        "stop-at-step", po::value(&o.stop_at_step), "write a checkpoint and stop at this step")(
        "keep-previous-checkpoint",
        "keep the checkpoint each new one replaces as checkpoint.prev.dat (a retry after a fold "
        "goes back there; docs/breakup.md)")(
        "allow-other-build",
        "with --resume: go on even when the checkpoint was written by a build of other sources "
        "(the run's holds then mix two builds)")(
        "list-presets", "print the presets (name, summary, the values each sets) as JSON and exit")(
        "relax-only",
        "relax the foam, write relaxed_state.json and stop (a sweep starts from it with "
        "scene.state)");
    PerturbOptions perturb;
    add_perturb_options(opts, perturb);
    po::variables_map vm;
    if (auto stop = parse_command_line(opts, argc, argv, vm)) return *stop;
    if (vm.count("threads") && o.threads < 1)
      throw ConfigError("--threads", fmt::format("expected a thread count >= 1, got {}", o.threads));
    if (vm.count("stop-at-step") && o.stop_at_step < 1)
      throw ConfigError("--stop-at-step", fmt::format("expected a step >= 1, got {}", o.stop_at_step));
    if (vm.count("list-presets")) {
      std::cout << presets_json().dump(2) << "\n";
      return 0;
    }
    check_perturb_options(vm, perturb);
    o.perturb_seed = perturb.seed, o.perturb_size = perturb.size;
    o.keep_previous_checkpoint = vm.count("keep-previous-checkpoint") > 0;
    o.allow_other_build = vm.count("allow-other-build") > 0;
    if (o.allow_other_build && o.resume.empty())
      throw ConfigError("--allow-other-build", "is for a run being resumed (--resume DIR)");
    o.check = vm.count("check") > 0;
    o.overwrite = vm.count("overwrite") > 0;
    o.relax_only = vm.count("relax-only") > 0;
    if (o.relax_only && !o.resume.empty())
      throw ConfigError("--relax-only", "a run being resumed has been relaxed already");
    if (o.perturb_seed && (o.relax_only || o.check))
      throw ConfigError("--perturb",
                        "moves the nodes of a sweep; it does nothing with --check or --relax-only");
    return run_shear_study(o);
  });
}
