// Shear observables against hand-built cases: nematic order of known orientations, the foam
// shear rate of a prescribed linear velocity field, the stress of a known wall force; and the
// foam generator's refusals.
#include <doctest/doctest.h>

#include <cmath>

#include "engine/Analysis.h"
#include "engine/FoamGenerator.h"
#include "engine/Geometry.h"
#include "engine/Registry.h"
#include "engine/Scene.h"
#include "tests/Helpers.h"

using namespace dysmal;

namespace {
const double pi = std::acos(-1.0);

json box_with_walls() {
  return {{"periodic_x", true}, {"length_x", 0.02}, {"walls", true}, {"height_y", 0.01}};
}

// Bubbles (aspect 2) at given centres and orientations and x-velocities, between walls.
LoadedPipeline bubbles_at(const std::vector<std::array<double, 4>>& list) {
  json bubbles = json::array();
  for (const auto& [x, y, angle, vx] : list)
    bubbles.push_back({{"center", {x, y}}, {"radius", 4e-4}, {"nodes", 60}, {"aspect", 2.0},
                       {"angle", angle}, {"velocity", {vx, 0.0}}});
  json c = testing::single_bubble(10);
  c["scene"] = {{"box", box_with_walls()}, {"bubbles", bubbles}};
  return testing::load(c);
}

std::unique_ptr<Observable> observable(const std::string& type, const State& s, json extra = json::object()) {
  extra["type"] = type;
  Params p(extra, "test", nullptr);
  ThreadPool* none = nullptr;
  return make_observable(p, BuildContext{s, none});
}

double result(const Observable& o, const std::string& key) {
  for (const auto& [k, v] : o.window_results())
    if (k == key) return v;
  return NAN;
}
}  // namespace

TEST_CASE("nematic order of bubbles at known orientations and computed by hand") {
  // Two bubbles at 0.3 rad, one at 0.3 + pi/4: <exp(2 i theta)> = e^{0.6 i} (2 + i)/3, so
  // S = sqrt(5)/3 and the mean angle is 0.3 + atan(1/2)/2.
  auto lp = bubbles_at({{{3e-3, 3e-3, 0.3, 0}}, {{7e-3, 3e-3, 0.3, 0}}, {{11e-3, 5e-3, 0.3 + pi / 4, 0}}});
  Simulation& sim = *lp.sim;
  std::vector<double> angles;
  for (int b = 0; b < 3; ++b) angles.push_back(bubble_ellipse(sim.state, b).orientation);
  const Nematic n = nematic_order(angles);
  CHECK(n.order == doctest::Approx(std::sqrt(5.0) / 3).epsilon(1e-6));
  CHECK(n.angle == doctest::Approx(0.3 + 0.5 * std::atan(0.5)).epsilon(1e-6));
  // The observable gives the same through its window, and a/b - 1 of the aspect-2 ellipses:
  // semi-axes r sqrt(2) and r / sqrt(2), so a/b - 1 = 1 (to the polygon's O(1/N^2)).
  auto o = observable("deformation", sim.state);
  o->start(sim, "", "");
  sim.averaging = true;
  o->sample(sim);
  CHECK(result(*o, "nematic_order") == doctest::Approx(std::sqrt(5.0) / 3).epsilon(1e-6));
  CHECK(result(*o, "deformation") == doctest::Approx(1.0).epsilon(1e-3));
  // Perpendicular pairs cancel: S = 0.
  CHECK(nematic_order({0.1, 0.1 + pi / 2}).order == doctest::Approx(0.0).scale(1));
}

TEST_CASE("a prescribed linear velocity field gives its slope as the foam shear rate") {
  const double rate = 37.0, offset = -0.05;
  std::vector<std::array<double, 4>> list;
  for (int k = 0; k < 9; ++k) {
    const double y = 1e-3 + k * 1e-3;
    list.push_back({{2e-3 + 2e-3 * (k % 3), y, 0.0, offset + rate * y}});
  }
  auto lp = bubbles_at(list);
  Simulation& sim = *lp.sim;
  auto o = observable("velocity_profile", sim.state, {{"bins", 10}, {"exclude_bins", 1}});
  o->start(sim, "", "");
  sim.averaging = true;
  o->sample(sim);
  // Each bubble sits alone in its bin and moves rigidly, so the bin means lie exactly on the
  // line; the fit recovers the slope to round-off (centroids of 60-gons, ~1e-12 relative).
  CHECK(result(*o, "foam_shear_rate") == doctest::Approx(rate).epsilon(1e-9));
}

