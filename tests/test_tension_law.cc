// Spec 4c: the bounded tension law on hand-made outlines (bounds at N dm = 0.1 and 10, agreement
// with version 2's stretch law to fifth order for small unevenness), and the tension's
// non-conservative power against a finite difference of the surface energy.
#include <doctest/doctest.h>

#include <cmath>
#include <random>

#include "Helpers.h"
#include "engine/Geometry.h"

using namespace dysmal;
using testing::load;
using testing::module_of;

namespace {

// One bubble of `nodes` nodes with segment 0's material weight set to `weight` (the others
// share the rest, so the weights average 1); the tension module alone, law as given.
struct Ring {
  LoadedPipeline lp;
  Force* tension = nullptr;
};
Ring make_ring(const json& law, int nodes, double weight) {
  json c = testing::single_bubble(nodes);
  c["forces"] = json::array({law});
  c["forces"][0]["type"] = "surface_tension";
  Ring r{load(c)};
  State& s = r.lp.sim->state;
  const double rest = (nodes - weight) / (nodes - 1);
  for (int k = 0; k < nodes; ++k) s.nodes.segment_weight[k] = k == 0 ? weight : rest;
  r.tension = module_of(*r.lp.sim, "surface_tension");
  return r;
}

// The tension of segment 0 over sigma dz, read off node 0's force +T_0 t_0 - T_{n-1} t_{n-1}:
// its component along the normal of segment n-1 is T_0 (t_0 . n_{n-1}), free of T_{n-1}.
double tension_of_segment0(Ring& r, double sigma_dz) {
  State& s = r.lp.sim->state;
  s.clear_forces();
  r.tension->compute(s);
  const int n = int(s.node_count());
  const double t0x = s.nodes.x[1] - s.nodes.x[0], t0y = s.nodes.y[1] - s.nodes.y[0];
  const double l0 = std::hypot(t0x, t0y);
  const double tpx = s.nodes.x[0] - s.nodes.x[n - 1], tpy = s.nodes.y[0] - s.nodes.y[n - 1];
  const double lp = std::hypot(tpx, tpy);
  const double nx = -tpy / lp, ny = tpx / lp;
  const double fn = s.nodes.fx[0] * nx + s.nodes.fy[0] * ny;
  const double tn = (t0x * nx + t0y * ny) / l0;
  return fn / tn / sigma_dz;
}

}  // namespace

TEST_CASE(
    "bounded tension: a segment holding 10 or 0.1 times its material stays within the bounds") {
  const double sigma_dz = 0.014 * 2e-3;
  for (double weight : {10.0, 0.1}) {
    CAPTURE(weight);
    // Version 2's stretch law: T = sigma dz / (N dm) on a regular ring, so 0.1 and 10 exactly
    // (the independent check that the read-off works).
    Ring stretch = make_ring({{"law", "stretch"}}, 40, weight);
    CHECK(tension_of_segment0(stretch, sigma_dz) == doctest::Approx(1 / weight).epsilon(1e-9));
    // On a regular ring l_k N / P = 1, so both bounded forms give g(1 / (N dm)):
    // g = 1 + u / (1 + (u / a)^4)^(1/4), u = 1 / (N dm) - 1; floor 0.5, cap 3: at N dm = 10,
    // a = 0.5: 0.5011; at N dm = 0.1, a = 2: 2.9987.
    for (const char* law : {"bounded", "bounded_material"}) {
      CAPTURE(std::string(law));
      Ring bounded = make_ring({{"law", law}, {"floor", 0.5}, {"cap", 3.0}}, 40, weight);
      const double t = tension_of_segment0(bounded, sigma_dz);
      const double u = 1 / weight - 1, a = u < 0 ? 0.5 : 2.0;
      CHECK(t == doctest::Approx(1 + u / std::pow(1 + std::pow(u / a, 4), 0.25)).epsilon(1e-9));
      CHECK(t > 0.5);
      CHECK(t < 3.0);
    }
  }
}

