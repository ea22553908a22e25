// The power budget's checks over a steady window (spec 6), as a function that the `health`
// observable (observables/Health.cc) and its tests share: the texts of the warnings a window's
// mean channels call for, none for a window whose budget closes with films that dissipate no
// more than the walls put in.
#pragma once

#include <string>
#include <vector>

namespace dysmal {

// A window's mean channels (W): the walls' power, the films' dissipation, what the post-step
// modules (redistribution) put in, the tension's non-conservative power, the stored energy's rate
// of change. The budget closes when films + stored = walls + post_step + tension.
struct BudgetMeans {
  double walls = 0, films = 0, post_step = 0, tension = 0, stored = 0;
};

// The warnings (label: the shear driver's wall shear rate, 1/s), each a complete sentence:
//  - the films dissipate more than 5 % over the walls' power. Where redistribution and the tension
//    put in the difference, to 5 %, the warning says so. Where they do not and redistribution's
//    share of the walls' power is under 2 %, the contact law is making energy. Otherwise the
//    excess may also be the residual that grows with redistribution's share (docs/model.md, "The
//    budget"), and the warning names both;
//  - the named channels miss the walls' power by more than 5 % (spec 6's bound);
//  - redistribution puts in more than 5 % of the walls' power (spec 4b: a small fraction), so the
//    window's non-affine measures may be its motion (docs/model.md, "The remesher at rest").
std::vector<std::string> budget_warnings(double label, const BudgetMeans& m);

}  // namespace dysmal
