// Polygon geometry: shoelace area, second moments, segment crossing tests.
#include "engine/Geometry.h"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <vector>

namespace dysmal {

namespace {
struct Moments {
  double area = 0, cx = 0, cy = 0, ixx = 0, iyy = 0, ixy = 0;
};

// Area moments of a ring given by accessor get(k); computed relative to the first point so
// that absolute positions far from the origin do not cost precision.
template <class Get>
Moments ring_moments(int n, Get get) {
  const Vec2 o = get(0);
  Moments m;
  double sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0, a2 = 0;
  for (int k = 0; k < n; ++k) {
    const Vec2 p = get(k), q = get((k + 1) % n);
    const double x0 = p.x - o.x, y0 = p.y - o.y, x1 = q.x - o.x, y1 = q.y - o.y;
    const double c = x0 * y1 - x1 * y0;
    a2 += c;
    sx += (x0 + x1) * c;
    sy += (y0 + y1) * c;
    sxx += (x0 * x0 + x0 * x1 + x1 * x1) * c;
    syy += (y0 * y0 + y0 * y1 + y1 * y1) * c;
    sxy += (x0 * y1 + 2 * x0 * y0 + 2 * x1 * y1 + x1 * y0) * c;
  }
  m.area = 0.5 * a2;
  const double cx = sx / (3 * a2), cy = sy / (3 * a2);
  m.ixx = sxx / 12 - m.area * cx * cx;
  m.iyy = syy / 12 - m.area * cy * cy;
  m.ixy = sxy / 24 - m.area * cx * cy;
  m.cx = cx + o.x;
  m.cy = cy + o.y;
  return m;
}

ShapeEllipse ellipse_from(const Moments& m) {
  ShapeEllipse e;
  e.area = m.area;
  e.centroid = {m.cx, m.cy};
  // The second-moment tensor [[int x^2, int xy], [int xy, int y^2]] about the centroid; its
  // eigenvalues (ascending) are A b^2 / 4 and A a^2 / 4 for an ellipse of semi-axes a >= b.
  Eigen::Matrix2d tensor;
  tensor << m.ixx, m.ixy, m.ixy, m.iyy;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> solver;
  solver.computeDirect(tensor);  // closed form for 2x2
  const double l1 = solver.eigenvalues()(1), l2 = std::max(solver.eigenvalues()(0), 0.0);
  e.semi_major = 2 * std::sqrt(l1 / m.area);
  e.semi_minor = 2 * std::sqrt(l2 / m.area);
  // The major axis's angle, folded into (-pi/2, pi/2]; a circle (equal eigenvalues) has none
  // and gets 0, as the closed form atan2(0, 0) / 2 gave.
  const Eigen::Vector2d axis = solver.eigenvectors().col(1);
  double angle = l1 - l2 > 1e-12 * std::abs(l1) ? std::atan2(axis.y(), axis.x()) : 0.0;
  const double pi = std::acos(-1.0);
  if (angle <= -0.5 * pi) angle += pi;
  if (angle > 0.5 * pi) angle -= pi;
  e.orientation = angle;
  return e;
}

auto node_getter(const State& s, int b) {
  const int first = s.bubbles.first[b];
  return [&s, first](int k) { return Vec2{s.nodes.x[first + k], s.nodes.y[first + k]}; };
}

double cross(Vec2 o, Vec2 a, Vec2 b) { return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x); }
bool on_segment(Vec2 p, Vec2 q, Vec2 r) {
  return std::min(p.x, q.x) <= r.x && r.x <= std::max(p.x, q.x) && std::min(p.y, q.y) <= r.y &&
         r.y <= std::max(p.y, q.y);
}
}  // namespace

double bubble_area(const State& s, int b) {
  const int first = s.bubbles.first[b], n = s.bubbles.count[b];
  const double* x = s.nodes.x.data() + first;
  const double* y = s.nodes.y.data() + first;
  double a2 = 0;
  for (int k = 0; k < n; ++k) {
    const int j = (k + 1 == n) ? 0 : k + 1;
    a2 += (x[k] - x[0]) * (y[j] - y[0]) - (x[j] - x[0]) * (y[k] - y[0]);
  }
  return 0.5 * a2;
}

double bubble_perimeter(const State& s, int b) {
  const int first = s.bubbles.first[b], n = s.bubbles.count[b];
  double p = 0;
  for (int k = 0; k < n; ++k) {
    const int i = first + k, j = first + (k + 1) % n;
    p += length(s.nodes.x[j] - s.nodes.x[i], s.nodes.y[j] - s.nodes.y[i]);
  }
  return p;
}

double nominal_gas_constant(const State& s, double r) {
  const double pi = std::acos(-1.0);
  return (s.materials.p_out + s.materials.surface_tension / r) * pi * r * r * s.box.depth;
}

