// The Verlet list against brute force on deformed, moving packings across the periodic seam;
// momentum conservation with contacts; threads.
#include <doctest/doctest.h>

#include <set>

#include "engine/Geometry.h"
#include "tests/ReferenceKernel.h"
#include "forces/SegmentNeighbours.h"
#include "tests/ContactScenes.h"

using namespace dysmal;

namespace {
// Every pair of segments of different bubbles closer than cutoff, by brute force.
std::set<std::pair<int, int>> brute_force_pairs(const State& s, double cutoff) {
  std::set<std::pair<int, int>> out;
  auto next = [&](int i) {
    const int b = s.nodes.bubble[i];
    return s.bubbles.first[b] + (i - s.bubbles.first[b] + 1) % s.bubbles.count[b];
  };
  const auto& x = s.nodes.x;
  const auto& y = s.nodes.y;
  for (int a = 0; a < int(s.node_count()); ++a)
    for (int b = a + 1; b < int(s.node_count()); ++b) {
      if (s.nodes.bubble[a] == s.nodes.bubble[b]) continue;
      const double shift = s.box.wrap_dx(x[b] - x[a]) - (x[b] - x[a]);
      const int a1 = next(a), b1 = next(b);
      if (segment_distance({x[a], y[a]}, {x[a1], y[a1]}, {x[b] + shift, y[b]}, {x[b1] + shift, y[b1]}) < cutoff)
        out.insert({a, b});
    }
  return out;
}

std::set<std::pair<int, int>> list_pairs_within(const State& s, const SegmentNeighbours& list, double cutoff) {
  std::set<std::pair<int, int>> out;
  const auto& x = s.nodes.x;
  const auto& y = s.nodes.y;
  for (const auto& p : list.pairs()) {
    const double shift = s.box.wrap_dx(x[p.b] - x[p.a]) - (x[p.b] - x[p.a]);
    const int a1 = list.next(p.a), b1 = list.next(p.b);
    if (segment_distance({x[p.a], y[p.a]}, {x[a1], y[a1]}, {x[p.b] + shift, y[p.b]}, {x[b1] + shift, y[b1]}) < cutoff)
      out.insert({p.a, p.b});
  }
  return out;
}
}  // namespace

TEST_CASE("Verlet list equals brute force at every step of a moving packing and across the seam") {
  auto lp = testing::load(testing::lattice_pipeline(4, 3, 24, 1.2e-5, 0.05, "verlet"));
  Simulation& sim = *lp.sim;
  SegmentNeighbours list(2e-5, 2e-5, false, false);
  sim.start();
  int checked = 0, nonempty = 0;
  bool crossed_seam = false;
  for (int block = 0; block < 30; ++block) {
    sim.run_steps(50);
    list.update(sim.state);
    const auto expected = brute_force_pairs(sim.state, 2e-5);
    CHECK(list_pairs_within(sim.state, list, 2e-5) == expected);
    ++checked;
    nonempty += !expected.empty();
    for (const auto& p : expected)
      crossed_seam |= std::abs(sim.state.nodes.x[p.first] - sim.state.nodes.x[p.second]) > 0.5 * sim.state.box.length_x;
  }
  CHECK(list.rebuilds() > 3);  // the list really was rebuilt along the way
  CHECK(nonempty >= 10);  // contacts form and break along the way
  CHECK(checked == 30);
  CHECK(crossed_seam);  // some interacting pairs straddle the periodic boundary
}

TEST_CASE("Verlet list and all-pairs give the same trajectory to the last bit") {
  auto a = testing::load(testing::lattice_pipeline(4, 3, 24, 1.2e-5, 0.05, "verlet"));
  auto b = testing::load(testing::lattice_pipeline(4, 3, 24, 1.2e-5, 0.05, "all_pairs"));
  a.sim->start(), b.sim->start();
  a.sim->run_steps(1500), b.sim->run_steps(1500);
  // Both lists are sorted the same way and pairs out of range add nothing, so the sums agree.
  CHECK(a.sim->state.nodes.x == b.sim->state.nodes.x);
  CHECK(a.sim->state.nodes.vy == b.sim->state.nodes.vy);
  CHECK(a.sim->quantity_total("bubble_pairs") > 0);
}

