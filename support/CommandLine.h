// Command-line parsing shared by the drivers: parse, and answer --help or a usage error.
#pragma once

#include <fmt/format.h>

#include <boost/program_options.hpp>
#include <iostream>
#include <optional>

#include "support/AppSupport.h"

namespace dysmal {

// Parses argv into vm. Returns an exit code when the program should stop now (--help, or a
// usage error, which is printed with the options), nothing when it should go on.
inline std::optional<int> parse_command_line(
    const boost::program_options::options_description& opts, int argc, char** argv,
    boost::program_options::variables_map& vm) {
  namespace po = boost::program_options;
  try {
    po::store(po::parse_command_line(argc, argv, opts), vm);
    po::notify(vm);
  } catch (const po::error& e) {
    std::cerr << "error: " << e.what() << "\n" << opts << "\n";
    return int(kBadConfig);
  }
  if (vm.count("help")) {
    std::cout << opts << "\n";
    return int(kOk);
  }
  return std::nullopt;
}

// --perturb SEED and --perturb-size M, the same in every program (engine/Lifecycle.h
// perturb_run): a neighbouring trajectory from the run's start or resume.
struct PerturbOptions {
  long long seed = 0;  // 0: none
  double size = 1e-9;  // m
};

inline void add_perturb_options(boost::program_options::options_description& opts,
                                PerturbOptions& p) {
  namespace po = boost::program_options;
  opts.add_options()(
      "perturb", po::value(&p.seed),
      "before the run starts or resumes, move every node by up to --perturb-size in a direction "
      "drawn from this seed (>= 1), recorded in perturbations.csv: a neighbouring trajectory, "
      "e.g. after a rare fold (docs/breakup.md)")(
      "perturb-size", po::value(&p.size),
      "m, the largest displacement of --perturb (default 1e-9)");
}

// Throws ConfigError naming the option for a seed below 1, a size without a seed, or a size
// outside (0, 1e-6] m.
inline void check_perturb_options(const boost::program_options::variables_map& vm,
                                  const PerturbOptions& p) {
  if (vm.count("perturb") && p.seed < 1) throw ConfigError("--perturb", "expected a seed >= 1");
  if (vm.count("perturb-size") && !vm.count("perturb"))
    throw ConfigError("--perturb-size", "given without --perturb");
  if (vm.count("perturb-size") && !(p.size > 0 && p.size <= 1e-6))
    throw ConfigError("--perturb-size",
                      fmt::format("expected a size in (0, 1e-6] m (a thousandth of a node "
                                  "spacing at most), got {:g}",
                                  p.size));
}

}  // namespace dysmal
