// Reading the contact parameters shared by segment_contact and wall_contact from their JSON.
#pragma once

#include "engine/Module.h"
#include "forces/ContactKernel.h"

namespace dysmal {

inline ContactParams read_contact_params(Params& p, const State& s) {
  ContactParams c;
  c.k_e = p.real("k_e", 1e5, Bound::positive());
  c.d_e = p.real("d_e", 1e-5, Bound::positive());
  c.d_int = p.real("d_int", 2e-5, Bound::positive());
  c.viscosity = p.real("viscosity", s.materials.viscosity, Bound::non_negative());
  c.l_floor = p.real("l_floor", c.d_e / 10, Bound::positive());
  c.tangential = p.choice("viscous_mode", "full", {"full", "tangential"}) == "tangential";
  const std::string split = p.choice("split", "equal", {"equal", "lever", "closest"});
  c.lever = split == "lever";
  c.closest = split == "closest";
  c.depth = s.box.depth;
  return c;
}

// A pressed contact is a spring k_e l_con dz / d_e on the node mass rho d_m l dz; two facing
// segments moving against each other double the stiffness: omega = sqrt(2 k_e / (rho d_m d_e)).
// The closest-point weights (split "closest", elastic_law "gradient") put a pair's whole
// spring on one node where the closest point is an end point, half the mass: twice again.
inline double contact_frequency(const ContactParams& c, const State& s) {
  const double concentration = c.closest || c.gradient ? 2 : 1;
  return std::sqrt(2 * concentration * c.k_e / (s.materials.density * s.materials.mass_thickness * c.d_e));
}

}  // namespace dysmal
