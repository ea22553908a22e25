// The contact kernel on hand-made geometry (spec section 3): distances, overlaps and forces
// computed by hand, symmetry under swapping the bodies, zero net force, non-negative dissipation.
#include <doctest/doctest.h>

#include <array>
#include <cmath>

#include "engine/FoamGenerator.h"
#include "tests/ReferenceKernel.h"
#include "forces/PairKernel.h"
#include "forces/laws/Eq4Law.h"
#include "forces/laws/GradientLaw.h"
#include "forces/laws/WallSegmentLaw.h"

using namespace dysmal;

namespace {
const double L = 1.5e-4, h = 6e-6;  // a segment length and a film thickness below d_e
ContactParams seed() { return ContactParams{}; }
}  // namespace

TEST_CASE("parallel facing segments: l_int = h and l_con = L and Eq. 4 and Eq. 3 by hand") {
  const auto g = segment_geometry({0, 0}, {L, 0}, {L, h}, {0, h});
  CHECK(g.distance == doctest::Approx(h).epsilon(1e-14));
  CHECK(g.overlap == doctest::Approx(L).epsilon(1e-14));
  CHECK(g.normal.x == doctest::Approx(0.0));
  CHECK(g.normal.y == doctest::Approx(1.0));
  CHECK_FALSE(g.crossing);
  const ContactParams p = seed();
  const auto f = contact_force(g, {0, 0}, {0.01, 0}, p);
  CHECK(f.elastic.y == doctest::Approx(-p.k_e * L * p.depth * (1 - h / p.d_e)).epsilon(1e-14));
  CHECK(f.elastic.x == doctest::Approx(0.0));
  CHECK(f.viscous.x == doctest::Approx(p.viscosity * 0.01 * L * p.depth / h).epsilon(1e-14));
  CHECK(f.dissipated == doctest::Approx(p.viscosity * 1e-4 * L * p.depth / h).epsilon(1e-14));
}

TEST_CASE("segments offset by half a segment overlap by L/2") {
  const auto g = segment_geometry({0, 0}, {L, 0}, {1.5 * L, h}, {0.5 * L, h});
  CHECK(g.distance == doctest::Approx(h).epsilon(1e-14));
  CHECK(g.overlap == doctest::Approx(0.5 * L).epsilon(1e-14));
  CHECK(g.lever_a == doctest::Approx(0.75));  // overlap [L/2, L] on a
  CHECK(g.lever_b == doctest::Approx(0.75));  // overlap [L/2, L] from b's first node at 1.5L
}

TEST_CASE("skewed segments: overlap is the mean of the two clipped projections") {
  const double theta = 0.05;
  const double lb = L / std::cos(theta);
  // b runs from (0, h) up at angle theta to x = L, reversed so the bubbles face each other.
  const Vec2 b0{L, h + L * std::tan(theta)}, b1{0, h};
  const auto g = segment_geometry({0, 0}, {L, 0}, b0, b1);
  CHECK(g.distance == doctest::Approx(h).epsilon(1e-13));
  // b onto a: [0, L]; a onto b: from b1's foot (clipped at 0) to L cos(theta) - h sin(theta).
  const double expected = 0.5 * (L + (L * std::cos(theta) - h * std::sin(theta)));
  CHECK(g.overlap == doctest::Approx(expected).epsilon(1e-12));
  CHECK(lb > L);
}

TEST_CASE("touching at a corner or end-on: zero overlap and no force") {
  const auto corner = segment_geometry({0, 0}, {L, 0}, {L, h}, {2 * L, h + L});
  CHECK(corner.distance == doctest::Approx(h).epsilon(1e-13));
  CHECK(corner.overlap == doctest::Approx(0.0).scale(L));
  CHECK_FALSE(contact_force(corner, {0, 0}, {1, 0}, seed()).active);
  // End point facing the middle of a segment, perpendicular: the closest points are the end
  // point and its foot, and by the spec's projection rule the overlap is zero.
  const auto tee = segment_geometry({0, 0}, {L, 0}, {0.5 * L, h}, {0.5 * L, h + L});
  CHECK(tee.distance == doctest::Approx(h).epsilon(1e-13));
  CHECK(tee.point_a.x == doctest::Approx(0.5 * L));
  CHECK(tee.point_a.y == doctest::Approx(0.0));
  CHECK(tee.overlap == doctest::Approx(0.0).scale(L));
  // Tilted at 45 degrees with an end over the middle: b projects onto a as [L/2, L], length
  // L/2; a projects onto b from a1's foot to b's end at (L/2, h): L/2 cos45 - h sin45.
  const double s = std::sqrt(0.5);
  const auto tilt = segment_geometry({0, 0}, {L, 0}, {0.5 * L + L * s, h + L * s}, {0.5 * L, h});
  const double on_b = 0.5 * L * s - h * s;
  CHECK(tilt.overlap == doctest::Approx(0.5 * (0.5 * L + on_b)).epsilon(1e-12));
}

