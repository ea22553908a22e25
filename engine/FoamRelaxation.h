// Preparing a generated foam: the rings start small and touch nothing; relax_foam inflates them
// to their nominal areas and lets the foam settle (docs/shear.md, "Foam relaxation"). Used by the
// shear study (studies/shear) and the benchmarks.
#pragma once

#include <stdexcept>

#include "engine/Params.h"
#include "engine/Simulation.h"

namespace dysmal {

struct FoamRelaxation {
  bool enabled = true;
  double ramp = 0.06;              // s over which the gas constants grow to nominal
  double settle = 0.05;            // s allowed to settle after the ramp
  double damping = 3e3;            // 1/s, node_damping during relaxation only
  double kinetic_fraction = 1e-6;  // settled when kinetic energy < this x surface energy
};
FoamRelaxation read_relaxation(Params p, bool default_enabled);

// Thrown by relax_foam when sim.stop_flag is raised (a SIGTERM or SIGINT): the relaxation has no
// checkpoint, so nothing of it is kept and a new start relaxes again.
struct RelaxationStopped : std::runtime_error {
  long long step;
  explicit RelaxationStopped(long long at)
      : std::runtime_error("the foam's relaxation was stopped by a signal"), step(at) {}
};

// Inflates a generated foam into place (the rings start small and touch nothing) and lets it
// settle; afterwards time and step are zero again. Throws if it does not settle or if a bubble
// ends more than 0.1 % from its nominal area, and RelaxationStopped when sim.stop_requested().
void relax_foam(Simulation& sim, const FoamRelaxation& r);

}  // namespace dysmal
