// The film law (spec 3a): the kernel on hand-made geometry, the modules against hand sums,
// finite differences of the film energy, Newton's third law, torque and dissipation.
#include <doctest/doctest.h>

#include <algorithm>
#include <random>

#include "engine/Geometry.h"
#include "forces/laws/FilmLaw.h"
#include "tests/ContactScenes.h"

using namespace dysmal;
using testing::rectangle;

namespace {
ContactParams film_params() {
  ContactParams p;
  return p;
}
double bubble_fx(const State& s, int b) {
  double f = 0;
  for (int i = s.bubbles.first[b]; i < s.bubbles.first[b] + s.bubbles.count[b]; ++i)
    f += s.nodes.fx[i];
  return f;
}
double share_of(const State& s, int i) {
  const int p = s.prev_node(i), n = s.next_node(i);
  return 0.5 * (length(s.nodes.x[i] - s.nodes.x[p], s.nodes.y[i] - s.nodes.y[p]) +
                length(s.nodes.x[n] - s.nodes.x[i], s.nodes.y[n] - s.nodes.y[i]));
}
}  // namespace

TEST_CASE("film kernel: node facing a facet interior a vertex and past the end") {
  const Vec2 s0{0, 0}, s1{1e-4, 0};
  NodeGap g = node_segment_gap({4e-5, 6e-6}, s0, s1);  // over the interior
  CHECK(g.gap == doctest::Approx(6e-6).epsilon(1e-12).scale(0));  // relative: doctest adds 1 otherwise
  CHECK(g.t == doctest::Approx(0.4).epsilon(1e-12));
  CHECK(g.ny == doctest::Approx(1.0).epsilon(1e-12));
  g = node_segment_gap({1e-4 + 3e-6, 4e-6}, s0, s1);  // past the end: the vertex s1 is nearest
  CHECK(g.t == 1.0);
  CHECK(g.gap == doctest::Approx(5e-6).epsilon(1e-12).scale(0));
  CHECK(g.nx == doctest::Approx(0.6).epsilon(1e-12));
  CHECK(g.ny == doctest::Approx(0.8).epsilon(1e-12));
  // Elastic force by hand: 1/2 w dz k_e (1 - h/d_e) along the normal; reaction split (1 - t), t.
  const ContactParams p = film_params();
  const double w = 2e-4;
  const FilmForce f = film_force(node_segment_gap({4e-5, 6e-6}, s0, s1), w, 0.5, {0, 0}, {0, 0}, p);
  const double push = 0.5 * w * p.depth * p.k_e * (1 - 0.6);
  CHECK(f.on_node.y == doctest::Approx(push).epsilon(1e-12));
  CHECK(f.on_s0.y == doctest::Approx(-0.6 * push).epsilon(1e-12));
  CHECK(f.on_s1.y == doctest::Approx(-0.4 * push).epsilon(1e-12));
  CHECK(f.energy == doctest::Approx(0.5 * 0.5 * w * p.depth * p.k_e * p.d_e * 0.16).epsilon(1e-12).scale(0));
  // Beyond d_e no elastic force; beyond d_int nothing.
  CHECK(film_force(node_segment_gap({4e-5, 1.5e-5}, s0, s1), w, 0.5, {0, 0}, {0, 0}, p).on_node.y ==
        0);
}

TEST_CASE("film kernel: a node inside the outline is reported as crossing") {
  // A CCW square; nodes just outside and just inside each edge and each corner.
  const Vec2 c[4] = {{0, 0}, {1e-4, 0}, {1e-4, 1e-4}, {0, 1e-4}};
  auto inside = [&](Vec2 x) {
    double best = INFINITY;
    int seg = 0;
    NodeGap gb;
    for (int k = 0; k < 4; ++k) {
      const NodeGap g = node_segment_gap(x, c[k], c[(k + 1) % 4]);
      if (g.gap < best) best = g.gap, seg = k, gb = g;
    }
    return inside_outline(x, gb, c[(seg + 3) % 4], c[seg], c[(seg + 1) % 4], c[(seg + 2) % 4]);
  };
  CHECK_FALSE(inside({5e-5, -2e-6}));
  CHECK(inside({5e-5, 2e-6}));
  CHECK_FALSE(inside({-1e-6, -1e-6}));  // outside a corner: the vertex is nearest
  CHECK(inside({1e-6, 2e-6}));          // inside near the corner
  CHECK_FALSE(inside({1e-4 + 1e-6, 1e-4 + 3e-6}));
  CHECK(inside({1e-4 - 1e-6, 1e-4 - 3e-6}));
  CHECK(inside({5e-5, 0}));  // on the outline: h = 0 counts as crossing
}

