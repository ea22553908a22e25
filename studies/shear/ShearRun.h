// The shear study from a pipeline file to its outputs: what apps/shear runs.
#pragma once

#include <string>
#include <vector>

namespace dysmal {

struct ShearOptions {
  std::string config;             // pipeline file (a default scene when empty)
  std::string out;                // output directory override
  std::string resume;             // run directory to continue
  std::vector<std::string> sets;  // key.path=value overrides
  int threads = 0;                // 0: as the pipeline says
  bool check = false, overwrite = false;
  bool relax_only = false;      // relax the foam, write relaxed_state.json, stop
  long long stop_at_step = -1;  // checkpoint and stop there
  // > 0: before the sweep starts (or resumes) every node moves by up to perturb_size (m) in a
  // direction drawn from this seed (perturb_node_positions), recorded in perturbations.csv.
  long long perturb_seed = 0;
  double perturb_size = 1e-9;
  bool keep_previous_checkpoint = false;  // checkpoint.prev.dat beside checkpoint.dat
  bool allow_other_build = false;         // resume a checkpoint of another build (Lifecycle.h)
};

// The observables summary.csv needs; added to a pipeline that does not list them.
const std::vector<std::string>& shear_required_observables();
// Returns the process exit code; throws ConfigError / BlowUp like the other drivers.
int run_shear_study(const ShearOptions& o);

}  // namespace dysmal
