// The segment-pair contact kernel of the force loop: the geometry of spec section 3 and the
// forces of Eq. 3 and 4 in one inline function, sharing the cross and dot products between
// the crossing test, the closest points and the overlap. It computes what segment_geometry()
// and contact_force() (ContactKernel.cc, the readable reference) compute; a test compares the
// two on random pairs. Real = float evaluates the geometry in single precision from
// coordinates taken relative to a0 in double, so the large absolute positions never lose
// digits (docs/performance.md).
#pragma once

#include <cmath>

#include "forces/ContactKernel.h"

namespace dysmal {

struct PairForce {
  double fx = 0, fy = 0;  // total force on segment a (b receives minus it)
  double sa = 0.5, sb = 0.5;  // share of that force carried by a's (b's) second node
  double distance = 0;        // l_int
  double dissipated = 0;
};

enum class PairOutcome { none, active, crossing };

// Segment a = a0-a1 and segment b = b0-b1 (b already moved to a's periodic image); va, vb the
// segments' mean velocities.
template <class Real = double>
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
  double fx = 0, fy = 0;
  if (dist < p.d_e) {
    const double magnitude = p.k_e * overlap * p.depth * (1 - dist / p.d_e);
    fx -= magnitude * ux, fy -= magnitude * uy;
  }
  out.dissipated = 0;
  if (dist < p.d_int) {
    double dvx = va.x - vb.x, dvy = va.y - vb.y;
    if (p.tangential) {
      const double along = -dvx * uy + dvy * ux;  // component along t = (-l̂.y, l̂.x)
      dvx = -uy * along, dvy = ux * along;
    }
    const double c = p.viscosity * overlap * p.depth / (dist > p.l_floor ? dist : p.l_floor);
    fx -= c * dvx, fy -= c * dvy;
    out.dissipated = c * (dvx * dvx + dvy * dvy);
  }
  out.fx = fx, out.fy = fy;
  out.sa = 0.5, out.sb = 0.5;
  if (p.lever) out.sa = 0.5 * double(lo_a + hi_a), out.sb = 0.5 * double(lo_b + hi_b);
  if (p.closest) out.sa = double(pa), out.sb = double(pb);
  return PairOutcome::active;
}

}  // namespace dysmal
