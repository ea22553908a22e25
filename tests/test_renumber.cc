// Bubbles renumbered (State::reorder_bubbles and the "renumber" post-step): every component moves
// with its bubble, the forces of a renumbered foam are the foam's forces renumbered (to the
// rounding of sums taken in another order), the module makes each thread's block a band of
// heights at its interval (nothing on one thread) and leaves a banded foam alone, and the
// pipeline refuses it beside a module that names bubbles.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "engine/Registry.h"
#include "engine/ThreadPool.h"
#include "tests/Helpers.h"

using namespace dysmal;

namespace {
// 24 bubbles of the generator in the tiny sweep's box, with the four forces of a walled foam.
json foam_config() {
  json c = testing::single_bubble(8);
  c["scene"] = {{"box", testing::tiny_box()}, {"foam", {{"count", 24}, {"seed", 3}}}};
  c["forces"] = testing::foam_forces();
  return c;
}

// A fixed scramble of 0 .. n-1: every bubble moves.
std::vector<int> scramble(std::size_t n) {
  std::vector<int> order(n);
  for (std::size_t k = 0; k < n; ++k) order[k] = int((7 * k + 3) % n);
  return order;
}

// Every outline scaled by f about its node mean.
void inflate(State& s, double f) {
  for (std::size_t b = 0; b < s.bubble_count(); ++b) {
    const int first = s.bubbles.first[b], n = s.bubbles.count[b];
    double cx = 0, cy = 0;
    for (int k = first; k < first + n; ++k) cx += s.nodes.x[k], cy += s.nodes.y[k];
    cx /= n, cy /= n;
    for (int k = first; k < first + n; ++k)
      s.nodes.x[k] = cx + f * (s.nodes.x[k] - cx), s.nodes.y[k] = cy + f * (s.nodes.y[k] - cy);
  }
  s.update_masses();
  ++s.version;
}

// The film law's contacts at a force evaluation of sim's state.
double contacts(Simulation& sim) {
  sim.compute_forces();
  return testing::quantity(*testing::module_of(sim, "segment_contact"), "bubble_pairs");
}

double mean_y(const State& s, std::size_t b) {
  double sum = 0;
  for (int k = s.bubbles.first[b]; k < s.bubbles.first[b] + s.bubbles.count[b]; ++k)
    sum += s.nodes.y[k];
  return sum / s.bubbles.count[b];
}
}  // namespace

TEST_CASE("reorder_bubbles moves every node and bubble component with its bubble") {
  LoadedPipeline lp = testing::load(foam_config());
  State& s = lp.sim->state;
  const std::size_t nb = s.bubble_count();
  REQUIRE(nb == 24);
  REQUIRE(std::gcd(std::size_t(7), nb) == 1);  // scramble() is a permutation
  for (std::size_t i = 0; i < s.node_count(); ++i) {
    s.nodes.vx[i] = std::sin(0.3 * double(i)), s.nodes.vy[i] = std::cos(0.7 * double(i));
    s.nodes.fx[i] = double(i), s.nodes.fy[i] = -double(i);
    s.nodes.mass[i] = 1 + double(i), s.nodes.segment_weight[i] = 1 + 1e-3 * double(i);
  }
  for (std::size_t b = 0; b < nb; ++b) s.bubbles.born[b] = double(b);
  const State before = s;
  const std::vector<int> order = scramble(nb);
  s.reorder_bubbles(order);
  CHECK(s.topology == before.topology + 1);
  CHECK(s.version == before.version + 1);
  REQUIRE(s.node_count() == before.node_count());
  int wrong = 0;
  std::size_t next = 0;
  for (std::size_t b = 0; b < nb; ++b) {
    const int from = order[b], f0 = before.bubbles.first[from], n = before.bubbles.count[from];
    wrong += s.bubbles.first[b] != int(next) || s.bubbles.count[b] != n;
    wrong += s.bubbles.nominal_radius[b] != before.bubbles.nominal_radius[from] ||
             s.bubbles.gas_constant[b] != before.bubbles.gas_constant[from] ||
             s.bubbles.born[b] != before.bubbles.born[from];
    for (int k = 0; k < n; ++k) {
      const std::size_t i = next + std::size_t(k), j = std::size_t(f0 + k);
      wrong += s.nodes.x[i] != before.nodes.x[j] || s.nodes.y[i] != before.nodes.y[j] ||
               s.nodes.vx[i] != before.nodes.vx[j] || s.nodes.vy[i] != before.nodes.vy[j] ||
               s.nodes.fx[i] != before.nodes.fx[j] || s.nodes.fy[i] != before.nodes.fy[j] ||
               s.nodes.mass[i] != before.nodes.mass[j] ||
               s.nodes.segment_weight[i] != before.nodes.segment_weight[j] ||
               s.nodes.bubble[i] != int(b);
    }
    next += std::size_t(n);
  }
  CHECK(wrong == 0);
  std::vector<int> twice(nb, 0);
  CHECK_THROWS_AS(s.reorder_bubbles(twice), std::invalid_argument);
  CHECK_THROWS_AS(s.reorder_bubbles(std::vector<int>(nb - 1, 0)), std::invalid_argument);
}

