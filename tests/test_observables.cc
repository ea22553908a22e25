// Shape observables against hand-computed cases, and the state file round trip.
#include <doctest/doctest.h>

#include <cmath>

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
