// Bubble forces against exact results: the regular polygon's force balance (Laplace's law for an
// N-gon), the ideal-gas area, relaxation of an ellipse, and the symmetries of Eq. 1 and Eq. 2.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "engine/Geometry.h"
#include "engine/Registry.h"
#include "forces/RingSums.h"
#include "tests/Helpers.h"

using namespace dysmal;

namespace {
const double pi = std::acos(-1.0);

// Mean distance of the nodes from the centroid of bubble 0.
double mean_circumradius(const State& s) {
  const Vec2 c = bubble_centroid(s, 0);
  double r = 0;
  for (int k = 0; k < s.bubbles.count[0]; ++k) r += std::hypot(s.nodes.x[k] - c.x, s.nodes.y[k] - c.y);
  return r / s.bubbles.count[0];
}

// Circumradius of the regular N-gon in equilibrium, solved independently of the engine:
// p_in(R) A(R) dz = w with p_in = p_out + sigma / (R cos(pi/N)) and A = N/2 R^2 sin(2 pi/N).
double equilibrium_circumradius(int n, double sigma, double p_out, double dz, double w) {
  auto g = [&](double r) {
    return (p_out + sigma / (r * std::cos(pi / n))) * 0.5 * n * r * r * std::sin(2 * pi / n) * dz - w;
  };
  double lo = 0.5e-3, hi = 2e-3;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (g(mid) > 0 ? hi : lo) = mid;
  }
  return 0.5 * (lo + hi);
}

LoadedPipeline relaxing_bubble(int nodes, double start_radius, double aspect, double damping) {
  json c = testing::single_bubble(nodes, start_radius, aspect);
  c["scene"]["bubbles"][0]["nominal_radius"] = 1e-3;
  c["forces"].push_back({{"type", "node_damping"}, {"rate", damping}});
  return testing::load(c);
}
}  // namespace

TEST_CASE("regular N-gon relaxes to the polygon's Laplace pressure and the ideal-gas area") {
  for (int n : {10, 40, 100}) {
    CAPTURE(n);
    // Start 2 % too small: the breathing mode (omega ~ 1.4e5 1/s) is damped at 1e5 1/s.
    auto lp = relaxing_bubble(n, 0.98e-3, 1.0, 1e5);
    Simulation& sim = *lp.sim;
    sim.start();
    sim.run_steps(4000);
    const State& s = sim.state;
    const double rc = mean_circumradius(s);
    const double area = bubble_area(s, 0);
    const double dz = s.box.depth, sigma = s.materials.surface_tension, p_out = s.materials.p_out;
    const double dp = s.bubbles.gas_constant[0] / (area * dz) - p_out;
    const double dp_exact = sigma / (rc * std::cos(pi / n));
    // The residual after 4 ms of damping is below 1e-9 of the pressure jump (measured ~1e-12);
    // round-off in p_in - p_out (p_out = 1e5 Pa, eps ~ 1e-11 Pa against 14 Pa) is ~1e-12.
    CHECK(dp == doctest::Approx(dp_exact).epsilon(1e-8));
    const double r_exact =
        equilibrium_circumradius(n, sigma, p_out, dz, s.bubbles.gas_constant[0]);
    CHECK(rc == doctest::Approx(r_exact).epsilon(1e-10));
    const double area_exact = 0.5 * n * r_exact * r_exact * std::sin(2 * pi / n);
    CHECK(area == doctest::Approx(area_exact).epsilon(1e-10));
    MESSAGE("N = " << n << ": area / nominal pi R^2 - 1 = " << area / (pi * 1e-6) - 1
                   << ", dp / (sigma/R) - 1 = " << dp / (sigma / 1e-3) - 1);
  }
}

TEST_CASE("an elliptical bubble relaxes to a circle - its energy decreases - area is kept") {
  auto lp = relaxing_bubble(40, 1e-3, 1.5, 3e3);
  Simulation& sim = *lp.sim;
  sim.start();
  auto energy = [&] {
    double e = kinetic_energy(sim.state);
    for (const auto& f : sim.forces)
      if (!std::isnan(f->potential_energy(sim.state))) e += f->potential_energy(sim.state);
    return e;
  };
  const double e0 = energy();
  double previous = e0, worst_rise = 0;
  for (int block = 0; block < 400; ++block) {
    sim.run_steps(100);
    const double e = energy();
    worst_rise = std::max(worst_rise, e - previous);
    previous = e;
  }
  const auto ellipse = bubble_ellipse(sim.state, 0);
  CHECK(ellipse.semi_major / ellipse.semi_minor - 1 < 1e-6);
  CHECK(previous < e0);
  // The l_k/l_av factor of Eq. 1 makes the surface term conservative only to second order in the
  // segment-length spread (docs/model.md); allow rises of 1e-6 of the energy released.
  CHECK(worst_rise <= 1e-6 * (e0 - previous));
  const double area = bubble_area(sim.state, 0);
  const int n = 40;
  const double rc = mean_circumradius(sim.state);
  const double r_exact = equilibrium_circumradius(n, 0.014, 1e5, 2e-3, sim.state.bubbles.gas_constant[0]);
  CHECK(rc == doctest::Approx(r_exact).epsilon(1e-7));
  CHECK(area == doctest::Approx(0.5 * n * r_exact * r_exact * std::sin(2 * pi / n)).epsilon(1e-7));
}

