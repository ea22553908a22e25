// The contact parameters shared by segment_contact and wall_contact, and reading them from JSON.
#pragma once

#include <fmt/format.h>

#include <cmath>

#include "engine/Module.h"

namespace dysmal {

struct ContactParams {
  double k_e = 1e5;       // elastic modulus (Pa)
  double d_e = 1e-5;      // elastic range (m)
  double d_int = 2e-5;    // viscous range (m)
  double viscosity = 1.8e-3;
  double depth = 2e-3;    // dz (m)
  double l_floor = 1e-6;  // guard of the viscous division (m), default d_e/10
  bool tangential = false;  // viscous_mode "tangential": only the part of v_a - v_b across l̂
  bool lever = false;       // split "lever": by the overlap centre instead of equal halves
  bool closest = false;     // split "closest": by the closest points' parameters (spec's wording)
  double range() const { return d_e > d_int ? d_e : d_int; }
};

inline ContactParams read_contact_params(Params& p, const State& s) {
  ContactParams c;
  c.k_e = p.real("k_e", 1e5, Bound::positive());
  c.d_e = p.real("d_e", 1e-5, Bound::positive());
  c.d_int = p.real("d_int", 2e-5, Bound::positive());
  // The viscous range covers the elastic one (spec 3: d_int = 2 d_e in the seed): a film that
  // pushes (l < d_e) without viscous friction would store and return energy undamped.
  if (c.d_int < c.d_e)
    p.fail("d_int", fmt::format("the viscous range d_int = {:g} m is shorter than the elastic "
                                "range d_e = {:g} m: a pressed film would have no viscous "
                                "friction; use d_int >= d_e (the seed: 2e-5 and 1e-5 m)",
                                c.d_int, c.d_e));
  c.viscosity = p.real("viscosity", s.materials.viscosity, Bound::non_negative());
  c.l_floor = p.real("l_floor", c.d_e / 10, Bound::positive());
  c.tangential = p.choice("viscous_mode", "full", {"full", "tangential"}) == "tangential";
  const std::string split = p.choice("split", "equal", {"equal", "lever", "closest"});
  c.lever = split == "lever";
  c.closest = split == "closest";
  c.depth = s.box.depth;
  return c;
}

// The films' parameters that every contact force of a pipeline should agree on.
inline std::vector<Force::SharedParameter> film_parameters(const ContactParams& c) {
  return {{"film k_e", "k_e", "Pa", c.k_e},
          {"film d_e", "d_e", "m", c.d_e},
          {"film d_int", "d_int", "m", c.d_int},
          {"film viscosity", "viscosity", "Pa s", c.viscosity}};
}

// A pressed contact is a spring k_e l_con dz / d_e on the node mass rho d_m l dz; two facing
// segments moving against each other double the stiffness: omega = sqrt(2 k_e / (rho d_m d_e)).
// `concentration` is the law's factor on that stiffness per node mass: 2 where a pair's whole
// spring can sit on one node (closest-point weights), 1 otherwise (forces/laws/).
inline double contact_frequency(const ContactParams& c, const State& s, double concentration = 1) {
  return std::sqrt(2 * concentration * c.k_e / (s.materials.density * s.materials.mass_thickness * c.d_e));
}

}  // namespace dysmal
