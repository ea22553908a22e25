// The segment-pair contact kernel of the force loop: the geometry of spec section 3 and the
// viscous force of Eq. 3 in one inline function, sharing the cross and dot products between
// the crossing test, the closest points and the overlap; the elastic part is the law's. It computes
// what segment_geometry() and contact_force() (tests/ReferenceKernel.cc, the readable reference)
// compute; a test compares the two on random pairs. Real = float evaluates the geometry in single
// precision from coordinates taken relative to a0 in double, so the large absolute positions never
// lose digits (docs/performance.md).
#pragma once

#include <Eigen/Core>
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
  using V = Eigen::Matrix<R, 2, 1>;
  // cross(u, v) = u x v (the z component); Eigen's 2-vectors have dot but no 2-D cross.
  auto cross = [](const V& u, const V& v) { return u.x() * v.y() - u.y() * v.x(); };
  auto rel = [](Vec2 q, Vec2 o) { return V(R(q.x - o.x), R(q.y - o.y)); };  // q - o, in Real
  const V d = rel(a1, a0), e = rel(b1, b0);    // a's and b's directions
  const V u0 = rel(b0, a0), u1 = rel(b1, a0);  // b0, b1 from a0
  const V w1 = rel(a1, b0);                    // a1 from b0 (a0 from b0 is -u0)
  // Sides: b0, b1 against the line of a; a0, a1 against the line of b.
  const R o1 = cross(d, u0), o2 = cross(d, u1);
  const R o3 = cross(u0, e), o4 = cross(e, w1);
  if (((o1 > 0 && o2 < 0) || (o1 < 0 && o2 > 0)) && ((o3 > 0 && o4 < 0) || (o3 < 0 && o4 > 0)))
    return PairOutcome::crossing;
  const R dd = d.squaredNorm(), ee = e.squaredNorm();
  const R inv_dd = dd > 0 ? R(1) / dd : R(0), inv_ee = ee > 0 ? R(1) / ee : R(0);
  // Parameters of the end points' projections: b's ends on a, a's ends on b.
  const R tb0 = u0.dot(d) * inv_dd, tb1 = u1.dot(d) * inv_dd;
  const R ta0 = -u0.dot(e) * inv_ee, ta1 = w1.dot(e) * inv_ee;
  auto clamp01 = [](R t) { return t < 0 ? R(0) : (t > 1 ? R(1) : t); };
  const R cb0 = clamp01(tb0), cb1 = clamp01(tb1), ca0 = clamp01(ta0), ca1 = clamp01(ta1);
  // Non-crossing segments: the closest pair involves an end point. Vectors point_b - point_a.
  const V n0 = u0 + ca0 * e;  // a0 to its foot on b
  const V n1 = ca1 * e - w1;  // a1 to its foot on b
  const V n2 = u0 - cb0 * d;  // b0's foot on a to b0
  const V n3 = u1 - cb1 * d;  // b1's foot on a to b1
  const R c0 = n0.squaredNorm(), c1 = n1.squaredNorm(), c2 = n2.squaredNorm(),
          c3 = n3.squaredNorm();
  R best = c0, pa = 0, pb = ca0;
  V n = n0;
  if (c1 < best) best = c1, n = n1, pa = 1, pb = ca1;
  if (c2 < best) best = c2, n = n2, pa = cb0, pb = 0;
  if (c3 < best) best = c3, n = n3, pa = cb1, pb = 1;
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
  const Eigen::Vector2d l = n.template cast<double>() / dist;  // l̂, from a towards b
  // Node weights of the elastic and the viscous parts (a0, a1 by 1 - s, s; b0, b1 likewise).
  double sa = 0.5, sb = 0.5;
  if (p.lever) sa = 0.5 * double(lo_a + hi_a), sb = 0.5 * double(lo_b + hi_b);
  if (p.closest) sa = double(pa), sb = double(pb);
  for (int k = 0; k < 4; ++k) out.fx[k] = 0, out.fy[k] = 0;
  out.energy = 0;
  if (dist < p.d_e) {
    PairShape shape;
    shape.a0 = a0, shape.a1 = a1, shape.b0 = b0, shape.b1 = b1;
    shape.distance = dist, shape.ux = l.x(), shape.uy = l.y(), shape.overlap = overlap;
    shape.q = 1 - dist / p.d_e;
    shape.pa = double(pa), shape.pb = double(pb), shape.sa = sa, shape.sb = sb;
    Law::add_elastic(shape, p, out);
  }
  out.dissipated = 0;
  if (dist < p.d_int) {
    Eigen::Vector2d dv(va.x - vb.x, va.y - vb.y);
    if (p.tangential) {  // the component along t = (-l̂.y, l̂.x)
      const Eigen::Vector2d t(-l.y(), l.x());
      dv = t * dv.dot(t);
    }
    const double c = p.viscosity * overlap * p.depth / (dist > p.l_floor ? dist : p.l_floor);
    add_split(out, -c * dv.x(), -c * dv.y(), sa, sb);
    out.dissipated = c * dv.squaredNorm();
  }
  return PairOutcome::active;
}

}  // namespace dysmal
