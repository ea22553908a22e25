// The shear study (spec section 5), after the foam's relaxation (engine/FoamRelaxation.h): a sweep
// of wall shear rates each held for a duration with a transient left out of the averages,
// summary.csv, checkpoints and resume.
// The observables' averaging windows (engine/Module.h) are the holds: one opens when a rate's
// transient is over and closes at the end of its hold, labelled with the hold's wall shear
// rate (1/s); a summary row is that rate, then every observable's window results in pipeline
// order, then the hold's end time.
#pragma once

#include <string>
#include <vector>

#include "engine/FoamRelaxation.h"
#include "engine/Lifecycle.h"
#include "engine/Params.h"
#include "engine/Simulation.h"

namespace dysmal {

struct ShearProtocol {
  std::vector<double> rates;  // wall shear rates U/Ly (1/s), in order
  double hold = 2.0;          // s per rate
  double hold_strain = 0;  // > 0: hold each rate for this wall strain instead (s = strain / rate)
  double hold_min = 0, hold_max = 0;  // with hold_strain: the hold's floor and cap in s (0: none)
  std::vector<double> holds;          // non-empty: the hold of each rate (s), one per rate
  double hold_for(std::size_t i) const {
    if (!holds.empty()) return holds[i];
    if (hold_strain <= 0) return hold;
    double t = hold_strain / rates[i];
    if (hold_min > 0 && t < hold_min) t = hold_min;
    if (hold_max > 0 && t > hold_max) t = hold_max;
    return t;
  }
  double transient = 0.25;        // fraction of each hold left out of averages
  double checkpoint_every = 0.1;  // s of simulated time between checkpoints (0: rate boundaries)
};
ShearProtocol read_protocol(Params p);

class ShearDriver {
 public:
  ShearDriver(Simulation& sim, ShearProtocol protocol);
  // Runs the sweep from its start, or from a checkpoint payload (see resume_from).
  void run();
  // Continues from the driver's object of a checkpoint (engine/Lifecycle.h: the state and the
  // modules are restored already).
  void resume(const json& driver);
  // Stops (after writing a checkpoint) once state.step reaches this; for tests and split runs.
  void stop_at_step(long long step) { stop_step_ = step; }
  // Before each checkpoint replaces checkpoint.dat, keep the one it replaces as
  // checkpoint.prev.dat (shear --keep-previous-checkpoint): a retry after a fold goes back there,
  // one to two intervals before the fold, rather than to a checkpoint that may lie inside the
  // fold's own making (docs/breakup.md, "Retrying a fold").
  void keep_previous_checkpoint(bool keep) { keep_previous_ = keep; }
  bool stopped_early() const { return stopped_early_; }
  // The signal that stopped the run (engine/StopSignal.h), 0 when none did.
  int stop_signal() const { return stop_signal_; }
  std::string checkpoint_path() const { return dysmal::checkpoint_path(sim_.output_dir); }
  long long steps_per_hold(std::size_t rate_index) const;

 private:
  void run_from(std::size_t rate_index, long long done, bool averaging);
  void set_rate(double rate);
  void close_window(std::size_t rate_index);
  // The checkpoint's driver object at hold rate_index, done steps into it.
  json driver_state(std::size_t rate_index, long long done) const;
  void save(std::size_t rate_index, long long done);
  void write_summary() const;
  Simulation& sim_;
  ShearProtocol protocol_;
  std::vector<std::vector<std::pair<std::string, double>>> summary_;
  long long stop_step_ = -1;
  bool keep_previous_ = false;
  bool stopped_early_ = false;
  int stop_signal_ = 0;
};

}  // namespace dysmal