TEST_CASE("without walls and total momentum is conserved to round-off with contacts") {
  // Masses fixed ("initial"): with "current" masses, m changes under a moving node and sum(m v)
  // is not an invariant of the scheme (printed below, docs/model.md).
  for (const std::string mass : {"initial", "current"}) {
    json c = testing::lattice_pipeline(4, 3, 24, 1.2e-5, 0.05, "verlet");
    c["materials"]["mass"] = mass;
    auto lp = testing::load(c);
    Simulation& sim = *lp.sim;
    auto momentum = [&] {
      double px = 0, py = 0, scale = 0;
      const auto& n = sim.state.nodes;
      for (std::size_t i = 0; i < n.size(); ++i) {
        px += n.mass[i] * n.vx[i], py += n.mass[i] * n.vy[i];
        scale += n.mass[i] * std::hypot(n.vx[i], n.vy[i]);
      }
      return std::array<double, 3>{px, py, scale};
    };
    sim.start();
    const auto p0 = momentum();
    long long most_contacts = 0;
    for (int block = 0; block < 40; ++block) {
      sim.run_steps(50);
      most_contacts = std::max(most_contacts, (long long)sim.quantity_total("bubble_pairs"));
    }
    const auto p1 = momentum();
    const double drift = std::hypot(p1[0] - p0[0], p1[1] - p0[1]) / p0[2];
    MESSAGE("mass " << mass << ": momentum drift " << drift << " of sum m|v|");
    CHECK(most_contacts > 10);
    if (mass == "initial") CHECK(drift < 1e-12);
  }
}

TEST_CASE("threads: 1 and 2 agree to round-off - 2 threads reproduce themselves bit for bit") {
  auto run = [](int threads) {
    json c = testing::lattice_pipeline(4, 3, 24, 1.2e-5, 0.05, "verlet");
    c["threads"] = threads;
    auto lp = testing::load(c);
    lp.sim->start();
    lp.sim->run_steps(300);
    return lp.sim->state.nodes;
  };
  const auto one = run(1), two = run(2), again = run(2);
  CHECK(two.x == again.x);
  CHECK(two.vx == again.vx);
  double worst = 0;
  for (std::size_t i = 0; i < one.size(); ++i) worst = std::max(worst, std::hypot(one.x[i] - two.x[i], one.y[i] - two.y[i]));
  MESSAGE("largest 1- vs 2-thread position difference after 300 steps: " << worst << " m");
  // Summation order differs (per-thread buffers): differences start at ~1e-16 relative to the
  // forces and grow through the dynamics; after 300 steps they stay far below 1e-12 m.
  CHECK(worst < 1e-12);
}

TEST_CASE(
    "the moved-node test by blocks: a wrap is no move, blocks add up, the caller's answer "
    "decides") {
  auto lp = testing::load(testing::lattice_pipeline(4, 3, 24, 1.2e-5, 0.05, "verlet"));
  State& s = lp.sim->state;
  const double skin = 2e-5;
  SegmentNeighbours list(2e-5, skin, false, false);
  CHECK(list.update(s));  // the first build
  const std::size_t n = s.node_count();
  CHECK(list.moved_nodes(s, 0, n) == 0);
  // Node 3 moves just past half the skin, node 10 by exactly one period (a wrap), node 20 just
  // short of half the skin.
  s.nodes.x[3] += 0.5 * skin * 1.001;
  s.nodes.x[10] += s.box.length_x;
  s.nodes.y[20] += 0.5 * skin * 0.999;
  CHECK(list.moved_nodes(s, 0, n) == 1);
  std::size_t by_blocks = 0;
  for (std::size_t i0 = 0; i0 < n; i0 += 7)
    by_blocks += list.moved_nodes(s, i0, std::min(n, i0 + 7));
  CHECK(by_blocks == 1);
  CHECK(list.moved_nodes(s, 4, n) == 0);  // node 3 is outside the block
  // A caller that took the test itself is believed: "none moved" keeps the list...
  const bool none = false, some = true;
  CHECK_FALSE(list.update(s, nullptr, &none));
  CHECK(list.rebuilds() == 1);
  // ... and without its answer the list tests all nodes, finds node 3 and rebuilds.
  CHECK(list.update(s));
  CHECK(list.rebuilds() == 2);
  CHECK(list.moved_nodes(s, 0, n) == 0);
  CHECK(list.update(s, nullptr, &some));  // "some moved" rebuilds
}