TEST_CASE("crossing segments are reported and never forced silently") {
  const auto g = segment_geometry({0, 0}, {L, 0}, {0.5 * L, -h}, {0.5 * L, h});
  CHECK(g.crossing);
  CHECK_FALSE(contact_force(g, {0, 0}, {1, 0}, seed()).active);
  CHECK(segment_distance({0, 0}, {L, 0}, {0.5 * L, -h}, {0.5 * L, h}) == 0);
  const auto w = wall_geometry({0, 1e-6}, {L, -1e-6}, 0.0, 1.0);
  CHECK(w.crossing);
}

TEST_CASE("wall kernel: nearer end point and projected length and wall normal") {
  const auto g = wall_geometry({0, 7e-6}, {L, 9e-6}, 0.0, 1.0);
  CHECK(g.distance == doctest::Approx(7e-6));
  CHECK(g.overlap == doctest::Approx(L));
  CHECK(g.normal.y == doctest::Approx(-1.0));
  const auto top = wall_geometry({L, 1e-3 - 8e-6}, {0, 1e-3 - 5e-6}, 1e-3, -1.0);
  CHECK(top.distance == doctest::Approx(5e-6).epsilon(1e-9));
  CHECK(top.normal.y == doctest::Approx(1.0));
  const ContactParams p = seed();
  const auto f = contact_force(g, {0, 0}, {0.5, 0}, p);  // wall moving at 0.5 m/s
  CHECK(f.elastic.y == doctest::Approx(p.k_e * L * p.depth * (1 - 0.7)).epsilon(1e-12));
  CHECK(f.viscous.x == doctest::Approx(p.viscosity * 0.5 * L * p.depth / 7e-6).epsilon(1e-12));
}

TEST_CASE("random pairs: swapping a and b mirrors the result - forces sum to zero - dissipation >= 0") {
  std::uint64_t rng = 42;
  auto u = [&](double lo, double hi) { return lo + (hi - lo) * next_uniform(rng); };
  int active = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const Vec2 a0{0, 0}, a1{u(1e-4, 2e-4), u(-3e-5, 3e-5)};
    const Vec2 b0{u(-5e-5, 2.5e-4), u(1e-6, 2.5e-5)}, b1{b0.x + u(-2e-4, 2e-4), b0.y + u(-2e-5, 2e-5)};
    Vec2 v[4];
    for (auto& x : v) x = {u(-1, 1), u(-1, 1)};
    for (bool lever : {false, true}) {
      ContactParams p = seed();
      p.lever = lever;
      const auto r = segment_pair(a0, a1, b0, b1, v[0], v[1], v[2], v[3], p);
      const auto s = segment_pair(b0, b1, a0, a1, v[2], v[3], v[0], v[1], p);
      if (r.geometry.crossing) {
        CHECK(s.geometry.crossing);
        continue;
      }
      CHECK(s.geometry.distance == doctest::Approx(r.geometry.distance).epsilon(1e-12));
      CHECK(s.geometry.overlap == doctest::Approx(r.geometry.overlap).epsilon(1e-12).scale(1e-4));
      if (!r.force.active) continue;
      ++active;
      const double scale = std::hypot(r.on_a0.x, r.on_a0.y) + std::hypot(r.on_a1.x, r.on_a1.y) + 1e-30;
      CHECK(s.on_b0.x == doctest::Approx(r.on_a0.x).scale(scale).epsilon(1e-9));
      CHECK(s.on_b1.y == doctest::Approx(r.on_a1.y).scale(scale).epsilon(1e-9));
      CHECK(s.on_a0.x == doctest::Approx(r.on_b0.x).scale(scale).epsilon(1e-9));
      const double sum_x = r.on_a0.x + r.on_a1.x + r.on_b0.x + r.on_b1.x;
      const double sum_y = r.on_a0.y + r.on_a1.y + r.on_b0.y + r.on_b1.y;
      CHECK(std::abs(sum_x) <= 1e-15 * scale);
      CHECK(std::abs(sum_y) <= 1e-15 * scale);
      CHECK(r.force.dissipated >= 0);
      if (!lever) {
        // Equal split: the power the viscous part takes out of the four nodes is exactly
        // mu l_con dz |v_a - v_b|^2 / l_int.
        const Vec2 fv = r.force.viscous;
        const double power = -(fv.x * 0.5 * (v[0].x + v[1].x) + fv.y * 0.5 * (v[0].y + v[1].y) -
                               fv.x * 0.5 * (v[2].x + v[3].x) - fv.y * 0.5 * (v[2].y + v[3].y));
        CHECK(power == doctest::Approx(r.force.dissipated).epsilon(1e-10));
        CHECK(power >= 0);
      }
    }
  }
  CHECK(active > 200);  // the sample really exercises the force laws
}

