// The gradient form of Eq. 4 (`elastic_law: "gradient"`): minus the gradient of the film energy
// U = k_e dz d_e l_con (1 - l/d_e)^2 / 2 of a segment pair: Eq. 4 weighted by the closest
// points (the gradient of l) plus the overlap's own gradient, which Eq. 4 leaves out.
#pragma once

#include <Eigen/Core>
#include <cmath>

#include "forces/PairKernel.h"

namespace dysmal {

namespace detail {
inline Eigen::Vector2d as_eigen(Vec2 v) {
  return {v.x, v.y};
}

// Gradient of the clipped projected length |d| (clamp(t1) - clamp(t0)) of q0-q1 on s0-s1
// (t: parameters of q0, q1 on s), added with weight w to g[s0], g[s1], g[q0], g[q1]. Scalar
// geometry, written with Eigen's fixed-size vectors (no heap, unrolled).
inline void add_projection_gradient(Vec2 s0v, Vec2 s1v, Vec2 q0v, Vec2 q1v, double w,
                                    Eigen::Vector2d& gs0, Eigen::Vector2d& gs1,
                                    Eigen::Vector2d& gq0, Eigen::Vector2d& gq1) {
  const Eigen::Vector2d s0 = as_eigen(s0v), d = as_eigen(s1v) - s0;
  const double len = d.norm();
  if (len == 0) return;
  const Eigen::Vector2d u = d / len;
  const Eigen::Vector2d r[2] = {as_eigen(q0v) - s0, as_eigen(q1v) - s0};  // q from s0
  Eigen::Vector2d* gq[2] = {&gq0, &gq1};
  const double proj[2] = {r[0].dot(u), r[1].dot(u)};
  const double sign = proj[1] >= proj[0] ? 1 : -1;  // the length is |g(t1) - g(t0)|
  for (int j = 0; j < 2; ++j) {
    const double c = (j == 1 ? sign : -sign) * w;  // + for the upper end, - for the lower
    if (proj[j] <= 0) continue;                   // clipped at s0: g = 0
    if (proj[j] >= len) {                          // clipped at s1: g = |d|
      gs1 += c * u;
      gs0 -= c * u;
      continue;
    }
    // g = (q - s0) . u: d/dq = u; d/ds1 = the perpendicular part of (q - s0) over |d|; d/ds0
    // the rest.
    const Eigen::Vector2d perp = (r[j] - proj[j] * u) / len;
    *gq[j] += c * u;
    gs1 += c * perp;
    gs0 -= c * (u + perp);
  }
}
}  // namespace detail

struct GradientLaw {
  static constexpr const char* name = "gradient";
  static constexpr double default_skin = 8e-5;  // m, as Eq4Law
  // docs/model.md ("Energy growth") measured its energy drift and node bunching at 1 us and
  // found 0.5 us adequate: an accuracy advice, not a stability bound.
  static constexpr double advised_dt = 5e-7;
  // The closest-point weights put a pair's whole spring on one node where the closest point is
  // an end point: twice the stiffness per node mass of the equal split.
  static double concentration(const ContactParams&) { return 2; }
  static void add_elastic(const PairShape& s, const ContactParams& p, PairForce& out) {
    const double magnitude = p.k_e * s.overlap * p.depth * s.q;
    out.energy = 0.5 * magnitude * p.d_e * s.q;
    add_split(out, -magnitude * s.ux, -magnitude * s.uy, s.pa, s.pb);
    const double w = -0.25 * p.k_e * p.depth * p.d_e * s.q * s.q;  // -dU/dl_con times 1/2 (mean)
    Eigen::Vector2d g[4] = {Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(),
                            Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()};
    detail::add_projection_gradient(s.a0, s.a1, s.b0, s.b1, w, g[0], g[1], g[2], g[3]);
    detail::add_projection_gradient(s.b0, s.b1, s.a0, s.a1, w, g[2], g[3], g[0], g[1]);
    for (int k = 0; k < 4; ++k) out.fx[k] += g[k].x(), out.fy[k] += g[k].y();
  }
};

}  // namespace dysmal
