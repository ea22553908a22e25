// Version 1's wall laws (spec section 3, "Walls"): a bubble segment against a flat wall, with the
// distance of its nearer node, its projected length as the overlap, Eq. 4 and Eq. 3 with the
// wall as the second body. The film law at walls is forces/laws/FilmLaw.h; the readable
// reference that this is tested against is tests/ReferenceKernel.cc.
//
// The segment-mode laws differ only in how the elastic force is shared by the segment's two
// nodes; each is a struct with its `name`, a one-line `summary` and `split`, and wall_contact
// keeps a table of them (forces/WallContact.cc). Adding one is a struct here, a line in that
// table and its test.
#pragma once

#include <Eigen/Core>
#include <cmath>

#include "forces/ContactParams.h"

namespace dysmal {

struct WallSegmentForce {
  Eigen::Vector2d elastic = Eigen::Vector2d::Zero();  // on the segment (the wall receives the
  Eigen::Vector2d viscous = Eigen::Vector2d::Zero();  // opposite)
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
  const Eigen::Vector2d toward(0, -normal_y);  // l̂, from the segment towards the wall
  if (distance < p.d_e) {
    const double magnitude = p.k_e * overlap * p.depth * (1 - distance / p.d_e);
    f.elastic = -magnitude * toward;
    f.active = true;
  }
  if (distance < p.d_int) {
    Eigen::Vector2d dv(va.x - v_wall.x, va.y - v_wall.y);
    if (p.tangential) {  // along t = (-l̂.y, l̂.x)
      const Eigen::Vector2d t(-toward.y(), toward.x());
      dv = t * dv.dot(t);
    }
    const double c = p.viscosity * overlap * p.depth / (distance > p.l_floor ? distance : p.l_floor);
    f.viscous = -c * dv;
    f.dissipated = c * dv.squaredNorm();
    f.active = true;
  }
  return f;
}

// The elastic force of one segment (f.elastic, from wall_segment_law) on its nodes i and j.
struct WallSplit {
  Eigen::Vector2d on_i, on_j;
};

// The spec's "nearest": the nearer node's distance for the whole segment, split by halves.
struct NearestWallLaw {
  static constexpr const char* name = "nearest";
  static constexpr const char* summary = "version 1 (the spec): nearer node's distance, by halves";
  static WallSplit split(const WallSegmentForce& f, double, double, double, double,
                         const ContactParams&) {
    return {0.5 * f.elastic, 0.5 * f.elastic};
  }
};

// "per_node" (a variant for study, docs/model.md): each node carries half the projected length
// at its own distance, k_e (l_con/2) dz (1 - h_i/d_e), the gradient of
// sum_i k_e (l_con/2) dz (d_e - h_i)^2 / (2 d_e) at fixed l_con.
struct PerNodeWallLaw {
  static constexpr const char* name = "per_node";
  static constexpr const char* summary = "a variant: each node half the length at its own distance";
  static WallSplit split(const WallSegmentForce&, double hi, double hj, double overlap,
                         double normal_y, const ContactParams& p) {
    const double push = p.k_e * 0.5 * overlap * p.depth * normal_y;
    return {Eigen::Vector2d(0, hi < p.d_e ? push * (1 - hi / p.d_e) : 0.0),
            Eigen::Vector2d(0, hj < p.d_e ? push * (1 - hj / p.d_e) : 0.0)};
  }
};

}  // namespace dysmal
