// The segment-pair contact kernel of the force loop: the geometry of spec section 3 and the
// viscous force of Eq. 3 in one inline function, sharing the cross and dot products between
// the crossing test, the closest points and the overlap; the elastic part is the law's. It computes
// what segment_geometry() and contact_force() (tests/ReferenceKernel.cc, the readable reference)
// compute; a test compares the two on random pairs. Real = float evaluates the geometry in single
// precision from coordinates taken relative to a0 in double, so the large absolute positions never
// lose digits (docs/performance.md).
#pragma once

#include <cmath>

#include "forces/ContactParams.h"

namespace dysmal {

struct PairForce {
  double fx[4] = {0, 0, 0, 0}, fy[4] = {0, 0, 0, 0};  // on nodes a0, a1, b0, b1 (sum zero)
  double distance = 0;                                // l_int
  double dissipated = 0;
  double energy = 0;  // film energy U = k_e dz d_e l_con (1 - l/d_e)^2 / 2 (the gradient law's potential)
};

// What an elastic law (forces/laws/) sees of a pressed pair, after the shared geometry.
struct PairShape {
  Vec2 a0, a1, b0, b1;   // the segments (b at a's periodic image)
  double distance = 0;   // l_int
  double ux = 0, uy = 0; // l̂, from a towards b
  double overlap = 0;    // l_con
  double q = 0;          // 1 - l_int / d_e > 0
  double pa = 0, pb = 0; // closest points' parameters on a and b
  double sa = 0.5, sb = 0.5;  // the split option's weights (equal, lever or closest)
};

// Adds a force (fx, fy) on a, shared (1 - wa, wa) by a0, a1, and its opposite on b by (1 - wb, wb).
inline void add_split(PairForce& out, double fx, double fy, double wa, double wb) {
  out.fx[0] += fx * (1 - wa), out.fy[0] += fy * (1 - wa);
  out.fx[1] += fx * wa, out.fy[1] += fy * wa;
  out.fx[2] -= fx * (1 - wb), out.fy[2] -= fy * (1 - wb);
  out.fx[3] -= fx * wb, out.fy[3] -= fy * wb;
}

enum class PairOutcome { none, active, crossing };

// Segment a = a0-a1 and segment b = b0-b1 (b already moved to a's periodic image); va, vb the
// segments' mean velocities. Law is the elastic evaluator (forces/laws/Eq4Law.h,
// GradientLaw.h): the geometry and the viscous part (Eq. 3) are shared.
template <class Real, class Law>
[[gnu::always_inline]] inline PairOutcome pair_kernel(Vec2 a0, Vec2 a1, Vec2 b0, Vec2 b1, Vec2 va, Vec2 vb,
                               const ContactParams& p, PairForce& out) {
  using R = Real;
  const R dx = R(a1.x - a0.x), dy = R(a1.y - a0.y);  // a's direction
  const R ex = R(b1.x - b0.x), ey = R(b1.y - b0.y);  // b's direction
  const R u0x = R(b0.x - a0.x), u0y = R(b0.y - a0.y);  // b0 from a0
  const R u1x = R(b1.x - a0.x), u1y = R(b1.y - a0.y);  // b1 from a0
  const R w1x = R(a1.x - b0.x), w1y = R(a1.y - b0.y);  // a1 from b0 (a0 from b0 is -u0)
  // Sides: b0, b1 against the line of a; a0, a1 against the line of b.
  const R o1 = dx * u0y - dy * u0x, o2 = dx * u1y - dy * u1x;
  const R o3 = ey * u0x - ex * u0y, o4 = ex * w1y - ey * w1x;
  if (((o1 > 0 && o2 < 0) || (o1 < 0 && o2 > 0)) && ((o3 > 0 && o4 < 0) || (o3 < 0 && o4 > 0)))
    return PairOutcome::crossing;
  const R dd = dx * dx + dy * dy, ee = ex * ex + ey * ey;
  const R inv_dd = dd > 0 ? R(1) / dd : R(0), inv_ee = ee > 0 ? R(1) / ee : R(0);
  // Parameters of the end points' projections: b's ends on a, a's ends on b.
  const R tb0 = (u0x * dx + u0y * dy) * inv_dd, tb1 = (u1x * dx + u1y * dy) * inv_dd;
  const R ta0 = -(u0x * ex + u0y * ey) * inv_ee, ta1 = (w1x * ex + w1y * ey) * inv_ee;
  auto clamp01 = [](R t) { return t < 0 ? R(0) : (t > 1 ? R(1) : t); };
  const R cb0 = clamp01(tb0), cb1 = clamp01(tb1), ca0 = clamp01(ta0), ca1 = clamp01(ta1);
  // Non-crossing segments: the closest pair involves an end point. Vectors point_b - point_a.
  const R n0x = -(-u0x - ca0 * ex), n0y = -(-u0y - ca0 * ey);  // a0 to its foot on b
  const R n1x = -(w1x - ca1 * ex), n1y = -(w1y - ca1 * ey);    // a1 to its foot on b
  const R n2x = u0x - cb0 * dx, n2y = u0y - cb0 * dy;          // b0's foot on a to b0
  const R n3x = u1x - cb1 * dx, n3y = u1y - cb1 * dy;          // b1's foot on a to b1
  const R c0 = n0x * n0x + n0y * n0y, c1 = n1x * n1x + n1y * n1y;
  const R c2 = n2x * n2x + n2y * n2y, c3 = n3x * n3x + n3y * n3y;
  R best = c0, nx = n0x, ny = n0y, pa = 0, pb = ca0;
  if (c1 < best) best = c1, nx = n1x, ny = n1y, pa = 1, pb = ca1;
  if (c2 < best) best = c2, nx = n2x, ny = n2y, pa = cb0, pb = 0;
  if (c3 < best) best = c3, nx = n3x, ny = n3y, pa = cb1, pb = 1;
  if (best == 0) return PairOutcome::crossing;  // touching: l̂ undefined
  const double range = p.range();
  if (double(best) >= range * range) return PairOutcome::none;
  // Overlap (spec choice): clipped projections, mean length.
  const R lo_a = tb0 < tb1 ? cb0 : cb1, hi_a = tb0 < tb1 ? cb1 : cb0;
  const R lo_b = ta0 < ta1 ? ca0 : ca1, hi_b = ta0 < ta1 ? ca1 : ca0;
  const double overlap =
      0.5 * (double(hi_a - lo_a) * std::sqrt(double(dd)) + double(hi_b - lo_b) * std::sqrt(double(ee)));
  if (overlap <= 0) return PairOutcome::none;
  const double dist = std::sqrt(double(best));
  out.distance = dist;
  const double ux = double(nx) / dist, uy = double(ny) / dist;  // l̂, from a towards b
  // Node weights of the elastic and the viscous parts (a0, a1 by 1 - s, s; b0, b1 likewise).
  double sa = 0.5, sb = 0.5;
  if (p.lever) sa = 0.5 * double(lo_a + hi_a), sb = 0.5 * double(lo_b + hi_b);
  if (p.closest) sa = double(pa), sb = double(pb);
  for (int k = 0; k < 4; ++k) out.fx[k] = 0, out.fy[k] = 0;
  out.energy = 0;
  if (dist < p.d_e) {
    PairShape shape;
    shape.a0 = a0, shape.a1 = a1, shape.b0 = b0, shape.b1 = b1;
    shape.distance = dist, shape.ux = ux, shape.uy = uy, shape.overlap = overlap;
    shape.q = 1 - dist / p.d_e;
    shape.pa = double(pa), shape.pb = double(pb), shape.sa = sa, shape.sb = sb;
    Law::add_elastic(shape, p, out);
  }
  out.dissipated = 0;
  if (dist < p.d_int) {
    double dvx = va.x - vb.x, dvy = va.y - vb.y;
    if (p.tangential) {
      const double along = -dvx * uy + dvy * ux;  // component along t = (-l̂.y, l̂.x)
      dvx = -uy * along, dvy = ux * along;
    }
    const double c = p.viscosity * overlap * p.depth / (dist > p.l_floor ? dist : p.l_floor);
    add_split(out, -c * dvx, -c * dvy, sa, sb);
    out.dissipated = c * (dvx * dvx + dvy * dvy);
  }
  return PairOutcome::active;
}

}  // namespace dysmal