namespace {
// A deliberately irregular bubble: an ellipse with radial noise.
State irregular_bubble() {
  State s;
  std::vector<Vec2> ring;
  const int n = 23;
  for (int k = 0; k < n; ++k) {
    const double t = 2 * pi * k / n;
    const double r = 1e-3 * (1 + 0.1 * std::sin(3 * t) + 0.05 * std::cos(7 * t + 1));
    ring.push_back({2e-3 + 1.3 * r * std::cos(t), -1e-3 + r * std::sin(t)});
  }
  s.add_bubble(ring, {}, 1e-3, 6.3e-4);
  s.update_masses();
  return s;
}

std::vector<Vec2> bubble_forces(State s) {
  json none = json::object();
  Params p(none, "", nullptr);
  ThreadPool pool(1);
  const BuildContext with_pool{s, &pool};
  auto tension = force_registry().create("surface_tension", p, with_pool);
  auto pressure = force_registry().create("ideal_gas_pressure", p, with_pool);
  s.clear_forces();
  tension->compute(s);
  pressure->compute(s);
  std::vector<Vec2> f;
  for (std::size_t i = 0; i < s.node_count(); ++i) f.push_back({s.nodes.fx[i], s.nodes.fy[i]});
  return f;
}
}  // namespace

TEST_CASE("bubble forces: translation invariance and rotation covariance and zero sum") {
  const State s = irregular_bubble();
  const auto f = bubble_forces(s);
  double scale = 0, sum_x = 0, sum_y = 0;
  for (const auto& v : f) scale = std::max(scale, std::hypot(v.x, v.y)), sum_x += v.x, sum_y += v.y;
  // Zero sum: every term of Eq. 1 and Eq. 2 comes in telescoping pairs; left is round-off.
  CHECK(std::abs(sum_x) < 1e-12 * scale * f.size());
  CHECK(std::abs(sum_y) < 1e-12 * scale * f.size());

  State moved = s;
  for (std::size_t i = 0; i < moved.node_count(); ++i) moved.nodes.x[i] += 0.01, moved.nodes.y[i] -= 0.02;
  const auto fm = bubble_forces(moved);
  // Positions near 2e-2 m carry ~4e-18 m of round-off against segment lengths ~3e-4 m.
  for (std::size_t i = 0; i < f.size(); ++i) {
    CHECK(fm[i].x == doctest::Approx(f[i].x).epsilon(1e-9).scale(scale));
    CHECK(fm[i].y == doctest::Approx(f[i].y).epsilon(1e-9).scale(scale));
  }

  const double angle = 0.7, c = std::cos(angle), sn = std::sin(angle);
  State turned = s;
  for (std::size_t i = 0; i < turned.node_count(); ++i) {
    const double x = s.nodes.x[i], y = s.nodes.y[i];
    turned.nodes.x[i] = c * x - sn * y;
    turned.nodes.y[i] = sn * x + c * y;
  }
  const auto ft = bubble_forces(turned);
  for (std::size_t i = 0; i < f.size(); ++i) {
    CHECK(ft[i].x == doctest::Approx(c * f[i].x - sn * f[i].y).epsilon(1e-9).scale(scale));
    CHECK(ft[i].y == doctest::Approx(sn * f[i].x + c * f[i].y).epsilon(1e-9).scale(scale));
  }
}

TEST_CASE("pressure force is minus the gradient of its potential (finite differences)") {
  State s = irregular_bubble();
  json none = json::object();
  Params p(none, "", nullptr);
  ThreadPool pool(1);
  auto pressure = force_registry().create("ideal_gas_pressure", p, BuildContext{s, &pool});
  s.clear_forces();
  pressure->compute(s);
  const double h = 1e-9;  // central differences: truncation ~h^2 U''' , round-off ~eps U / h
  for (int k : {0, 5, 17}) {
    State sp = s, sm = s;
    sp.nodes.x[k] += h;
    sm.nodes.x[k] -= h;
    const double gx = (pressure->potential_energy(sp) - pressure->potential_energy(sm)) / (2 * h);
    sp = s, sm = s;
    sp.nodes.y[k] += h;
    sm.nodes.y[k] -= h;
    const double gy = (pressure->potential_energy(sp) - pressure->potential_energy(sm)) / (2 * h);
    CHECK(-gx == doctest::Approx(s.nodes.fx[k]).epsilon(1e-5));
    CHECK(-gy == doctest::Approx(s.nodes.fy[k]).epsilon(1e-5));
  }
}