TEST_CASE("bounded tension: equals the stretch law to fifth order in the unevenness") {
  // Weights 1 + e on segment 0: g(s) - s = -u^5 / (4 a^4) + O(u^9) with u = s - 1 (here
  // u = 1 / (1 + e) - 1, a = 1 - floor = 0.5), so the difference of the two laws' tensions is
  // that leading term to 5/8 (u / a)^4 <= 0.2 % of itself here, and falls as u^5 (32-fold
  // when u halves).
  const double sigma_dz = 0.014 * 2e-3;
  for (const char* law : {"bounded", "bounded_material"}) {
    CAPTURE(std::string(law));
    double last = 0, last_u = 0;
    for (double e : {0.16, 0.08, 0.04}) {
      CAPTURE(e);
      Ring stretch = make_ring({{"law", "stretch"}}, 40, 1 + e);
      Ring bounded = make_ring({{"law", law}, {"floor", 0.5}}, 40, 1 + e);
      const double ts = tension_of_segment0(stretch, sigma_dz),
                   tb = tension_of_segment0(bounded, sigma_dz);
      const double u = ts - 1;
      const double diff = tb - ts;
      CHECK(diff == doctest::Approx(-std::pow(u, 5) / (4 * std::pow(0.5, 4))).epsilon(0.005));
      if (last != 0) CHECK(last / diff == doctest::Approx(std::pow(last_u / u, 5)).epsilon(0.01));
      last = diff, last_u = u;
    }
  }
}

TEST_CASE(
    "tension's non-conservative power: sum F.v + sigma dz dP/dt, the latter by finite "
    "differences") {
  // An uneven outline (random node jitter, random weights) with random velocities. The module's
  // power against sum F.v (its own forces) plus sigma dz times a central difference of the
  // perimeter along the velocities (step h = 2e-9 s: truncation O(h^2 v^3 / l^2) ~ 1e-17 W,
  // rounding ~ eps P sigma dz / h ~ 1e-14 W, against the bound 5.6e-13 W). The
  // constant law (the gradient of sigma dz P) reports 0; the stretch and bounded laws do not.
  const double sigma_dz = 0.014 * 2e-3;
  for (const char* law : {"stretch", "bounded", "constant"}) {
    CAPTURE(std::string(law));
    Ring r = make_ring({{"law", law}}, 40, 1.0);
    State& s = r.lp.sim->state;
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(-1, 1);
    double sum = 0;
    for (std::size_t i = 0; i < s.node_count(); ++i) {
      s.nodes.x[i] += 2e-5 * u(rng), s.nodes.y[i] += 2e-5 * u(rng);
      s.nodes.vx[i] = 0.5 * u(rng), s.nodes.vy[i] = 0.5 * u(rng);
      s.nodes.segment_weight[i] = 1 + 0.5 * u(rng), sum += s.nodes.segment_weight[i];
    }
    for (double& w : s.nodes.segment_weight) w *= double(s.node_count()) / sum;
    s.clear_forces();
    r.tension->compute(s);
    double fv = 0;
    for (std::size_t i = 0; i < s.node_count(); ++i)
      fv += s.nodes.fx[i] * s.nodes.vx[i] + s.nodes.fy[i] * s.nodes.vy[i];
    const double h = 2e-9;
    State plus = s, minus = s;
    for (std::size_t i = 0; i < s.node_count(); ++i) {
      plus.nodes.x[i] += h * s.nodes.vx[i], plus.nodes.y[i] += h * s.nodes.vy[i];
      minus.nodes.x[i] -= h * s.nodes.vx[i], minus.nodes.y[i] -= h * s.nodes.vy[i];
    }
    const double dpdt = (bubble_perimeter(plus, 0) - bubble_perimeter(minus, 0)) / (2 * h);
    const double expected = fv + sigma_dz * dpdt;
    const double scale = sigma_dz * 0.5 * 40;  // tension times a typical rate of length change
    CHECK(std::abs(r.tension->nonconservative_power() - expected) < 1e-9 * scale);
    if (std::string(law) == "constant")
      CHECK(r.tension->nonconservative_power() == 0.0);
    else
      CHECK(std::abs(expected) > 1e-3 * scale);
    // stored_energy is sigma dz P whatever the law.
    CHECK(r.tension->stored_energy(s) ==
          doctest::Approx(sigma_dz * bubble_perimeter(s, 0)).epsilon(1e-12));
  }
}

TEST_CASE("surface_tension: law options are checked") {
  json c = testing::single_bubble(20);
  c["forces"][0] = {{"type", "surface_tension"}, {"law", "bounded"}, {"floor", 1.2}};
  CHECK(testing::load_error(c).find("floor") != std::string::npos);
  c["forces"][0] = {{"type", "surface_tension"}, {"law", "stretch"}, {"equalize", false}};
  CHECK(testing::load_error(c).find("equalize") != std::string::npos);
  c["forces"][0] = {{"type", "surface_tension"}, {"law", "elastic"}};
  CHECK(testing::load_error(c).find("law") != std::string::npos);
  c["forces"][0] = {{"type", "surface_tension"}, {"law", "stretch"}, {"cap", 2}};
  CHECK(testing::load_error(c).find("cap") != std::string::npos);  // unknown key for stretch
}
