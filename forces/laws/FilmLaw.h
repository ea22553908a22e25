// The film contact law of spec section 3a, apart from any loop: one node against the nearest
// segment of another outline (or against a wall). Eq. 3 and Eq. 4 are kept as the film's
// stress densities and collocated at the node over its share of the outline, so the elastic
// force is minus the gradient of the film energy and the viscous power is never positive.
#pragma once

#include <algorithm>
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
  // One division for both components (the vectorised kernel, FilmKernel.cc, is bound by its
  // divisions and does the same, so the two agree bit for bit).
  if (g.gap > 0) {
    const double inv = 1 / g.gap;
    g.nx = rx * inv, g.ny = ry * inv;
  }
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
  // grad of l_prev: +a/la at x, -a/la at xp; of l_next: -b/lb at x, +b/lb at xn (one division
  // per segment, as in FilmKernel.cc).
  const double ia = la > 0 ? 1 / la : 0, ib = lb > 0 ? 1 / lb : 0;
  const double tax = a.x * ia, tay = a.y * ia, tbx = b.x * ib, tby = b.y * ib;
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

constexpr double kFilmTinyLength = 1e-300;  // m^2: stands for a zero-length normal's length

// True when the node x, at its nearest point of a counter-clockwise outline, lies inside it:
// the pseudo-normal test (the segment's outward normal, or at a vertex the sum of the two
// segments' unit normals). s0-s1 is the nearest segment; sp precedes s0 and sn follows s1.
// With u, m the two (unnormalised) normals of lengths l_u, l_m, the sign of
// d.(u/l_u + m/l_m) is that of (d.u) l_m + (d.m) l_u: no division. In the interior m = u
// (the sign of d.u). The vectorised kernel (FilmKernel.cc) computes it the same way.
inline bool inside_outline(Vec2 x, const NodeGap& g, Vec2 sp, Vec2 s0, Vec2 s1, Vec2 sn) {
  auto normal = [](Vec2 a, Vec2 b) {  // outward normal of a CCW edge a->b (not normalised)
    return Vec2{b.y - a.y, -(b.x - a.x)};
  };
  auto dot = [](Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; };
  const Vec2 u = normal(s0, s1);
  const Vec2 m = g.t <= 0 ? normal(sp, s0) : (g.t >= 1 ? normal(s1, sn) : u);
  const Vec2 ref = g.t >= 1 ? s1 : s0, d{x.x - ref.x, x.y - ref.y};
  const double lu = std::sqrt(dot(u, u)), lm = std::sqrt(dot(m, m));
  // A zero-length segment has no normal: with its length taken as kFilmTinyLength the other
  // segment's normal decides (and with both zero, d.u = d.m = 0: inside).
  return dot(d, u) * std::max(lm, kFilmTinyLength) + dot(d, m) * std::max(lu, kFilmTinyLength) <= 0;
}

}  // namespace dysmal