std::vector<Vec2> ellipse_ring(Vec2 c, double radius, int n, double aspect, double angle) {
  const double pi = std::acos(-1.0);
  const double a = radius * std::sqrt(aspect), b = radius / std::sqrt(aspect);
  const double ca = std::cos(angle), sa = std::sin(angle);
  std::vector<Vec2> ring(n);
  for (int k = 0; k < n; ++k) {
    const double t = 2 * pi * k / n;
    const double ex = a * std::cos(t), ey = b * std::sin(t);
    ring[k] = {c.x + ca * ex - sa * ey, c.y + sa * ex + ca * ey};
  }
  return ring;
}

Vec2 bubble_centroid(const State& s, int b) {
  const Moments m = ring_moments(s.bubbles.count[b], node_getter(s, b));
  return {m.cx, m.cy};
}

Vec2 bubble_mean_velocity(const State& s, int b) {
  const int first = s.bubbles.first[b], n = s.bubbles.count[b];
  Vec2 v;
  for (int k = 0; k < n; ++k) {
    v.x += s.nodes.vx[first + k];
    v.y += s.nodes.vy[first + k];
  }
  return {v.x / n, v.y / n};
}

double kinetic_energy(const State& s) {
  double e = 0;
  for (std::size_t i = 0; i < s.node_count(); ++i)
    e += 0.5 * s.nodes.mass[i] * (s.nodes.vx[i] * s.nodes.vx[i] + s.nodes.vy[i] * s.nodes.vy[i]);
  return e;
}

bool point_in_bubble(const State& s, int b, Vec2 p) {
  const int first = s.bubbles.first[b], n = s.bubbles.count[b];
  const Vec2 c = bubble_centroid(s, b);
  const double px = c.x + s.box.wrap_dx(p.x - c.x), py = p.y;
  bool inside = false;
  for (int k = 0, j = n - 1; k < n; j = k++) {
    const double xk = s.nodes.x[first + k], yk = s.nodes.y[first + k];
    const double xj = s.nodes.x[first + j], yj = s.nodes.y[first + j];
    if ((yk > py) != (yj > py) && px < xk + (py - yk) * (xj - xk) / (yj - yk)) inside = !inside;
  }
  return inside;
}

std::optional<std::pair<int, int>> first_overlapping_bubbles(const State& s) {
  const int nb = static_cast<int>(s.bubble_count());
  struct Extent {
    double cx, cy, half_w, half_h;
  };
  std::vector<Extent> box(nb);
  std::vector<Vec2> centre(nb);
  for (int b = 0; b < nb; ++b) {
    const int first = s.bubbles.first[b], n = s.bubbles.count[b];
    centre[b] = bubble_centroid(s, b);
    double w = 0, h = 0;
    for (int k = 0; k < n; ++k) {
      w = std::max(w, std::abs(s.box.wrap_dx(s.nodes.x[first + k] - centre[b].x)));
      h = std::max(h, std::abs(s.nodes.y[first + k] - centre[b].y));
    }
    box[b] = {centre[b].x, centre[b].y, w, h};
  }
  // Sorted by height, pairs need only be tried while their vertical extents can meet.
  std::vector<int> order(nb);
  for (int b = 0; b < nb; ++b) order[b] = b;
  std::sort(order.begin(), order.end(), [&](int a, int b) { return box[a].cy < box[b].cy; });
  double tallest = 0;
  for (const auto& e : box) tallest = std::max(tallest, e.half_h);
  auto inside = [&](int a, int b) {  // a node or the centroid of a inside b
    if (point_in_bubble(s, b, centre[a])) return true;
    const int first = s.bubbles.first[a], n = s.bubbles.count[a];
    for (int k = 0; k < n; ++k)
      if (point_in_bubble(s, b, {s.nodes.x[first + k], s.nodes.y[first + k]})) return true;
    return false;
  };
  std::optional<std::pair<int, int>> found;
  for (int i = 0; i < nb; ++i) {
    const Extent& e = box[order[i]];
    for (int j = i + 1; j < nb; ++j) {
      const Extent& f = box[order[j]];
      if (f.cy - e.cy > e.half_h + tallest) break;
      if (std::abs(f.cy - e.cy) > e.half_h + f.half_h) continue;
      if (std::abs(s.box.wrap_dx(f.cx - e.cx)) > e.half_w + f.half_w) continue;
      const int a = std::min(order[i], order[j]), b = std::max(order[i], order[j]);
      if ((inside(a, b) || inside(b, a)) && (!found || std::make_pair(a, b) < *found))
        found = std::make_pair(a, b);
    }
  }
  return found;
}

ShapeEllipse bubble_ellipse(const State& s, int b) {
  return ellipse_from(ring_moments(s.bubbles.count[b], node_getter(s, b)));
}

ShapeEllipse polygon_ellipse(const std::vector<Vec2>& ring) {
  return ellipse_from(ring_moments(static_cast<int>(ring.size()), [&](int k) { return ring[k]; }));
}