TEST_CASE("force-loop kernel agrees with the reference kernel on random pairs in double and float") {
  // pair_kernel (forces/PairKernel.h) shares products between the tests that segment_pair
  // does one by one; the two are written independently, so agreement on random pairs (every
  // split and viscous mode) checks both.
  // Double, pairs within 1 mm of the origin: the two differ by the order of operations, and for
  // thin films by rounding in l̂ (the reference forms closest points in absolute coordinates):
  // bound 1e-11 of the largest node force + 1e-17 m / l (measured: 0.33 of it). Far from the origin the
  // reference's own rounding, eps |x| = 1e-17 m, is amplified where (1 - l/d_e) or the
  // tangential velocity are small, so it is no reference there.
  // Float against the double kernel at box-sized positions: the geometry is taken relative to
  // a0 in double, then rounded: 6e-8 x 2e-4 m = 1.2e-11 m in a film of >= 1 um is 1.2e-5 of
  // the viscous 1/l, more where (1 - l/d_e) is small (measured max 8.2e-5 of the largest node
  // force; bound 3e-4).
  std::uint64_t rng = 7;
  auto u = [&](double lo, double hi) { return lo + (hi - lo) * next_uniform(rng); };
  int active = 0, crossing = 0;
  double worst_double = 0, worst_float = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const Vec2 r1{u(1e-4, 2e-4), u(-3e-5, 3e-5)}, r2{u(-5e-5, 2.5e-4), u(-5e-6, 2.5e-5)};
    const Vec2 r3{r2.x + u(-2e-4, 2e-4), r2.y + u(-2e-5, 2e-5)};
    const Vec2 near{u(0, 1e-3), u(0, 1e-3)}, far{u(0, 0.047), u(0, 0.017)};
    auto at = [](Vec2 o, Vec2 r) { return Vec2{o.x + r.x, o.y + r.y}; };
    const Vec2 a0 = near, a1 = at(near, r1), b0 = at(near, r2), b1 = at(near, r3);
    Vec2 v[4];
    for (auto& x : v) x = {u(-1, 1), u(-1, 1)};
    const Vec2 va{0.5 * (v[0].x + v[1].x), 0.5 * (v[0].y + v[1].y)};
    const Vec2 vb{0.5 * (v[2].x + v[3].x), 0.5 * (v[2].y + v[3].y)};
    for (int mode = 0; mode < 4; ++mode) {
      ContactParams p = seed();
      p.lever = mode == 1;
      p.closest = mode == 2;
      p.tangential = mode == 3;
      const auto r = segment_pair(a0, a1, b0, b1, v[0], v[1], v[2], v[3], p);
      PairForce fd;
      const PairOutcome od = pair_kernel<double, Eq4Law>(a0, a1, b0, b1, va, vb, p, fd);
      if (r.geometry.crossing) {
        CHECK(od == PairOutcome::crossing);
        ++crossing;
        continue;
      }
      CHECK((od == PairOutcome::active) == r.force.active);
      if (!r.force.active) continue;
      ++active;
      auto nodes = [](const PairForce& f) {
        return std::array<double, 8>{f.fx[0], f.fy[0], f.fx[1], f.fy[1], f.fx[2], f.fy[2], f.fx[3], f.fy[3]};
      };
      auto difference = [](const std::array<double, 8>& x, const std::array<double, 8>& y) {
        double d = 0, scale = 0;
        for (int k = 0; k < 8; ++k) d = std::max(d, std::abs(x[k] - y[k])), scale = std::max(scale, std::abs(y[k]));
        return d / scale;
      };
      const std::array<double, 8> ref{r.on_a0.x, r.on_a0.y, r.on_a1.x, r.on_a1.y,
                                      r.on_b0.x, r.on_b0.y, r.on_b1.x, r.on_b1.y};
      const double allowed = 1e-11 + 1e-17 / r.geometry.distance;
      worst_double = std::max(worst_double, difference(nodes(fd), ref) / allowed);
      CHECK(fd.distance == doctest::Approx(r.geometry.distance).epsilon(1e-12));
      CHECK(fd.dissipated == doctest::Approx(r.force.dissipated).epsilon(1e-11));
      if (r.geometry.distance < 1e-6) continue;  // float's bound above assumes l >= 1 um
      PairForce gd, gf;
      const Vec2 c0 = far, c1 = at(far, r1), c2 = at(far, r2), c3 = at(far, r3);
      const PairOutcome o_double = pair_kernel<double, Eq4Law>(c0, c1, c2, c3, va, vb, p, gd);
      const PairOutcome o_float = pair_kernel<float, Eq4Law>(c0, c1, c2, c3, va, vb, p, gf);
      CHECK(o_float == o_double);
      if (o_float == PairOutcome::active && o_double == PairOutcome::active)
        worst_float = std::max(worst_float, difference(nodes(gf), nodes(gd)));
    }
  }
  MESSAGE("kernel against reference: double ", worst_double, " of its bound, float ", worst_float,
          " of the force scale");
  CHECK(worst_double <= 1);
  CHECK(worst_float < 3e-4);
  CHECK(active > 1000);
  CHECK(crossing > 10);
}

