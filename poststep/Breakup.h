// Bubble break-up (docs/breakup.md): the criterion and the split, as functions that the
// post-step module `breakup` (poststep/Breakup.cc) and its tests share.
#pragma once

#include <optional>
#include <string>

#include "engine/State.h"

namespace dysmal {

// The deviatoric part of bubble b's outline stress (Pa): with d_k a segment's vector and l_k its
// length, T = (sigma / A) sum_k d_k d_k^T / l_k is the stress the outline's tension sigma carries
// over the bubble's area A (a bubble's share of the foam's Batchelor stress, the pressure part
// left out); its shear magnitude sqrt(((T_xx - T_yy) / 2)^2 + T_xy^2) is 0 for a regular polygon
// and grows with elongation.
double bubble_tension_stress(const State& s, int b);

struct SplitOptions {
  double gap = 1e-5;   // m: the two daughters' cut faces start this far apart (a film)
  int min_nodes = 12;  // nodes of a daughter at least
  // > 0: each daughter exactly this many nodes (tests: a split that keeps the node count).
  int fixed_nodes = 0;
  // true: the daughters' segment weights carry the parent's surface material (see split_bubble);
  // false: they are all 1, the material evened out at the split (the module's default, below).
  bool carry_material = true;
  // false: the daughters share the parent's gas amount by area, so they start above its pressure
  // by the area the gap strip took (some 0.3 %, 300 Pa of absolute pressure against a Laplace
  // pressure of 14 Pa for the seed's bubbles); true: each starts at the parent's pressure, and
  // that strip's share of the gas is lost instead (the module's default, docs/breakup.md).
  bool keep_pressure = false;
  // true: each daughter's node masses are the model's, rho d_e l dz from its own segments (spec
  // 4), so the cut faces bring the mass of their new films and the mass per length, which sets
  // the films' stability limit, stays the model's (the module's default, docs/breakup.md);
  // false: the parent's total mass is shared out by length, which dilutes the mass per length by
  // the parent's perimeter over the daughters' (about 0.61 for a round parent) at every split,
  // and so raises the films' frequency by 1 / sqrt(0.61) per generation: past the Euler limit
  // after two generations at the seed's dt (1.41 -> 1.80 -> 2.31).
  bool model_mass = false;
};

// The two daughters of bubble b, cut along its short axis (the line through its centroid at
// right angles to the major axis of its second-moment ellipse), each half clipped gap / 2 from
// that line. Each keeps the parent's nodes on its side (so its curve has the parent's spacing
// and shape), and its cut face is divided at the parent's mean segment length: nodes in
// proportion to perimeter (resampled at even arc length only to reach min_nodes). What they
// conserve:
//  - gas amount: the daughters' gas constants sum to the parent's, shared by area (or, with
//    keep_pressure, each daughter's is the parent's pressure times its own area: the gap strip's
//    share is lost, and no daughter starts above the parent's pressure);
//  - outline material (the node masses, rho d_e l dz of the model): the parent's total mass,
//    shared by the daughters' nodes in proportion to their segment lengths; or, with model_mass,
//    the model's mass on every segment, so the mass grows by that of the two cut faces;
//  - momentum: velocities interpolated along the outline, then shifted by one common amount so
//    that sum m v is the parent's (with either mass rule);
//  - surface material (the segment weights, spec 4b): a daughter's segment taken from the parent
//    carries the parent segment's material (a part of it where the cut or a dropped node
//    shortened it), the cut face is new material at its own length, and the weights are those
//    amounts scaled to mean 1. So every segment kept from the parent keeps its stretch up to one
//    factor per daughter, and the tension does not jump where the parent's material was uneven.
//    With carry_material false the weights are 1 instead: the material is evened out at the
//    split (what the module did before 2026-12-16, and still its default: docs/breakup.md).
// Area is lost only to the gap strip (gap times the cut's length) and to the parent nodes dropped
// beside the cut points; the gas, shared by area, starts the daughters that fraction (some 0.3 %
// for the seed's bubbles) above the parent's absolute pressure.
// Empty when the outline crosses the cut line more than twice (a bent bubble: no clean halves),
// with the reason in why.
std::optional<std::pair<State::BubbleSpec, State::BubbleSpec>> split_bubble(
    const State& s, int b, const SplitOptions& options, std::string* why = nullptr);

}  // namespace dysmal
