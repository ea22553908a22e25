// The film contact law of spec section 3a, apart from any loop: one node against the nearest
// segment of another outline (or against a wall). Eq. 3 and Eq. 4 are kept as the film's
// stress densities and collocated at the node over its share of the outline, so the elastic
// force is minus the gradient of the film energy and the viscous power is never positive.
#pragma once

#include <cmath>

#include "forces/ContactParams.h"

namespace dysmal {

// Node x against segment s0-s1: gap, closest point's parameter, unit normal from the closest
// point towards the node.
struct NodeGap {
  double gap = 0;  // h (m)
  double t = 0;    // closest point q = (1 - t) s0 + t s1, t in [0, 1]
  double nx = 0, ny = 0;
};

inline NodeGap node_segment_gap(Vec2 x, Vec2 s0, Vec2 s1) {
  const double dx = s1.x - s0.x, dy = s1.y - s0.y, dd = dx * dx + dy * dy;
  double t = dd > 0 ? ((x.x - s0.x) * dx + (x.y - s0.y) * dy) / dd : 0.0;
  t = t < 0 ? 0.0 : (t > 1 ? 1.0 : t);
  const double rx = x.x - (s0.x + t * dx), ry = x.y - (s0.y + t * dy);
  NodeGap g;
  g.gap = std::sqrt(rx * rx + ry * ry);
  g.t = t;
  if (g.gap > 0) g.nx = rx / g.gap, g.ny = ry / g.gap;
  return g;
}

// The node's share of its outline, w = (l_prev + l_next) / 2, from its ring neighbours.
inline double node_share(Vec2 xp, Vec2 x, Vec2 xn) {
  return 0.5 * (length(x.x - xp.x, x.y - xp.y) + length(xn.x - x.x, xn.y - x.y));
}

// Forces of one collocation point: node i (share w of its outline) facing the point q of a
// segment s0-s1 (or a wall). `sides` is 1/2 between two bubbles (the same film is collocated
// at the other bubble's nodes too) and 1 against a wall.
struct FilmForce {
  Vec2 on_node, on_s0, on_s1;  // on_node + on_s0 + on_s1 = 0
  double energy = 0;           // U_i = sides w dz k_e d_e (1 - h/d_e)^2 / 2
  double share_gradient = 0;   // dU_i/dw: the force -dU/dw grad(w) acts on the node's ring
  double dissipated = 0;       // -(power of the viscous forces) >= 0 (W)
};

// v_q: the velocity of the facing point (interpolated on the segment, or the wall's).
inline FilmForce film_force(const NodeGap& g, double share, double sides, Vec2 v_node, Vec2 v_q,
                            const ContactParams& p) {
  FilmForce f;
  const double scale = sides * share * p.depth;
  double fx = 0, fy = 0;
  if (g.gap < p.d_e) {
    const double q = 1 - g.gap / p.d_e;
    const double push = scale * p.k_e * q;  // -dU/dh
    fx += push * g.nx, fy += push * g.ny;
    f.energy = 0.5 * scale * p.k_e * p.d_e * q * q;
    f.share_gradient = 0.5 * sides * p.depth * p.k_e * p.d_e * q * q;
  }
  if (g.gap < p.d_int) {
    double dvx = v_node.x - v_q.x, dvy = v_node.y - v_q.y;
    if (p.tangential) {  // only the part across the normal (along the film)
      const double along = -dvx * g.ny + dvy * g.nx;
      dvx = -g.ny * along, dvy = g.nx * along;
    }
    const double c = scale * p.viscosity / (g.gap > p.l_floor ? g.gap : p.l_floor);
    fx -= c * dvx, fy -= c * dvy;
    f.dissipated = c * (dvx * dvx + dvy * dvy);
  }
  f.on_node = {fx, fy};
  f.on_s0 = {-(1 - g.t) * fx, -(1 - g.t) * fy};
  f.on_s1 = {-g.t * fx, -g.t * fy};
  return f;
}

// -dU/dw grad(w) for w = (l_prev + l_next) / 2, the share of the node between its ring
// neighbours: a = x - xp (length la) and b = xn - x (length lb) are its two segments; forces on
// (xp, x, xn), each added to the given accumulators.
inline void add_share_gradient(Vec2 a, double la, Vec2 b, double lb, double dU_dw, Vec2& on_prev,
                               Vec2& on_node, Vec2& on_next) {
  if (dU_dw == 0) return;
  const double c = 0.5 * dU_dw;
  // grad of l_prev: +a/la at x, -a/la at xp; of l_next: -b/lb at x, +b/lb at xn.
  const double tax = la > 0 ? a.x / la : 0, tay = la > 0 ? a.y / la : 0;
  const double tbx = lb > 0 ? b.x / lb : 0, tby = lb > 0 ? b.y / lb : 0;
  on_prev.x += c * tax, on_prev.y += c * tay;
  on_node.x -= c * (tax - tbx), on_node.y -= c * (tay - tby);
  on_next.x -= c * tbx, on_next.y -= c * tby;
}
inline void add_share_gradient(Vec2 xp, Vec2 x, Vec2 xn, double dU_dw, Vec2& on_prev, Vec2& on_node,
                               Vec2& on_next) {
  const Vec2 a{x.x - xp.x, x.y - xp.y}, b{xn.x - x.x, xn.y - x.y};
  add_share_gradient(a, std::sqrt(a.x * a.x + a.y * a.y), b, std::sqrt(b.x * b.x + b.y * b.y),
                     dU_dw, on_prev, on_node, on_next);
}

// True when the node x, at its nearest point of a counter-clockwise outline, lies inside it:
// the pseudo-normal test (the segment's outward normal, or at a vertex the sum of the two
// segments' normals). s0-s1 is the nearest segment; sp precedes s0 and sn follows s1.
inline bool inside_outline(Vec2 x, const NodeGap& g, Vec2 sp, Vec2 s0, Vec2 s1, Vec2 sn) {
  auto normal = [](Vec2 a, Vec2 b) {  // outward normal of a CCW edge a->b (not normalised)
    return Vec2{b.y - a.y, -(b.x - a.x)};
  };
  auto unit = [](Vec2 v) {
    const double l = std::sqrt(v.x * v.x + v.y * v.y);
    return l > 0 ? Vec2{v.x / l, v.y / l} : v;
  };
  Vec2 n = unit(normal(s0, s1)), ref = s0;
  if (g.t <= 0) {
    const Vec2 m = unit(normal(sp, s0));
    n = {n.x + m.x, n.y + m.y};
  } else if (g.t >= 1) {
    const Vec2 m = unit(normal(s1, sn));
    n = {n.x + m.x, n.y + m.y};
    ref = s1;
  }
  return (x.x - ref.x) * n.x + (x.y - ref.y) * n.y <= 0;
}

}  // namespace dysmal