TEST_CASE("gradient elastic law is minus the gradient of the film energy by finite differences") {
  // elastic_law "gradient": the node forces must be -dU/dx of U = k_e dz d_e l_con (1-l/d_e)^2/2
  // with l and l_con from the reference kernel (segment_geometry), differentiated numerically
  // (central differences, step 1e-10 m). U is only piecewise smooth (clipping, switching
  // closest pairs): a sample is used where steps of 1e-10 and 2e-10 m agree to 1e-6, so that the
  // difference quotient is trustworthy there; bound 1e-5 of the largest node force (measured:
  // 2e-10). Eq. 4 alone (law "eq4", closest split) is off by up to the whole force on the same
  // pairs (measured 1.02), which is the point.
  std::uint64_t rng = 11;
  auto u = [&](double lo, double hi) { return lo + (hi - lo) * next_uniform(rng); };
  ContactParams p = seed();
  p.viscosity = 0;
  const auto energy = [&](const Vec2* n) {
    const auto g = segment_geometry(n[0], n[1], n[2], n[3]);
    if (g.crossing || g.distance >= p.d_e || g.overlap <= 0) return 0.0;
    const double q = 1 - g.distance / p.d_e;
    return 0.5 * p.k_e * p.depth * p.d_e * g.overlap * q * q;
  };
  int used = 0;
  double worst_gradient = 0, worst_eq4 = 0;
  for (int trial = 0; trial < 3000 && used < 300; ++trial) {
    Vec2 n[4] = {{0, 0}, {u(1e-4, 2e-4), u(-2e-5, 2e-5)}, {u(-5e-5, 2.5e-4), u(1e-6, 1e-5)}, {0, 0}};
    n[3] = {n[2].x - u(0.5e-4, 2e-4), n[2].y + u(-1e-5, 1e-5)};  // b runs back over a
    if (energy(n) <= 0) continue;
    std::array<double, 8> numeric{}, numeric2{};
    for (int k = 0; k < 8; ++k) {
      for (double h : {1e-10, 2e-10}) {
        Vec2 plus[4], minus[4];
        std::copy(n, n + 4, plus), std::copy(n, n + 4, minus);
        (k % 2 ? plus[k / 2].y : plus[k / 2].x) += h;
        (k % 2 ? minus[k / 2].y : minus[k / 2].x) -= h;
        (h < 1.5e-10 ? numeric : numeric2)[k] = -(energy(plus) - energy(minus)) / (2 * h);
      }
    }
    double scale = 0, spread = 0;
    for (int k = 0; k < 8; ++k) scale = std::max(scale, std::abs(numeric[k]));
    for (int k = 0; k < 8; ++k) spread = std::max(spread, std::abs(numeric[k] - numeric2[k]));
    if (scale == 0 || spread > 1e-6 * scale) continue;
    ++used;
    for (int law = 0; law < 2; ++law) {
      ContactParams q = p;
      q.closest = law == 0;  // Eq. 4 with the closest-point split: its best chance
      PairForce f;
      const PairOutcome o = law == 1 ? pair_kernel<double, GradientLaw>(n[0], n[1], n[2], n[3], {0, 0}, {0, 0}, q, f)
                                     : pair_kernel<double, Eq4Law>(n[0], n[1], n[2], n[3], {0, 0}, {0, 0}, q, f);
      REQUIRE(o == PairOutcome::active);
      double err = 0;
      for (int k = 0; k < 8; ++k) err = std::max(err, std::abs((k % 2 ? f.fy[k / 2] : f.fx[k / 2]) - numeric[k]));
      (law == 1 ? worst_gradient : worst_eq4) = std::max(law == 1 ? worst_gradient : worst_eq4, err / scale);
    }
  }
  MESSAGE("gradient law: ", worst_gradient, ", Eq. 4: ", worst_eq4, " of the largest node force over ", used, " pairs");
  CHECK(used >= 100);
  CHECK(worst_gradient < 1e-5);
  CHECK(worst_eq4 > 1e-3);
}

