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

// The law's operations, once, as straight-line code on plain numbers (no branch: selects
// only): the readable functions below and the vectorised kernel (forces/FilmKernel.cc) both
// call these, so a change of the law is one edit here, and every instruction set gives the
// same bits (tests/test_film_kernel.cc). Written so that GCC 12 vectorises the kernel's loop:
// no division by a value that may be zero (a select picks a harmless divisor and then the
// result), no load under a condition.
#define DYSMAL_FILM_INLINE __attribute__((always_inline)) inline

// node_segment_gap on numbers: node (xi, yi) against the segment (s0x, s0y)-(s1x, s1y).
DYSMAL_FILM_INLINE NodeGap film_gap(double xi, double yi, double s0x, double s0y, double s1x,
                                    double s1y) {
  const double dx = s1x - s0x, dy = s1y - s0y, dd = dx * dx + dy * dy;
  double t = ((xi - s0x) * dx + (yi - s0y) * dy) / (dd > 0 ? dd : 1.0);
  t = dd > 0 ? t : 0.0;
  t = t < 0 ? 0.0 : (t > 1 ? 1.0 : t);
  const double rx = xi - (s0x + t * dx), ry = yi - (s0y + t * dy);
  NodeGap g;
  g.gap = std::sqrt(rx * rx + ry * ry);
  g.t = t;
  // One division for both components (the kernel is bound by its divisions).
  const double inv = 1 / (g.gap > 0 ? g.gap : 1.0);
  g.nx = g.gap > 0 ? rx * inv : 0.0;
  g.ny = g.gap > 0 ? ry * inv : 0.0;
  return g;
}