bool segments_intersect(Vec2 p1, Vec2 p2, Vec2 q1, Vec2 q2) {
  const double d1 = cross(q1, q2, p1), d2 = cross(q1, q2, p2);
  const double d3 = cross(p1, p2, q1), d4 = cross(p1, p2, q2);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0)))
    return true;
  if (d1 == 0 && on_segment(q1, q2, p1)) return true;
  if (d2 == 0 && on_segment(q1, q2, p2)) return true;
  if (d3 == 0 && on_segment(p1, p2, q1)) return true;
  if (d4 == 0 && on_segment(p1, p2, q2)) return true;
  return false;
}

std::optional<std::pair<int, int>> bubble_self_intersection(const State& s, int b) {
  const int first = s.bubbles.first[b], n = s.bubbles.count[b];
  auto at = [&](int k) { return Vec2{s.nodes.x[first + k % n], s.nodes.y[first + k % n]}; };
  for (int i = 0; i < n; ++i) {
    const Vec2 p1 = at(i), p2 = at(i + 1);
    const double pxl = std::min(p1.x, p2.x), pxh = std::max(p1.x, p2.x);
    const double pyl = std::min(p1.y, p2.y), pyh = std::max(p1.y, p2.y);
    for (int j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;  // adjacent through the closing segment
      const Vec2 q1 = at(j), q2 = at(j + 1);
      if (std::max(q1.x, q2.x) < pxl || std::min(q1.x, q2.x) > pxh ||
          std::max(q1.y, q2.y) < pyl || std::min(q1.y, q2.y) > pyh)
        continue;
      if (segments_intersect(p1, p2, q1, q2)) return std::make_pair(i, j);
    }
  }
  return std::nullopt;
}

double lightest_mass_share(const State& s) {
  const double per_length = s.materials.density * s.materials.mass_thickness * s.box.depth;
  double lightest = 1;
  for (std::size_t b = 0; b < s.bubble_count(); ++b) {
    const int first = s.bubbles.first[b], n = s.bubbles.count[b];
    for (int k = 0; k < n; ++k) {
      const int i = first + k, ip = first + (k + n - 1) % n, in = first + (k + 1) % n;
      const double l = 0.5 * (length(s.nodes.x[i] - s.nodes.x[ip], s.nodes.y[i] - s.nodes.y[ip]) +
                              length(s.nodes.x[in] - s.nodes.x[i], s.nodes.y[in] - s.nodes.y[i]));
      if (l > 0) lightest = std::min(lightest, s.nodes.mass[i] / (per_length * l));
    }
  }
  return lightest;
}

double turning_angle(const State& s, int b, int k) {
  const int first = s.bubbles.first[b], n = s.bubbles.count[b];
  const int i = first + k, ip = first + (k + n - 1) % n, in = first + (k + 1) % n;
  const double ax = s.nodes.x[i] - s.nodes.x[ip], ay = s.nodes.y[i] - s.nodes.y[ip];
  const double bx = s.nodes.x[in] - s.nodes.x[i], by = s.nodes.y[in] - s.nodes.y[i];
  return std::atan2(ax * by - ay * bx, ax * bx + ay * by);
}

double largest_turning_angle(const State& s) {
  double worst = 0;
  for (std::size_t b = 0; b < s.bubble_count(); ++b)
    for (int k = 0; k < s.bubbles.count[b]; ++k)
      worst = std::max(worst, std::abs(turning_angle(s, int(b), k)));
  return worst;
}

std::optional<Fold> fold_at(const State& s, int b) {
  const int first = s.bubbles.first[b], n = s.bubbles.count[b];
  Fold worst;
  for (int k = 0; k < n; ++k) {
    const double a = std::abs(turning_angle(s, b, k));
    const double w0 = s.nodes.segment_weight[first + (k + n - 1) % n],
                 w1 = s.nodes.segment_weight[first + k];
    const double w = std::max({w0, w1, 1 / w0, 1 / w1});
    const bool angle = a > kFoldAngle, weight = w > kFoldWeight;
    if (!angle && !weight) continue;
    // Prefer a fold by angle, then the sharper one, then the heavier one.
    const bool better = worst.node < 0 || (angle && !worst.by_angle) ||
                        (angle == worst.by_angle && (angle ? a > worst.angle : w > worst.weight));
    if (better) worst = Fold{b, k, a, std::max(w0, w1), angle};
  }
  if (worst.node < 0) return std::nullopt;
  return worst;
}

std::string describe_fold(const State& s, int b) {
  const auto f = fold_at(s, b);
  if (!f) return "";
  const int first = s.bubbles.first[b], n = s.bubbles.count[b];
  const double w0 = s.nodes.segment_weight[first + (f->node + n - 1) % n],
               w1 = s.nodes.segment_weight[first + f->node];
  return fmt::format(
      "bubble {} folded at its node {} (turning angle {:.2f} rad; its segments there "
      "hold {:.2f} and {:.2f} times their share of the surface material)",
      b, f->node, f->angle, w0, w1);
}

}  // namespace dysmal