TEST_CASE("lane_sum: within the rounding bound of the exact sum, for every ring length") {
  // A sum of n terms in any order errs by at most (n - 1) eps sum|v| (Higham, Accuracy and
  // Stability of Numerical Algorithms, 2nd ed., eq. 4.4). The reference sum is taken in long
  // double, whose own error (2^-64 relative per addition) is 2^-11 of that bound.
  std::uint64_t seed = 12345;
  auto next = [&] {
    seed = seed * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(static_cast<std::int64_t>(seed >> 24) % (1 << 30)) / (1 << 30);
  };
  for (int n = 1; n <= 70; ++n) {
    std::vector<double> v(n);
    long double exact = 0, abs_sum = 0;
    for (double& x : v) x = 1e-3 * (next() - 0.5), exact += x, abs_sum += std::fabs(x);
    const double got = lane_sum(n, v.data());
    const double bound = (n - 1) * std::numeric_limits<double>::epsilon() * double(abs_sum);
    CHECK(std::fabs(got - double(exact)) <= bound + 1e-300);
  }
  // Every term counted once: ones sum to n exactly.
  for (int n = 1; n <= 70; ++n) {
    std::vector<double> ones(n, 1.0);
    CHECK(lane_sum(n, ones.data()) == n);
  }
}

namespace {
// Five deformed bubbles of 7 to 41 nodes, moving, with uneven material, on `threads` threads:
// `forces` as listed, the materials' masses "current".
LoadedPipeline ring_scene(const json& forces, int threads) {
  json c = testing::single_bubble(8);
  c["scene"]["bubbles"] = json::array();
  const int nodes[] = {7, 16, 40, 41, 23};
  for (int b = 0; b < 5; ++b)
    c["scene"]["bubbles"].push_back({{"center", {3e-3 * b, 0.4e-3 * b}},
                                     {"radius", 1e-3},
                                     {"nodes", nodes[b]},
                                     {"aspect", 1.0 + 0.15 * b}});
  c["materials"] = {{"mass", "current"}};
  c["forces"] = forces;
  c["threads"] = threads;
  LoadedPipeline lp = testing::load(c);
  State& s = lp.sim->state;
  for (std::size_t i = 0; i < s.node_count(); ++i) {
    s.nodes.vx[i] = 0.01 * std::sin(0.7 * double(i)),
    s.nodes.vy[i] = 0.02 * std::cos(1.3 * double(i));
    s.nodes.segment_weight[i] = 1.0 + 0.2 * std::sin(2.1 * double(i));
    s.nodes.mass[i] = -1;  // remade by the force evaluation
  }
  return lp;
}
}  // namespace

TEST_CASE("ring-wise forces evaluated in one pass give the bits of each force on its own") {
  // The run loop evaluates a run of ring-wise forces (tension, pressure) in one pass over the
  // bubbles, clearing each ring's forces and remaking its masses just before (evaluate_rings).
  // Reference: the forces cleared, the masses remade, and each module's own evaluation one after
  // another. Fails if the pass clears a ring after a force has added to it, adds in another
  // order, or sums the tension's power in another order.
  for (int threads : {1, 2, 3}) {
    for (bool damping_first : {false, true}) {
      CAPTURE(threads);
      CAPTURE(damping_first);
      json forces = {{{"type", "surface_tension"}}, {{"type", "ideal_gas_pressure"}}};
      if (damping_first)
        forces.insert(forces.begin(), json{{"type", "node_damping"}, {"rate", 1e3}});
      LoadedPipeline fused = ring_scene(forces, threads), apart = ring_scene(forces, threads);
      fused.sim->compute_forces();
      State& s = apart.sim->state;
      std::fill(s.nodes.fx.begin(), s.nodes.fx.end(), 0.0);
      std::fill(s.nodes.fy.begin(), s.nodes.fy.end(), 0.0);
      s.update_masses();
      for (auto& f : apart.sim->forces) f->compute(s);
      const State& t = fused.sim->state;
      int differ = 0;
      for (std::size_t i = 0; i < s.node_count(); ++i)
        differ += !testing::same_bits(t.nodes.fx[i], s.nodes.fx[i]) ||
                  !testing::same_bits(t.nodes.fy[i], s.nodes.fy[i]) ||
                  !testing::same_bits(t.nodes.mass[i], s.nodes.mass[i]);
      CHECK(differ == 0);
      CHECK(t.nodes.mass[0] > 0);
      const Force* a = testing::module_of(*fused.sim, "surface_tension");
      const Force* b = testing::module_of(*apart.sim, "surface_tension");
      CHECK(a->nonconservative_power() != 0);
      CHECK(testing::same_bits(a->nonconservative_power(), b->nonconservative_power()));
    }
  }
}