TEST_CASE("the forces of a renumbered foam are the foam's forces, renumbered") {
  // A node's force is a sum of its contacts' shares, taken in the order of the other bubbles'
  // numbers; renumbering reorders that sum only. Each node has at most a few dozen terms, each
  // at most the largest node force F, so the difference is at most about 50 eps F = 6e-15 F;
  // the bound is 1e-12 F. A force that followed the wrong node would differ by order F.
  for (int threads : {1, 2}) {
    CAPTURE(threads);
    json c = foam_config();
    c["threads"] = threads;
    LoadedPipeline a = testing::load(c), b = testing::load(c);
    // The generator's outlines start small (the relaxation inflates them): grown about their
    // centroids until films form, the same in both.
    for (int grow = 0; grow < 60 && contacts(*a.sim) < 20; ++grow) {
      inflate(a.sim->state, 1.01);
      inflate(b.sim->state, 1.01);
    }
    const std::vector<int> order = scramble(a.sim->state.bubble_count());
    b.sim->state.reorder_bubbles(order);
    a.sim->compute_forces();
    b.sim->compute_forces();
    const State &s = a.sim->state, &t = b.sim->state;
    double big = 0;
    for (std::size_t i = 0; i < s.node_count(); ++i)
      big = std::max({big, std::abs(s.nodes.fx[i]), std::abs(s.nodes.fy[i])});
    REQUIRE(big > 0);
    double worst = 0;
    for (std::size_t k = 0; k < order.size(); ++k) {
      const int f0 = s.bubbles.first[order[k]], g0 = t.bubbles.first[k];
      for (int j = 0; j < t.bubbles.count[k]; ++j)
        worst = std::max({worst, std::abs(t.nodes.fx[g0 + j] - s.nodes.fx[f0 + j]),
                          std::abs(t.nodes.fy[g0 + j] - s.nodes.fy[f0 + j])});
    }
    CHECK(worst <= 1e-12 * big);
    const Force* fa = testing::module_of(*a.sim, "segment_contact");
    const Force* fb = testing::module_of(*b.sim, "segment_contact");
    CHECK(testing::quantity(*fa, "bubble_pairs") > 0);  // the films are there to be reordered
    CHECK(testing::quantity(*fa, "bubble_pairs") == testing::quantity(*fb, "bubble_pairs"));
  }
}

TEST_CASE("the renumber post-step makes each thread's block a band of heights, at its interval") {
  // threads blocks of the scrambled foam: each must hold the next-lowest bubbles after step 5,
  // keep the order its bubbles had among themselves, and be left alone once it does. On one
  // thread there is one band: nothing moves.
  for (int threads : {1, 2, 3}) {
    CAPTURE(threads);
    json c = foam_config();
    c["post_step"] = {{{"type", "renumber"}, {"interval", 5}}};
    c["integrator"]["dt"] = 1e-7;  // the generator's foam is not relaxed: a short, gentle step
    c["threads"] = threads;
    LoadedPipeline lp = testing::load(c);
    Simulation& sim = *lp.sim;
    State& s = sim.state;
    const std::size_t nb = s.bubble_count();
    s.reorder_bubbles(scramble(nb));                                     // out of order
    for (std::size_t b = 0; b < nb; ++b) s.bubbles.born[b] = double(b);  // a label to follow
    auto banded = [&] {  // every bubble of block t lies below every bubble of block t + 1
      for (int t = 0; t + 1 < threads; ++t) {
        const auto [a0, a1] = ThreadPool::block(nb, t, threads);
        const auto [b0, b1] = ThreadPool::block(nb, t + 1, threads);
        for (std::size_t i = a0; i < a1; ++i)
          for (std::size_t j = b0; j < b1; ++j)
            if (mean_y(s, i) > mean_y(s, j)) return false;
      }
      return true;
    };
    if (threads > 1) REQUIRE(!banded());
    const std::uint64_t scrambled = s.topology;
    const std::vector<double> labels = s.bubbles.born;
    sim.run_steps(4);  // steps 1 .. 4: not due
    CHECK(s.topology == scrambled);
    sim.run_steps(1);  // step 5
    if (threads == 1) {
      CHECK(s.topology == scrambled);
      CHECK(s.bubbles.born == labels);
      continue;
    }
    CHECK(s.topology == scrambled + 1);
    CHECK(banded());
    // Within a block, the bubbles keep the order their numbers had.
    int out_of_order = 0;
    for (int t = 0; t < threads; ++t) {
      const auto [b0, b1] = ThreadPool::block(nb, t, threads);
      for (std::size_t b = b0 + 1; b < b1; ++b)
        out_of_order += s.bubbles.born[b] < s.bubbles.born[b - 1];
    }
    CHECK(out_of_order == 0);
    sim.run_steps(5);  // step 10: still banded (the foam has moved by nanometres), left alone
    CHECK(s.topology == scrambled + 1);
  }
}

TEST_CASE("the pipeline refuses renumber beside a module that names bubbles by number") {
  json c = foam_config();
  c["post_step"] = {{{"type", "renumber"}}};
  json named = c;
  named["forces"].push_back(
      {{"type", "body_force"}, {"acceleration", {0, -9.8}}, {"bubbles", {0, 3}}});
  const std::string e1 = testing::load_error(named);
  CHECK(e1.find("post_step[0]") != std::string::npos);
  CHECK(e1.find("forces[4].bubbles names bubbles by number") != std::string::npos);
  json shape = c;
  shape["observables"] = {{{"type", "bubble_shape"}, {"every", 10}}};
  CHECK(testing::load_error(shape).find("(bubble_shape) names bubbles by number") !=
        std::string::npos);
  json off = c;
  off["post_step"] = {{{"type", "renumber"}, {"every", 2}, {"interval", 5}}};
  CHECK(testing::load_error(off).find("post_step[0].interval: 5 is not a multiple of every (2)") !=
        std::string::npos);
  json all = c;  // a body force on every bubble names none
  all["forces"].push_back({{"type", "body_force"}, {"acceleration", {0, -9.8}}});
  CHECK(testing::load_error(all).empty());
}
