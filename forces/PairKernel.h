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
  double fx[4] = {0, 0, 0, 0}, fy[4] = {0, 0, 0, 0};  // on nodes a0, a1, b0, b1 (sum zero)
  double distance = 0;                                // l_int
  double dissipated = 0;
  double energy = 0;  // film energy U = k_e dz d_e l_con (1 - l/d_e)^2 / 2 (the gradient law's potential)
};

namespace detail {
// Gradient of the clipped projected length |d| (clamp(t1) - clamp(t0)) of q0-q1 on s0-s1
// (t: parameters of q0, q1 on s), added with weight w to g[s0], g[s1], g[q0], g[q1].
inline void add_projection_gradient(Vec2 s0, Vec2 s1, Vec2 q0, Vec2 q1, double w, Vec2* gs0,
                                    Vec2* gs1, Vec2* gq0, Vec2* gq1) {
  const double dx = s1.x - s0.x, dy = s1.y - s0.y, len = std::sqrt(dx * dx + dy * dy);
  if (len == 0) return;
  const double ux = dx / len, uy = dy / len;
  const Vec2 q[2] = {q0, q1};
  Vec2* gq[2] = {gq0, gq1};
  const double proj[2] = {(q0.x - s0.x) * ux + (q0.y - s0.y) * uy, (q1.x - s0.x) * ux + (q1.y - s0.y) * uy};
  const double sign = proj[1] >= proj[0] ? 1 : -1;  // the length is |g(t1) - g(t0)|
  for (int j = 0; j < 2; ++j) {
    const double c = (j == 1 ? sign : -sign) * w;  // + for the upper end, - for the lower
    if (proj[j] <= 0) continue;                   // clipped at s0: g = 0
    if (proj[j] >= len) {                          // clipped at s1: g = |d|
      gs1->x += c * ux, gs1->y += c * uy;
      gs0->x -= c * ux, gs0->y -= c * uy;
      continue;
    }
    // g = (q - s0) . u: d/dq = u; d/ds1 = perpendicular part of (q - s0) over |d|; d/ds0 the rest.
    const double rx = q[j].x - s0.x - proj[j] * ux, ry = q[j].y - s0.y - proj[j] * uy;
    gq[j]->x += c * ux, gq[j]->y += c * uy;
    gs1->x += c * rx / len, gs1->y += c * ry / len;
    gs0->x -= c * (ux + rx / len), gs0->y -= c * (uy + ry / len);
  }
}
}  // namespace detail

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
  // Node weights of the elastic and the viscous parts (a0, a1 by 1 - s, s; b0, b1 likewise).
  double sa = 0.5, sb = 0.5;
  if (p.lever) sa = 0.5 * double(lo_a + hi_a), sb = 0.5 * double(lo_b + hi_b);
  if (p.closest) sa = double(pa), sb = double(pb);
  for (int k = 0; k < 4; ++k) out.fx[k] = 0, out.fy[k] = 0;
  auto put = [&out](double fx, double fy, double wa, double wb) {
    out.fx[0] += fx * (1 - wa), out.fy[0] += fy * (1 - wa);
    out.fx[1] += fx * wa, out.fy[1] += fy * wa;
    out.fx[2] -= fx * (1 - wb), out.fy[2] -= fy * (1 - wb);
    out.fx[3] -= fx * wb, out.fy[3] -= fy * wb;
  };
  out.energy = 0;
  if (dist < p.d_e) {
    const double q = 1 - dist / p.d_e;
    const double magnitude = p.k_e * overlap * p.depth * q;
    out.energy = 0.5 * magnitude * p.d_e * q;
    if (!p.gradient) {
      put(-magnitude * ux, -magnitude * uy, sa, sb);
    } else {
      // -grad of U = k_e dz d_e l_con q^2 / 2: Eq. 4 by the closest points' weights (the
      // gradient of l), and the overlap's own gradient, which Eq. 4 leaves out.
      put(-magnitude * ux, -magnitude * uy, double(pa), double(pb));
      const double w = -0.25 * p.k_e * p.depth * p.d_e * q * q;  // -dU/dl_con times 1/2 (mean)
      Vec2 g[4] = {{0, 0}, {0, 0}, {0, 0}, {0, 0}};
      detail::add_projection_gradient(a0, a1, b0, b1, w, &g[0], &g[1], &g[2], &g[3]);
      detail::add_projection_gradient(b0, b1, a0, a1, w, &g[2], &g[3], &g[0], &g[1]);
      for (int k = 0; k < 4; ++k) out.fx[k] += g[k].x, out.fy[k] += g[k].y;
    }
  }
  out.dissipated = 0;
  if (dist < p.d_int) {
    double dvx = va.x - vb.x, dvy = va.y - vb.y;
    if (p.tangential) {
      const double along = -dvx * uy + dvy * ux;  // component along t = (-l̂.y, l̂.x)
      dvx = -uy * along, dvy = ux * along;
    }
    const double c = p.viscosity * overlap * p.depth / (dist > p.l_floor ? dist : p.l_floor);
    put(-c * dvx, -c * dvy, sa, sb);
    out.dissipated = c * (dvx * dvx + dvy * dvy);
  }
  return PairOutcome::active;
}

}  // namespace dysmal
