// The reference contact kernel: see ReferenceKernel.h and docs/contacts.md for the geometry.
#include "tests/ReferenceKernel.h"

#include <algorithm>
#include <cmath>

#include "engine/Geometry.h"

namespace dysmal {

namespace {
Vec2 sub(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
Vec2 add(Vec2 a, Vec2 b) { return {a.x + b.x, a.y + b.y}; }
Vec2 mul(Vec2 a, double s) { return {a.x * s, a.y * s}; }
double dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
double norm(Vec2 a) { return length(a.x, a.y); }

// Closest point to p on segment s0-s1 as its parameter in [0, 1].
double closest_parameter(Vec2 p, Vec2 s0, Vec2 s1) {
  const Vec2 d = sub(s1, s0);
  const double len2 = dot(d, d);
  if (len2 == 0) return 0;
  return std::clamp(dot(sub(p, s0), d) / len2, 0.0, 1.0);
}

// Interval of segment q0-q1 projected onto the line of s0-s1, clipped to s, as parameters.
std::pair<double, double> projected_interval(Vec2 s0, Vec2 s1, Vec2 q0, Vec2 q1) {
  const Vec2 d = sub(s1, s0);
  const double len2 = dot(d, d);
  double t0 = dot(sub(q0, s0), d) / len2, t1 = dot(sub(q1, s0), d) / len2;
  if (t0 > t1) std::swap(t0, t1);
  return {std::clamp(t0, 0.0, 1.0), std::clamp(t1, 0.0, 1.0)};
}
}  // namespace

namespace {
// Distance, closest points and normal (squared distances compared; one square root at the end).
void closest_points(Vec2 a0, Vec2 a1, Vec2 b0, Vec2 b1, ContactGeometry& g) {
  if (segments_intersect(a0, a1, b0, b1)) {
    g.crossing = true;
    return;
  }
  // Non-crossing segments: the closest pair involves an end point of one of them.
  auto on = [](Vec2 s0, Vec2 s1, double t) { return add(s0, mul(sub(s1, s0), t)); };
  const double ta0 = closest_parameter(a0, b0, b1), ta1 = closest_parameter(a1, b0, b1);
  const double tb0 = closest_parameter(b0, a0, a1), tb1 = closest_parameter(b1, a0, a1);
  const Vec2 qa0 = on(b0, b1, ta0), qa1 = on(b0, b1, ta1), qb0 = on(a0, a1, tb0), qb1 = on(a0, a1, tb1);
  auto d2 = [](Vec2 p, Vec2 q) { return dot(sub(p, q), sub(p, q)); };
  const double c[4] = {d2(qa0, a0), d2(qa1, a1), d2(b0, qb0), d2(b1, qb1)};
  int best = 0;
  for (int k = 1; k < 4; ++k)
    if (c[k] < c[best]) best = k;
  switch (best) {
    case 0: g.point_a = a0, g.point_b = qa0, g.closest_a = 0, g.closest_b = ta0; break;
    case 1: g.point_a = a1, g.point_b = qa1, g.closest_a = 1, g.closest_b = ta1; break;
    case 2: g.point_a = qb0, g.point_b = b0, g.closest_a = tb0, g.closest_b = 0; break;
    default: g.point_a = qb1, g.point_b = b1, g.closest_a = tb1, g.closest_b = 1; break;
  }
  g.distance = std::sqrt(c[best]);
  if (g.distance > 0) g.normal = mul(sub(g.point_b, g.point_a), 1.0 / g.distance);
}

// Overlap (spec choice): each segment's projection onto the other, clipped; mean length.
void overlap(Vec2 a0, Vec2 a1, Vec2 b0, Vec2 b1, ContactGeometry& g) {
  const auto [ta0, ta1] = projected_interval(a0, a1, b0, b1);  // b on a
  const auto [tb0, tb1] = projected_interval(b0, b1, a0, a1);  // a on b
  g.overlap = 0.5 * ((ta1 - ta0) * norm(sub(a1, a0)) + (tb1 - tb0) * norm(sub(b1, b0)));
  g.lever_a = 0.5 * (ta0 + ta1);
  g.lever_b = 0.5 * (tb0 + tb1);
}
}  // namespace

ContactGeometry segment_geometry(Vec2 a0, Vec2 a1, Vec2 b0, Vec2 b1) {
  ContactGeometry g;
  closest_points(a0, a1, b0, b1, g);
  overlap(a0, a1, b0, b1, g);
  return g;
}

ContactGeometry wall_geometry(Vec2 a0, Vec2 a1, double wall_y, double normal_y) {
  ContactGeometry g;
  const double h0 = (a0.y - wall_y) * normal_y, h1 = (a1.y - wall_y) * normal_y;
  const bool first_nearer = h0 <= h1;
  g.distance = first_nearer ? h0 : h1;
  g.point_a = first_nearer ? a0 : a1;
  g.point_b = {g.point_a.x, wall_y};
  g.normal = {0, -normal_y};
  g.overlap = std::abs(a1.x - a0.x);
  g.lever_a = 0.5;
  g.crossing = g.distance <= 0;
  return g;
}

ContactForce contact_force(const ContactGeometry& g, Vec2 v_a, Vec2 v_b, const ContactParams& p) {
  ContactForce f;
  if (g.crossing || g.distance >= p.range() || g.overlap <= 0) return f;
  if (g.distance < p.d_e) {
    const double magnitude = p.k_e * g.overlap * p.depth * (1 - g.distance / p.d_e);
    f.elastic = mul(g.normal, -magnitude);
    f.active = true;
  }
  if (g.distance < p.d_int) {
    Vec2 dv = sub(v_a, v_b);
    if (p.tangential) {
      const Vec2 t{-g.normal.y, g.normal.x};
      dv = mul(t, dot(dv, t));
    }
    const double c = p.viscosity * g.overlap * p.depth / std::max(g.distance, p.l_floor);
    f.viscous = mul(dv, -c);
    f.dissipated = c * dot(dv, dv);
    f.active = true;
  }
  return f;
}

PairResult segment_pair(Vec2 a0, Vec2 a1, Vec2 b0, Vec2 b1, Vec2 va0, Vec2 va1, Vec2 vb0,
                        Vec2 vb1, const ContactParams& p) {
  PairResult r;
  closest_points(a0, a1, b0, b1, r.geometry);
  if (!r.geometry.crossing && r.geometry.distance >= p.range()) return r;  // out of range: no force
  overlap(a0, a1, b0, b1, r.geometry);
  const Vec2 va = mul(add(va0, va1), 0.5), vb = mul(add(vb0, vb1), 0.5);
  r.force = contact_force(r.geometry, va, vb, p);
  if (!r.force.active) return r;
  const Vec2 total = add(r.force.elastic, r.force.viscous);
  double sa = 0.5, sb = 0.5;
  if (p.lever) sa = r.geometry.lever_a, sb = r.geometry.lever_b;
  if (p.closest) sa = r.geometry.closest_a, sb = r.geometry.closest_b;
  r.on_a0 = mul(total, 1 - sa);
  r.on_a1 = mul(total, sa);
  r.on_b0 = mul(total, -(1 - sb));
  r.on_b1 = mul(total, -sb);
  return r;
}

double segment_distance(Vec2 a0, Vec2 a1, Vec2 b0, Vec2 b1) {
  ContactGeometry g;
  closest_points(a0, a1, b0, b1, g);
  return g.distance;  // 0 when crossing
}

}  // namespace dysmal