TEST_CASE("film kernel: viscous power is minus mu dz w |v - v_q|^2 / h at every node") {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  const ContactParams p = film_params();
  for (int trial = 0; trial < 200; ++trial) {
    const Vec2 s0{u(rng) * 1e-4, u(rng) * 1e-5}, s1{1e-4 + u(rng) * 1e-5, u(rng) * 1e-5};
    const Vec2 x{u(rng) * 1.2e-4, 1.2e-5 + u(rng) * 1e-5};
    const Vec2 vi{u(rng), u(rng)}, v0{u(rng), u(rng)}, v1{u(rng), u(rng)};
    const NodeGap g = node_segment_gap(x, s0, s1);
    const Vec2 vq{(1 - g.t) * v0.x + g.t * v1.x, (1 - g.t) * v0.y + g.t * v1.y};
    ContactParams viscous = p;
    viscous.k_e = 0;
    const FilmForce f = film_force(g, 1e-4, 0.5, vi, vq, viscous);
    const double power = f.on_node.x * vi.x + f.on_node.y * vi.y + f.on_s0.x * v0.x +
                         f.on_s0.y * v0.y + f.on_s1.x * v1.x + f.on_s1.y * v1.y;
    CHECK(power <= 0);
    CHECK(power == doctest::Approx(-f.dissipated).epsilon(1e-10));
    // Newton's third law in the kernel.
    CHECK(std::abs(f.on_node.x + f.on_s0.x + f.on_s1.x) <= 1e-15 * std::abs(f.on_node.x) + 1e-30);
  }
}

TEST_CASE("film law: two bubbles sliding past each other by hand") {
  // Two rectangles with flat facing sides at gap h, the top one sliding at u. Each node of a facet
  // faces the other facet at h and carries 1/2 mu u dz w_i / h. Aligned: the m - 1 interior nodes
  // of each facet (w = l) and the two corners of each (w = (l + l_v) / 2, l_v the side's segment)
  // sum to mu u dz (w + l_v) / h.
  const double w = 2e-3, ht = 1e-3, h = 8e-6, u = 0.2, mu = 1.8e-3, dz = 2e-3;
  const int m = 10;
  State s;
  s.add_bubble(rectangle(0, -ht, w, ht, m), {}, 1e-3, 1);
  std::vector<Vec2> v(4 * m, Vec2{u, 0});
  s.add_bubble(rectangle(0, h, w, ht, m), v, 1e-3, 1);
  s.update_masses();
  ThreadPool pool(1);
  auto contact = testing::make_module("segment_contact", s, pool);
  s.clear_forces();
  contact->compute(s);
  const double expected = mu * u * dz * (w + ht / m) / h;
  CHECK(bubble_fx(s, 0) == doctest::Approx(expected).epsilon(1e-12));
  CHECK(bubble_fx(s, 1) == doctest::Approx(-expected).epsilon(1e-12));
  CHECK(testing::quantity(*contact, "min_film_bubble") ==
        doctest::Approx(h).epsilon(1e-9).scale(0));
  CHECK(contact->dissipated_power() == doctest::Approx(expected * u).epsilon(1e-12));
}

TEST_CASE("film law: a bubble against a moving wall by hand") {
  // Tilted bottom side: node k at 6 + 3k/m um. Wall force = sum over nodes of mu U dz w_i / h_i.
  const double w = 2e-3, ht = 1e-3, u = 0.3, mu = 1.8e-3, dz = 2e-3;
  const int m = 16;
  // A rectangle whose bottom side is tilted slightly: film from 6 to 9 um along it.
  State s = testing::tilted_bubble_on_wall(u, w, ht, m);
  ThreadPool pool(1);
  auto wall = testing::make_module("wall_contact", s, pool);
  s.clear_forces();
  wall->compute(s);
  double viscous = 0, elastic = 0;
  const ContactParams p = film_params();
  for (int k = 0; k <= m; ++k) {
    const double hk = s.nodes.y[k] - s.walls[0].y;
    viscous += mu * u * dz * share_of(s, k) / hk;
    if (hk < p.d_e) elastic += share_of(s, k) * dz * p.k_e * (1 - hk / p.d_e);
  }
  CHECK(-s.walls[0].viscous_fx == doctest::Approx(viscous).epsilon(1e-12));
  CHECK(bubble_fx(s, 0) == doctest::Approx(viscous).epsilon(1e-12));
  CHECK(-s.walls[0].elastic_fy == doctest::Approx(elastic).epsilon(1e-12));
  CHECK(s.walls[1].viscous_fx == 0);
}

namespace {
// Two bubbles (a random 30-gon each) pressed into each other's film range, and a wall under
// the first; forces of the film law without viscosity against finite differences of its energy.
struct PressedPair {
  State s = testing::walled_state();
  explicit PressedPair(std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-1, 1);
    const double r = 5e-4;
    for (int b = 0; b < 2; ++b) {
      std::vector<Vec2> ring;
      const double cx = 5e-3 + (b == 0 ? -r - 1e-6 : r + 1e-6),
                   cy = r + 5e-6 + (b == 0 ? 0.0 : 2e-5);
      for (int k = 0; k < 30; ++k) {
        const double a = 2 * M_PI * (k + 0.3 * u(rng)) / 30;
        const double rr = r * (1 + 2e-3 * u(rng));
        ring.push_back({cx + rr * std::cos(a), cy + rr * std::sin(a)});
      }
      s.add_bubble(ring, {}, r, 1);
    }
    s.update_masses();
  }
};
double module_energy(Force& f, State& s) {
  s.clear_forces();
  f.compute(s);  // refreshes the candidates' view of the state
  return f.potential_energy(s);
}
}  // namespace