TEST_CASE("wall slip: the layers next to the walls against the walls' speeds, computed by hand") {
  // Box 10 mm high; <d> = 0.8 mm, so the default layer takes centroids within 0.8 mm of a wall.
  // Bottom layer: two bubbles at 0.5 mm moving at 0.01 and 0.03 m/s (mean 0.02); top layer: one
  // at 9.6 mm (0.4 mm below the top) at 0.05 m/s; one bubble mid-gap at 0.3 m/s, in neither.
  auto lp = bubbles_at({{{2e-3, 0.5e-3, 0.0, 0.01}},
                        {{6e-3, 0.5e-3, 0.0, 0.03}},
                        {{4e-3, 9.6e-3, 0.0, 0.05}},
                        {{4e-3, 5e-3, 0.0, 0.3}}});
  Simulation& sim = *lp.sim;
  sim.state.walls[0].velocity_x = 0.0;
  sim.state.walls[1].velocity_x = 0.1;
  auto o = observable("wall_slip", sim.state);
  o->start(sim, "", "");
  sim.averaging = true;
  o->sample(sim);
  // slip_bottom = 0.02 - 0 = 0.02; slip_top = 0.1 - 0.05 = 0.05; fraction (0.02 + 0.05) / 0.1
  // (centroids and mean velocities of rigid 60-gons: round-off only)
  CHECK(result(*o, "slip_bottom") == doctest::Approx(0.02).epsilon(1e-12));
  CHECK(result(*o, "slip_top") == doctest::Approx(0.05).epsilon(1e-12));
  CHECK(result(*o, "slip_fraction") == doctest::Approx(0.7).epsilon(1e-12));
  CHECK(result(*o, "layer_height_bottom") == doctest::Approx(0.5e-3).epsilon(1e-9));
  CHECK(result(*o, "layer_height_top") == doctest::Approx(0.4e-3).epsilon(1e-9));
  // a plug at rest against a moving top wall: everything is slip, at the top
  for (auto& v : sim.state.nodes.vx) v = 0;
  o->begin_window();
  o->sample(sim);
  CHECK(result(*o, "slip_fraction") == doctest::Approx(1.0).epsilon(1e-12));
  CHECK(result(*o, "slip_bottom") == doctest::Approx(0.0));
}

TEST_CASE("a known wall force gives its stress F_x / (Lx dz)") {
  auto lp = bubbles_at({{{5e-3, 5e-3, 0.0, 0.0}}});
  Simulation& sim = *lp.sim;
  auto o = observable("wall_stress", sim.state);
  o->start(sim, "", "");
  sim.averaging = true;
  const double lx = 0.02, dz = 2e-3;
  for (double f : {1e-4, 3e-4}) {
    sim.state.walls[0].viscous_fx = f;   // the foam drags the bottom wall towards +x
    sim.state.walls[1].viscous_fx = -f;  // and the top one towards -x
    o->sample(sim);
  }
  CHECK(result(*o, "shear_stress") == doctest::Approx(2e-4 / (lx * dz)).epsilon(1e-12));
  CHECK(result(*o, "shear_stress_std") == doctest::Approx(std::sqrt(2.0) * 1e-4 / (lx * dz)).epsilon(1e-12));
  CHECK(result(*o, "stress_top") == doctest::Approx(2e-4 / (lx * dz)).epsilon(1e-12));
}

TEST_CASE("the foam generator refuses what cannot fit and naming the path") {
  auto error = [](json foam, json box) {
    json c = testing::single_bubble(10);
    c["scene"] = {{"box", box}, {"foam", foam}};
    return testing::load_error(c);
  };
  CHECK(error({{"count", 20}, {"packing_fraction", 1.0}}, box_with_walls()).find("scene.foam.packing_fraction: must be in (0, 1)") != std::string::npos);
  CHECK(error({{"count", 2}, {"packing_fraction", 0.9}}, box_with_walls()).find("wider than the gap") != std::string::npos);
  CHECK(error({{"count", 20}}, {{"periodic_x", true}, {"length_x", 0.02}}).find("scene.box.periodic_x and scene.box.walls") != std::string::npos);
}

TEST_CASE("the foam generator gives the packing fraction and reproducible and seed-dependent layouts") {
  auto build = [](int seed) {
    json scene = {{"box", {{"periodic_x", true}, {"length_x", 47e-3}, {"walls", true}, {"height_y", 17.25e-3}}},
                  {"foam", {{"count", 240}, {"seed", seed}}}};
    State s;
    Params p(scene, "scene", nullptr);
    build_scene(p, s, "");
    return s;
  };
  const State a = build(1), b = build(1), c = build(2);
  double sum = 0, mean = 0;
  for (double r : a.bubbles.nominal_radius) sum += pi * r * r, mean += r;
  CHECK(sum / (47e-3 * 17.25e-3) == doctest::Approx(0.93).epsilon(1e-12));
  CHECK(mean / 240 == doctest::Approx(1e-3).epsilon(2e-3));  // the seed's 1 mm, from phi = 0.93
  CHECK(a.nodes.x == b.nodes.x);
  CHECK(a.nodes.x != c.nodes.x);
  for (std::size_t i = 0; i < a.bubble_count(); ++i) {
    CHECK_FALSE(bubble_self_intersection(a, int(i)).has_value());
    const double r = a.bubbles.nominal_radius[i];
    CHECK(r >= 0.95 * 1e-3 * 0.99);
    CHECK(r <= 1.05 * 1e-3 * 1.01);
  }
}
