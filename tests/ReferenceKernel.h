// The readable reference of version 1's contact kernel (spec section 3), written step by step:
// the geometry of one segment pair (or one segment and a wall) and the elastic (Eq. 4) and
// viscous (Eq. 3) force laws. Not used by the engine: the tests check the fast kernel
// (forces/PairKernel.h with forces/laws/Eq4Law.h) and the wall laws against it. The gradient and
// film laws are checked against finite differences of their energies instead.
#pragma once

#include "engine/State.h"
#include "forces/ContactParams.h"

namespace dysmal {



// Where two bodies face each other.
struct ContactGeometry {
  double distance = 0;  // l_int (m)
  Vec2 point_a, point_b;  // closest points
  Vec2 normal;            // l̂_int, unit, from point_a towards point_b
  double overlap = 0;     // l_con (m)
  double lever_a = 0.5, lever_b = 0.5;  // overlap centre on a (b), 0 = first node
  double closest_a = 0.5, closest_b = 0.5;  // parameters of point_a on a and point_b on b
  bool crossing = false;  // the segments intersect: l_int = 0 and l̂ undefined
};

// Segment a = a0-a1 and segment b = b0-b1 (b already moved to a's periodic image).
ContactGeometry segment_geometry(Vec2 a0, Vec2 a1, Vec2 b0, Vec2 b1);
// Segment a against a wall y = wall_y whose unit normal (0, normal_y) points into the fluid.
// A segment with a node on the far side of the wall is reported as crossing.
ContactGeometry wall_geometry(Vec2 a0, Vec2 a1, double wall_y, double normal_y);

// The force on body a (body b receives minus it).
struct ContactForce {
  Vec2 elastic, viscous;
  double dissipated = 0;  // -F_viscous . (v_a - v_b) >= 0 (W)
  bool active = false;
};
ContactForce contact_force(const ContactGeometry& g, Vec2 v_a, Vec2 v_b, const ContactParams& p);

// Everything for one segment pair: forces on the four nodes (a0, a1, b0, b1).
struct PairResult {
  ContactGeometry geometry;
  ContactForce force;
  Vec2 on_a0, on_a1, on_b0, on_b1;
};
PairResult segment_pair(Vec2 a0, Vec2 a1, Vec2 b0, Vec2 b1, Vec2 va0, Vec2 va1, Vec2 vb0,
                        Vec2 vb1, const ContactParams& p);

// Shortest distance between two segments (0 when they cross).
double segment_distance(Vec2 a0, Vec2 a1, Vec2 b0, Vec2 b1);

}  // namespace dysmal
