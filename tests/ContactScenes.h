// Hand-built scenes for the contact tests: rectangles with facing sides, lattices of bubbles.
#pragma once

#include <cmath>

#include "engine/FoamGenerator.h"
#include "engine/Registry.h"
#include "engine/Scene.h"
#include "tests/Helpers.h"

namespace dysmal::testing {

// CCW rectangle [x0, x0+w] x [y0, y0+h] with m nodes per side.
inline std::vector<Vec2> rectangle(double x0, double y0, double w, double h, int m) {
  std::vector<Vec2> r;
  for (int k = 0; k < m; ++k) r.push_back({x0 + w * k / m, y0});
  for (int k = 0; k < m; ++k) r.push_back({x0 + w, y0 + h * k / m});
  for (int k = 0; k < m; ++k) r.push_back({x0 + w - w * k / m, y0 + h});
  for (int k = 0; k < m; ++k) r.push_back({x0, y0 + h - h * k / m});
  return r;
}

// An empty state in a 1 cm periodic box between walls 5 mm apart, the bottom wall moving at
// bottom_velocity in x; tests add their own hand-made bubbles.
inline State walled_state(double bottom_velocity = 0) {
  json scene = {{"box", {{"periodic_x", true}, {"length_x", 1e-2}, {"walls", true}, {"height_y", 5e-3},
                         {"wall_velocity", {bottom_velocity, 0.0}}}},
                {"bubbles", {{{"center", {5e-3, 2e-3}}, {"radius", 5e-4}}}}};
  State s;
  Params p(scene, "scene", nullptr);
  build_scene(p, s, "");
  s.nodes = NodeArrays{};
  s.bubbles = BubbleArrays{};
  return s;
}

// A walled state (bottom wall moving at u) holding one w x ht rectangle of m nodes per side
// whose bottom side is tilted: node k of it at 6 + 3k/m um above the bottom wall.
inline State tilted_bubble_on_wall(double u, double w, double ht, int m) {
  State s = walled_state(u);
  auto ring = rectangle(1e-3, 6e-6, w, ht, m);
  for (int k = 0; k <= m; ++k) ring[k].y += 3e-6 * k / m;
  s.add_bubble(ring, {}, 1e-3, 1);
  s.update_masses();
  return s;
}

// Two 80-node bubbles of radius 1 mm, 12 um apart, pushed together by body forces a (m/s^2)
// against contacts of modulus k_e, damped so that they settle; the second turned by `angle`.
inline json pressed_pair_pipeline(double k_e, double a, double angle = 0) {
  json c = single_bubble(40);
  // Masses from current lengths: the balance k_e (1 - h/d_e) = dp + rho d_m a counts the body
  // force per current length of the facet.
  c["materials"] = {{"mass", "current"}};
  c["scene"]["bubbles"] = {{{"center", {-1.0e-3 - 6e-6, 0.0}}, {"radius", 1e-3}, {"nodes", 80}},
                           {{"center", {1.0e-3 + 6e-6, 0.0}}, {"radius", 1e-3}, {"nodes", 80}, {"angle", angle}}};
  c["forces"].push_back({{"type", "segment_contact"}, {"k_e", k_e}});
  c["forces"].push_back({{"type", "body_force"}, {"acceleration", {a, 0.0}}, {"bubbles", {0}}});
  c["forces"].push_back({{"type", "body_force"}, {"acceleration", {-a, 0.0}}, {"bubbles", {1}}});
  c["forces"].push_back({{"type", "node_damping"}, {"rate", 3e3}});
  return c;
}

// Builds one force module of `type` with extra JSON parameters against state s.
inline std::unique_ptr<Force> make_module(const std::string& type, const State& s, ThreadPool& pool,
                                          json extra = json::object()) {
  extra["type"] = type;
  Params p(extra, "test", nullptr);
  return make_force(p, BuildContext{s, &pool});
}

// A pipeline of `cols` x `rows` bubbles (radius 1 mm, `nodes` nodes, radial noise) in a
// periodic box without walls, lattice spacing 2R + gap, rows shifted so some straddle the seam,
// random initial velocities of the given size plus rows converging at `squeeze` m/s per row
// (so that contacts form and last). Soft contacts (k_e = 1e3 Pa).
inline json lattice_pipeline(int cols, int rows, int nodes, double gap, double speed,
                             const std::string& neighbours, double squeeze = 0.1,
                             std::uint64_t seed = 7) {
  const double r = 1e-3, a = 2 * r + gap;
  json bubbles = json::array();
  std::uint64_t rng = seed;
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < cols; ++i) {
      const double cx = (i + 0.5 * (j % 2)) * a + 0.3 * r;  // odd rows straddle x = 0 / Lx
      bubbles.push_back({{"center", {cx, j * a * std::sqrt(0.75) / 0.87}},
                         {"radius", r * (1 - 0.01 * next_uniform(rng))},
                         {"nodes", nodes},
                         {"aspect", 1 + 0.005 * next_uniform(rng)},
                         {"angle", 3 * next_uniform(rng)},
                         {"velocity", {speed * (2 * next_uniform(rng) - 1),
                                       speed * (2 * next_uniform(rng) - 1) - squeeze * (j - 0.5 * (rows - 1))}}});
    }
  return json{{"scene", {{"box", {{"periodic_x", true}, {"length_x", cols * a}}}, {"bubbles", bubbles}}},
              {"forces",
               {{{"type", "surface_tension"}},
                {{"type", "ideal_gas_pressure"}},
                {{"type", "segment_contact"}, {"k_e", 1e3}, {"neighbours", neighbours}}}},
              {"integrator", {{"type", "euler"}, {"dt", 1e-6}}},
              {"run", {{"steps", 1}}},
              {"output", {{"dir", ""}}}};
}

}  // namespace dysmal::testing
