// Version 1's wall law (spec section 3, "Walls"): a bubble segment against a flat wall, with the
// distance of its nearer node, its projected length as the overlap, Eq. 4 and Eq. 3 with the
// wall as the second body. The film law at walls is forces/laws/FilmLaw.h; the readable
// reference that this is tested against is tests/ReferenceKernel.cc.
#pragma once

#include <cmath>

#include "forces/ContactParams.h"

namespace dysmal {

struct WallSegmentForce {
  Vec2 elastic, viscous;  // on the segment (the wall receives the opposite)
  double dissipated = 0;
  bool active = false;
};

// hi, hj: the nodes' heights above the wall (> 0), overlap: |x_j - x_i|, normal_y: the wall's
// normal into the fluid, va: the segment's mean velocity.
inline WallSegmentForce wall_segment_law(double hi, double hj, double overlap, double normal_y, Vec2 va,
                                         Vec2 v_wall, const ContactParams& p) {
  WallSegmentForce f;
  const double distance = hi <= hj ? hi : hj;
  if (distance >= p.range() || overlap <= 0) return f;
  const double nx = 0, ny = -normal_y;  // l̂, from the segment towards the wall
  if (distance < p.d_e) {
    const double magnitude = p.k_e * overlap * p.depth * (1 - distance / p.d_e);
    f.elastic = {nx * -magnitude, ny * -magnitude};
    f.active = true;
  }
  if (distance < p.d_int) {
    double dvx = va.x - v_wall.x, dvy = va.y - v_wall.y;
    if (p.tangential) {  // along t = (-l̂.y, l̂.x)
      const double tx = -ny, ty = nx, along = dvx * tx + dvy * ty;
      dvx = tx * along, dvy = ty * along;
    }
    const double c = p.viscosity * overlap * p.depth / (distance > p.l_floor ? distance : p.l_floor);
    f.viscous = {dvx * -c, dvy * -c};
    f.dissipated = c * (dvx * dvx + dvy * dvy);
    f.active = true;
  }
  return f;
}

}  // namespace dysmal