TEST_CASE(
    "film law: elastic forces are minus the gradient of the film energy (finite differences)") {
  for (const std::string type : {"segment_contact", "wall_contact"}) {
    for (std::uint64_t seed : {1, 2, 3}) {
      CAPTURE(type);
      CAPTURE(seed);
      PressedPair pair(seed);
      State& s = pair.s;
      ThreadPool pool(1);
      auto f = testing::make_module(type, s, pool, {{"viscosity", 0.0}});
      s.clear_forces();
      f->compute(s);
      const std::vector<double> fx = s.nodes.fx, fy = s.nodes.fy;
      double largest = 0;
      for (std::size_t i = 0; i < s.node_count(); ++i)
        largest = std::max({largest, std::abs(fx[i]), std::abs(fy[i])});
      REQUIRE(largest > 0);
      // Central differences with step eps: error ~ eps^2 U''' ~ 1e-9 of the force at 1e-10 m;
      // the bound, 1e-6 of the largest node force, leaves room for round-off of U (1e-16 / eps).
      const double eps = 1e-10;
      double worst = 0;
      for (std::size_t i = 0; i < s.node_count(); ++i)
        for (int axis = 0; axis < 2; ++axis) {
          auto& c = axis == 0 ? s.nodes.x : s.nodes.y;
          const double keep = c[i];
          c[i] = keep + eps;
          const double up = module_energy(*f, s);
          c[i] = keep - eps;
          const double down = module_energy(*f, s);
          c[i] = keep;
          const double numeric = -(up - down) / (2 * eps);
          worst = std::max(worst, std::abs(numeric - (axis == 0 ? fx[i] : fy[i])));
        }
      MESSAGE(type, " seed ", seed, ": worst |F - (-dU/dx)| / max|F| = ", worst / largest);
      CHECK(worst < 1e-6 * largest);
      // Newton's third law and zero torque (the elastic films are central; for the wall the
      // wall takes the reaction, so only the bubble pair is checked).
      if (type == "segment_contact") {
        double sx = 0, sy = 0, torque = 0, scale = 0;
        for (std::size_t i = 0; i < s.node_count(); ++i) {
          sx += fx[i], sy += fy[i];
          torque += (s.nodes.x[i] - 5e-3) * fy[i] - s.nodes.y[i] * fx[i];
          scale += std::abs(fx[i]) + std::abs(fy[i]);
        }
        CHECK(std::abs(sx) < 1e-13 * scale);
        CHECK(std::abs(sy) < 1e-13 * scale);
        CHECK(std::abs(torque) < 1e-13 * scale * 1e-3);
      }
    }
  }
}

TEST_CASE("film law: staggered pressed facets settle at Eq. 4's balance without corrugation") {
  // The eq4 law compresses the film of staggered facets 1.5 times more than the balance
  // (docs/model.md); with the film law each node sees its own gap. Mirror bubbles, the second
  // turned by half a segment so that its nodes face the first's segment midpoints.
  const double k_e = 1e3, d_e = 1e-5, a = 300.0, rho_dm = 1000 * 1e-5;
  auto lp = testing::load(testing::pressed_pair_pipeline(k_e, a, M_PI / 80));
  Simulation& sim = *lp.sim;
  sim.start();
  sim.run_steps(40000);
  const State& s = sim.state;
  const double dp =
      s.bubbles.gas_constant[0] / (bubble_area(s, 0) * s.box.depth) - s.materials.p_out;
  const double predicted = d_e * (1 - (dp + rho_dm * a) / k_e);
  // Each node's own gap (to the other outline), per bubble, for the nodes in elastic range.
  for (int b = 0; b < 2; ++b) {
    std::vector<double> gaps;
    for (int i = s.bubbles.first[b]; i < s.bubbles.first[b] + 80; ++i) {
      double best = 1;
      const int o = s.bubbles.first[1 - b];
      for (int j = o; j < o + 80; ++j)
        best = std::min(best,
                        node_segment_gap({s.nodes.x[i], s.nodes.y[i]}, {s.nodes.x[j], s.nodes.y[j]},
                                         {s.nodes.x[s.next_node(j)], s.nodes.y[s.next_node(j)]})
                            .gap);
      if (best < d_e) gaps.push_back(best);
    }
    std::sort(gaps.begin(), gaps.end());
    REQUIRE(gaps.size() >= 10);
    const double median = gaps[gaps.size() / 2];
    MESSAGE("bubble ", b, ": ", gaps.size(), " nodes in range, median gap ", median,
            " m, smallest ", gaps[0], " m (the facet's end node), predicted ", predicted, " m");
    // Measured: medians within 0.003 % and 0.03 % of the compression d_e - h (eq4: the film's
    // minimum 50 % further compressed, docs/model.md); bound 1 %. The end nodes of a facet,
    // where the other outline turns away, carry more (measured 18 % more compression).
    CHECK(std::abs(median - predicted) < 0.01 * (d_e - predicted));
  }
}
