// Shape observables against hand-computed cases, and the state file round trip.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "engine/Geometry.h"
#include "engine/Output.h"
#include "engine/Scene.h"

using namespace dysmal;

namespace {
const double pi = std::acos(-1.0);
}

TEST_CASE("second-moment ellipse of a rectangle is exact") {
  // A 2w x 2h rectangle has principal moments A w^2/3, A h^2/3: the ellipse of equal moments has
  // semi-axes 2w/sqrt(3), 2h/sqrt(3).
  const double w = 3e-3, h = 1e-3;
  const double c = std::cos(0.4), s = std::sin(0.4);
  std::vector<Vec2> ring;
  for (Vec2 p : {Vec2{-w, -h}, Vec2{w, -h}, Vec2{w, h}, Vec2{-w, h}})
    ring.push_back({5e-3 + c * p.x - s * p.y, 2e-3 + s * p.x + c * p.y});
  const auto e = polygon_ellipse(ring);
  CHECK(e.area == doctest::Approx(4 * w * h).epsilon(1e-13));
  CHECK(e.semi_major == doctest::Approx(2 * w / std::sqrt(3.0)).epsilon(1e-12));
  CHECK(e.semi_minor == doctest::Approx(2 * h / std::sqrt(3.0)).epsilon(1e-12));
  CHECK(e.orientation == doctest::Approx(0.4).epsilon(1e-12));
  CHECK(e.centroid.x == doctest::Approx(5e-3).epsilon(1e-13));
  CHECK(e.centroid.y == doctest::Approx(2e-3).epsilon(1e-13));
}

TEST_CASE("a finely sampled ellipse gives its semi-axes and angle to O(1/N^2)") {
  for (double angle : {-1.2, 0.0, 0.3, 1.5}) {
    const auto ring = ellipse_ring({1e-3, -2e-3}, 1e-3, 2000, 2.25, angle);  // a = 1.5, b = 2/3 mm
    const auto e = polygon_ellipse(ring);
    // Inscribed polygon: relative moment errors ~ (2 pi / N)^2 / 6 ~ 2e-6.
    CHECK(e.semi_major == doctest::Approx(1.5e-3).epsilon(1e-5));
    CHECK(e.semi_minor == doctest::Approx(1e-3 / 1.5).epsilon(1e-5));
    CHECK(e.orientation == doctest::Approx(angle).epsilon(1e-9));
    CHECK(e.area == doctest::Approx(pi * 1e-6).epsilon(1e-5));
  }
}

TEST_CASE("the ellipse fit (Eigen's 2x2 eigensolver) agrees with the closed form to rounding") {
  // Independent check of engine/Geometry.cc's Eigen path: the closed-form eigenvalues of a 2x2
  // symmetric tensor, mean +- hypot(half difference, off-diagonal), and the angle
  // atan2(2 ixy, ixx - iyy) / 2, on rings of aspect 1.01 to 4 at any angle. The two differ by
  // rounding only: measured 3.4e-13 relative on the axes and 8.7e-13 rad on the angle.
  std::uint64_t seed = 12345;
  auto uniform = [&seed] {
    seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
    return double(seed >> 11) * 0x1.0p-53;
  };
  double worst_axis = 0, worst_angle = 0;
  for (int trial = 0; trial < 500; ++trial) {
    const double aspect = 1.01 + 3 * uniform(), angle = pi * (uniform() - 0.5);
    const int n = 8 + int(60 * uniform());
    const auto ring = ellipse_ring({5e-3 * uniform(), 2e-3 * uniform()}, 1e-3, n, aspect, angle);
    const auto e = polygon_ellipse(ring);
    // The same moments by the shoelace sums, here about the centroid directly.
    double a2 = 0, sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
    for (int k = 0; k < n; ++k) {
      const Vec2 p = ring[k], q = ring[(k + 1) % n];
      const double c = p.x * q.y - q.x * p.y;
      a2 += c, sx += (p.x + q.x) * c, sy += (p.y + q.y) * c;
      sxx += (p.x * p.x + p.x * q.x + q.x * q.x) * c;
      syy += (p.y * p.y + p.y * q.y + q.y * q.y) * c;
      sxy += (p.x * q.y + 2 * p.x * p.y + 2 * q.x * q.y + q.x * p.y) * c;
    }
    const double area = a2 / 2, cx = sx / (3 * a2), cy = sy / (3 * a2);
    const double ixx = sxx / 12 - area * cx * cx, iyy = syy / 12 - area * cy * cy,
                 ixy = sxy / 24 - area * cx * cy;
    const double mean = (ixx + iyy) / 2, dev = std::hypot((ixx - iyy) / 2, ixy);
    const double major = 2 * std::sqrt((mean + dev) / area),
                 minor = 2 * std::sqrt((mean - dev) / area);
    const double theta = 0.5 * std::atan2(2 * ixy, ixx - iyy);
    worst_axis = std::max(
        {worst_axis, std::abs(e.semi_major / major - 1), std::abs(e.semi_minor / minor - 1)});
    double d = std::abs(e.orientation - theta);
    worst_angle = std::max(worst_angle, std::min(d, pi - d));
  }
  MESSAGE("largest relative axis difference " << worst_axis << ", angle " << worst_angle << " rad");
  // Bounds 30x the measured: the moments here, from absolute coordinates, round differently from
  // the engine's (taken relative to the first node), and that, not the solver, sets the figures.
  CHECK(worst_axis < 1e-11);
  CHECK(worst_angle < 3e-11);
}

TEST_CASE("state files round-trip exactly") {
  State s;
  s.add_bubble(ellipse_ring({1.0 / 3.0, 2.0 / 7.0}, 1e-3, 17, 1.3, 0.1), {}, 1e-3, 6.28e-4);
  s.nodes.vx[3] = std::acos(-1.0);
  s.time = 0.1 + 0.2;
  s.step = 123456789012;
  State t;
  state_from_json(json::parse(state_to_json(s).dump()), t, "test");
  CHECK(t.nodes.x == s.nodes.x);
  CHECK(t.nodes.y == s.nodes.y);
  CHECK(t.nodes.vx == s.nodes.vx);
  CHECK(t.time == s.time);
  CHECK(t.step == s.step);
  CHECK(t.bubbles.gas_constant == s.bubbles.gas_constant);
}