TEST_CASE("the wall law of the engine equals the reference kernel on random segments") {
  // forces/laws/WallSegmentLaw.h against wall_geometry + contact_force (tests/ReferenceKernel.cc):
  // the same formulas, so equal to round-off (bound 1e-12 relative).
  std::uint64_t rng = 5;
  auto u = [&](double lo, double hi) { return lo + (hi - lo) * next_uniform(rng); };
  for (bool tangential : {false, true}) {
    ContactParams p = seed();
    p.tangential = tangential;
    int active = 0;
    for (int trial = 0; trial < 500; ++trial) {
      const double wall_y = u(-1e-3, 1e-3), normal_y = trial % 2 ? 1.0 : -1.0;
      const Vec2 a0{u(0, 1e-3), wall_y + normal_y * u(1e-7, 2.5e-5)};
      const Vec2 a1{a0.x + u(-2e-4, 2e-4), wall_y + normal_y * u(1e-7, 2.5e-5)};
      const Vec2 va{u(-1, 1), u(-1, 1)}, vw{u(-1, 1), 0};
      const ContactForce ref = contact_force(wall_geometry(a0, a1, wall_y, normal_y), va, vw, p);
      const WallSegmentForce f = wall_segment_law((a0.y - wall_y) * normal_y, (a1.y - wall_y) * normal_y,
                                                  std::abs(a1.x - a0.x), normal_y, va, vw, p);
      REQUIRE(f.active == ref.active);
      if (!f.active) continue;
      ++active;
      const double scale = std::abs(ref.elastic.y) + std::abs(ref.viscous.x) + std::abs(ref.viscous.y);
      CHECK(std::abs(f.elastic.y() - ref.elastic.y) <= 1e-12 * scale);
      CHECK(std::abs(f.viscous.x() - ref.viscous.x) <= 1e-12 * scale);
      CHECK(std::abs(f.viscous.y() - ref.viscous.y) <= 1e-12 * scale);
      CHECK(f.dissipated == doctest::Approx(ref.dissipated).epsilon(1e-12));
    }
    CHECK(active > 100);
  }
}
