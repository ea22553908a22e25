// Version 1's elastic law (spec section 3, Eq. 4): k_e l_con dz (1 - l_int/d_e) along l̂, split
// between each segment's nodes as the `split` option says. Not the gradient of any energy
// (docs/model.md, "Energy growth"); kept for comparison with the letter of the seed.
#pragma once

#include "forces/PairKernel.h"

namespace dysmal {

struct Eq4Law {
  static constexpr const char* name = "eq4";
  // The Verlet skin's default (m): every listed pair is evaluated on every step, so a narrow
  // list pays (80 um; docs/performance.md).
  static constexpr double default_skin = 8e-5;
  static constexpr double advised_dt = 0;  // none beyond the stability limit
  // Frequency estimate: the equal split shares a contact's spring between two nodes; the
  // closest-point split can put it on one (twice the stiffness per node mass).
  static double concentration(const ContactParams& p) { return p.closest ? 2 : 1; }
  static void add_elastic(const PairShape& s, const ContactParams& p, PairForce& out) {
    const double magnitude = p.k_e * s.overlap * p.depth * s.q;
    out.energy = 0.5 * magnitude * p.d_e * s.q;  // what the film stores; Eq. 4 does not conserve it
    add_split(out, -magnitude * s.ux, -magnitude * s.uy, s.sa, s.sb);
  }
};

}  // namespace dysmal