inline NodeGap node_segment_gap(Vec2 x, Vec2 s0, Vec2 s1) {
  return film_gap(x.x, x.y, s0.x, s0.y, s1.x, s1.y);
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

// film_force on numbers: the gap h with its unit normal (nx, ny), the node's share w,
// `sides`, and the relative velocity (dvx, dvy) = v_node - v_q. kTangential: viscous_mode
// "tangential" (a template parameter: GCC 12 does not vectorise a select on a loop-invariant
// bool). Returns the force on the node, U_i, dU_i/dw and the dissipated power.
struct FilmPoint {
  double fx = 0, fy = 0, energy = 0, share_gradient = 0, dissipated = 0;
};
template <bool kTangential>
DYSMAL_FILM_INLINE FilmPoint film_point(double gap, double nx, double ny, double share,
                                        double sides, double dvx, double dvy,
                                        const ContactParams& p) {
  const double scale = sides * share * p.depth;
  const bool elastic = gap < p.d_e, viscous = gap < p.d_int;
  FilmPoint f;
  // Eq. 4 as a stress density: -dU/dh = scale k_e (1 - h/d_e) along the normal.
  const double q = 1 - gap / p.d_e;
  const double push = scale * p.k_e * q;
  double fx = 0, fy = 0;
  fx += elastic ? push * nx : 0.0;
  fy += elastic ? push * ny : 0.0;
  f.energy = elastic ? 0.5 * scale * p.k_e * p.d_e * q * q : 0.0;
  f.share_gradient = elastic ? 0.5 * sides * p.depth * p.k_e * p.d_e * q * q : 0.0;
  // Eq. 3: viscous drag against the facing point, over the film's thickness (floored).
  if constexpr (kTangential) {  // only the part across the normal (along the film)
    const double along = -dvx * ny + dvy * nx;
    dvx = -ny * along, dvy = nx * along;
  }
  const double c = scale * p.viscosity / (gap > p.l_floor ? gap : p.l_floor);
  fx -= viscous ? c * dvx : 0.0;
  fy -= viscous ? c * dvy : 0.0;
  f.dissipated = viscous ? c * (dvx * dvx + dvy * dvy) : 0.0;
  f.fx = fx, f.fy = fy;
  return f;
}

// v_q: the velocity of the facing point (interpolated on the segment, or the wall's).
inline FilmForce film_force(const NodeGap& g, double share, double sides, Vec2 v_node, Vec2 v_q,
                            const ContactParams& p) {
  const double dvx = v_node.x - v_q.x, dvy = v_node.y - v_q.y;
  const FilmPoint a = p.tangential
                          ? film_point<true>(g.gap, g.nx, g.ny, share, sides, dvx, dvy, p)
                          : film_point<false>(g.gap, g.nx, g.ny, share, sides, dvx, dvy, p);
  FilmForce f;
  f.energy = a.energy, f.share_gradient = a.share_gradient, f.dissipated = a.dissipated;
  f.on_node = {a.fx, a.fy};
  f.on_s0 = {-(1 - g.t) * a.fx, -(1 - g.t) * a.fy};
  f.on_s1 = {-g.t * a.fx, -g.t * a.fy};
  return f;
}

// -dU/dw grad(w) for w = (l_prev + l_next) / 2, the share of the node between its ring
// neighbours: a = x - xp (length la) and b = xn - x (length lb) are its two segments; forces on
// (xp, x, xn), each added to the given accumulators.
// The same on numbers, added to the given accumulators: the node's (on_x, on_y) and its two
// neighbours'. Nothing is added where dU_dw is 0 (a select of 0.0).
DYSMAL_FILM_INLINE void film_share_gradient(double ax, double ay, double la, double bx, double by,
                                            double lb, double dU_dw, double& prev_x, double& prev_y,
                                            double& on_x, double& on_y, double& next_x,
                                            double& next_y) {
  const bool shares = dU_dw != 0;
  const double c = 0.5 * dU_dw;
  // grad of l_prev: +a/la at x, -a/la at xp; of l_next: -b/lb at x, +b/lb at xn (one division
  // per segment).
  const double ia = la > 0 ? 1 / (la > 0 ? la : 1.0) : 0.0,
               ib = lb > 0 ? 1 / (lb > 0 ? lb : 1.0) : 0.0;
  const double tax = ax * ia, tay = ay * ia, tbx = bx * ib, tby = by * ib;
  prev_x += shares ? c * tax : 0.0;
  prev_y += shares ? c * tay : 0.0;
  on_x -= shares ? c * (tax - tbx) : 0.0;
  on_y -= shares ? c * (tay - tby) : 0.0;
  next_x -= shares ? c * tbx : 0.0;
  next_y -= shares ? c * tby : 0.0;
}
inline void add_share_gradient(Vec2 a, double la, Vec2 b, double lb, double dU_dw, Vec2& on_prev,
                               Vec2& on_node, Vec2& on_next) {
  if (dU_dw == 0) return;  // accumulators left exactly as they were (a -0.0 stays -0.0)
  film_share_gradient(a.x, a.y, la, b.x, b.y, lb, dU_dw, on_prev.x, on_prev.y, on_node.x, on_node.y,
                      on_next.x, on_next.y);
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
// inside_outline on numbers: node (xi, yi) at the closest point's parameter t of segment
// s0-s1, with sp before s0 and sn after s1.
DYSMAL_FILM_INLINE bool film_inside(double xi, double yi, double t, double spx, double spy,
                                    double s0x, double s0y, double s1x, double s1y, double snx,
                                    double sny) {
  // u: the segment's outward normal; m: the adjacent segment's at the nearer end (sp-s0 at
  // the start, s1-sn at the end), u itself in the interior; ref: that end (s0 in the interior).
  const double ux = s1y - s0y, uy = -(s1x - s0x);
  const bool at_start = t <= 0, at_end = t >= 1;  // t is in [0, 1]: not both
  const double psx = s0y - spy, psy = -(s0x - spx), pex = sny - s1y, pey = -(snx - s1x);
  const double mx = at_start ? psx : (at_end ? pex : ux), my = at_start ? psy : (at_end ? pey : uy);
  const double refx = at_end ? s1x : s0x, refy = at_end ? s1y : s0y;
  const double ddx = xi - refx, ddy = yi - refy;
  const double lu = std::sqrt(ux * ux + uy * uy), lm = std::sqrt(mx * mx + my * my);
  const double du = ddx * ux + ddy * uy, dm = ddx * mx + ddy * my;
  // A zero-length segment has no normal: with its length taken as kFilmTinyLength the other
  // segment's normal decides (and with both zero, d.u = d.m = 0: inside).
  return du * std::max(lm, kFilmTinyLength) + dm * std::max(lu, kFilmTinyLength) <= 0;
}

inline bool inside_outline(Vec2 x, const NodeGap& g, Vec2 sp, Vec2 s0, Vec2 s1, Vec2 sn) {
  return film_inside(x.x, x.y, g.t, sp.x, sp.y, s0.x, s0.y, s1.x, s1.y, sn.x, sn.y);
}

}  // namespace dysmal
