// Bubble break-up (issue 23): the split conserves what it claims to (poststep/Breakup.h), the
// criterion leaves a bubble below it alone, a split among neighbours crosses nothing, every
// cache of the force modules follows the changed counts, and a run that splits resumes bit for
// bit (tests/test_shear_resume.cc has the CLI side).
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "engine/Geometry.h"
#include "engine/Output.h"
#include "poststep/Breakup.h"
#include "tests/Helpers.h"

using namespace dysmal;

namespace {

// One bubble of nominal radius r, `aspect` elongated at `angle`, with masses from its lengths and
// a velocity field of a translation plus a rotation (so that momentum is not trivially zero).
State elongated(double aspect, double angle, int nodes = 64, double r = 1e-3) {
  State s;
  s.materials = Materials{};
  const Vec2 c{2e-3, 1e-3};
  const std::vector<Vec2> ring = ellipse_ring(c, r, nodes, aspect, angle);
  std::vector<Vec2> v(ring.size());
  for (std::size_t k = 0; k < ring.size(); ++k)
    v[k] = {0.01 - 5 * (ring[k].y - c.y), -0.02 + 5 * (ring[k].x - c.x)};
  s.add_bubble(ring, v, r, nominal_gas_constant(s, r));
  s.update_masses();
  return s;
}

struct Totals {
  double mass = 0, px = 0, py = 0, area = 0, gas = 0;
};
Totals totals(const State& s) {
  Totals t;
  for (std::size_t i = 0; i < s.node_count(); ++i) {
    t.mass += s.nodes.mass[i];
    t.px += s.nodes.mass[i] * s.nodes.vx[i];
    t.py += s.nodes.mass[i] * s.nodes.vy[i];
  }
  for (std::size_t b = 0; b < s.bubble_count(); ++b)
    t.area += bubble_area(s, int(b)), t.gas += s.bubbles.gas_constant[b];
  return t;
}

double longest_segment(const State& s) {
  double l = 0;
  for (std::size_t i = 0; i < s.node_count(); ++i) {
    const int j = s.next_node(int(i));
    l = std::max(l, length(s.nodes.x[j] - s.nodes.x[i], s.nodes.y[j] - s.nodes.y[i]));
  }
  return l;
}

}  // namespace

TEST_CASE("the outline stress is zero for a regular polygon and grows with elongation") {
  // A regular polygon's sum of d d^T / l is isotropic (exactly, by symmetry): zero to rounding
  // against sigma / R = 14 Pa.
  const double round = bubble_tension_stress(elongated(1.0, 0.0), 0);
  CHECK(std::abs(round) < 1e-12 * 14);
  double last = 0;
  for (double aspect : {1.2, 1.5, 2.0, 3.0}) {
    const double t = bubble_tension_stress(elongated(aspect, 0.4), 0);
    MESSAGE("aspect ", aspect, ": outline stress ", t, " Pa");
    CHECK(t > last);
    last = t;
  }
  // Rotating the bubble leaves the magnitude as it is (a tensor invariant), to rounding.
  const double t0 = bubble_tension_stress(elongated(2.0, 0.0), 0),
               t1 = bubble_tension_stress(elongated(2.0, 1.1), 0);
  CHECK(std::abs(t0 - t1) <= 1e-9 * t0);
}

TEST_CASE("a hand-made elongated bubble splits into two, conserving gas, material and momentum") {
  for (double angle : {0.0, 0.3, -1.2}) {
    State s = elongated(4.0, angle);
    const Totals before = totals(s);
    const ShapeEllipse e = bubble_ellipse(s, 0);
    const double spacing = bubble_perimeter(s, 0) / s.bubbles.count[0];
    const double longest = longest_segment(s);
    SplitOptions o;
    std::string why;
    auto parts = split_bubble(s, 0, o, &why);
    REQUIRE_MESSAGE(parts, why);
    s.replace_bubble(0, {parts->first, parts->second});
    REQUIRE(s.bubble_count() == 2);
    const Totals after = totals(s);
    // Gas amount and node masses are shared out by fractions that sum to 1: a few roundings.
    CHECK(std::abs(after.gas - before.gas) <= 1e-14 * before.gas);
    CHECK(std::abs(after.mass - before.mass) <= 1e-13 * before.mass);
    // Momentum: the common shift makes sum m v the parent's; the rounding of the sums over
    // ~100 nodes of m v of magnitude m * 0.02 m/s: 1e-12 of |m| * 0.03 m/s.
    const double p_scale = before.mass * 0.03;
    CHECK(std::abs(after.px - before.px) < 1e-12 * p_scale);
    CHECK(std::abs(after.py - before.py) < 1e-12 * p_scale);
    // Area: lost to the gap strip (gap times the cut, the cut at most the minor diameter 2b)
    // and to the parent nodes dropped within half a spacing of a cut point (at most one on each
    // side of each of a daughter's two cut points, each a triangle of base <= L and height
    // <= spacing / 2, L the longest segment): <= gap 2b + 2 * 2 * 2 * L spacing / 4. The
    // parent's other nodes are kept, so nothing else changes; nothing is gained.
    const double L = std::max(longest, spacing);
    const double bound = o.gap * 2 * e.semi_minor + 2 * L * spacing;
    const double lost = before.area - after.area;
    MESSAGE("angle ", angle, ": area lost ", lost / before.area, " of the parent's (bound ",
            bound / before.area, ", the gap strip alone ", o.gap * 2 * e.semi_minor / before.area,
            ")");
    CHECK(lost >= 0);
    CHECK(lost <= bound);
    // Nodes in proportion to perimeter, at the parent's spacing (12 at least).
    for (int b = 0; b < 2; ++b) {
      const double expect = bubble_perimeter(s, b) / spacing;
      CHECK(std::abs(s.bubbles.count[b] - expect) <= 1.0);
      CHECK(bubble_area(s, b) > 0);  // counter-clockwise, as every ring
      CHECK_FALSE(bubble_self_intersection(s, b));
    }
    // The two outlines start at least the gap apart: every node of a daughter is gap / 2 or
    // more from the cut line, on its own side.
    const Vec2 axis{std::cos(e.orientation), std::sin(e.orientation)};
    double closest[2] = {INFINITY, INFINITY};
    for (int b = 0; b < 2; ++b)
      for (int k = 0; k < s.bubbles.count[b]; ++k) {
        const int i = s.bubbles.first[b] + k;
        const double side =
            (s.nodes.x[i] - e.centroid.x) * axis.x + (s.nodes.y[i] - e.centroid.y) * axis.y;
        closest[b] = std::min(closest[b], b == 0 ? side : -side);
      }
    CHECK(closest[0] >= 0.5 * o.gap * (1 - 1e-9));
    CHECK(closest[1] >= 0.5 * o.gap * (1 - 1e-9));
    CHECK(s.topology > 1);
  }
}

TEST_CASE("with model masses a split keeps the mass per length, and momentum") {
  // Spec 4: m = rho d_e l dz, half of each segment to each node. The module's default gives the
  // daughters exactly that (the cut faces bring their films' mass); the old rule shares the
  // parent's total, so the mass per length falls by the parent's perimeter over the daughters'.
  for (double angle : {0.0, 0.3, -1.2}) {
    State s = elongated(4.0, angle);
    const double per_length = s.materials.density * s.materials.mass_thickness * s.box.depth;
    const Totals before = totals(s);
    const double parent_perimeter = bubble_perimeter(s, 0);
    CHECK(std::abs(before.mass / parent_perimeter - per_length) <= 1e-13 * per_length);
    SplitOptions model;
    model.model_mass = true;
    State split = s;
    auto parts = split_bubble(split, 0, model);
    REQUIRE(parts);
    split.replace_bubble(0, {parts->first, parts->second});
    const Totals after = totals(split);
    double perimeters = 0;
    for (int b = 0; b < 2; ++b) {
      const int f = split.bubbles.first[b], m = split.bubbles.count[b];
      perimeters += bubble_perimeter(split, b);
      for (int k = 0; k < m; ++k) {  // every node: half of each of its two segments
        const int i = f + k, ip = f + (k + m - 1) % m, in = f + (k + 1) % m;
        const double l0 = length(split.nodes.x[i] - split.nodes.x[ip],
                                 split.nodes.y[i] - split.nodes.y[ip]),
                     l1 = length(split.nodes.x[in] - split.nodes.x[i],
                                 split.nodes.y[in] - split.nodes.y[i]);
        const double expect = 0.5 * per_length * (l0 + l1);
        CHECK(std::abs(split.nodes.mass[i] - expect) <= 1e-13 * expect);
      }
    }
    // The mass grows by the cut faces' films: per_length times the added perimeter.
    const double added = perimeters - parent_perimeter;
    MESSAGE("angle ", angle, ": the daughters' perimeter is ", perimeters / parent_perimeter,
            " of the parent's; the mass grows by ", after.mass / before.mass - 1);
    CHECK(added > 0);
    CHECK(std::abs((after.mass - before.mass) - per_length * added) <= 1e-12 * before.mass);
    // Momentum: the parent's, through the common shift (rounding as in the test above).
    const double p_scale = before.mass * 0.03;
    CHECK(std::abs(after.px - before.px) < 1e-12 * p_scale);
    CHECK(std::abs(after.py - before.py) < 1e-12 * p_scale);
    // The old rule conserves the total instead, and so thins the mass per length by
    // parent_perimeter / perimeters (about 0.8 for this aspect-4 ellipse, 0.61 for a circle).
    State old = s;
    auto kept = split_bubble(old, 0, SplitOptions{});
    REQUIRE(kept);
    old.replace_bubble(0, {kept->first, kept->second});
    double old_perimeters = 0;
    for (int b = 0; b < 2; ++b) old_perimeters += bubble_perimeter(old, b);
    const double thinned = totals(old).mass / old_perimeters / per_length;
    CHECK(std::abs(thinned - parent_perimeter / old_perimeters) <= 1e-12);
    CHECK(thinned < 0.9);
    // What the guard's message reads (lightest_mass_share): 1 with model masses, and the thinned
    // share with the old rule, where every node has it.
    CHECK(std::abs(lightest_mass_share(split) - 1) <= 1e-12);
    CHECK(std::abs(lightest_mass_share(old) - thinned) <= 1e-12);
  }
}

TEST_CASE("a split carries the parent's surface material: kept segments keep their stretch") {
  for (double angle : {0.0, 0.3, -1.2}) {
    State s = elongated(4.0, angle);
    const int n = s.bubbles.count[0];
    // Uneven material, mean 1 exactly over the ring (three whole periods of a sine, rounding).
    const double pi = std::acos(-1.0);
    for (int k = 0; k < n; ++k) s.nodes.segment_weight[k] = 1 + 0.6 * std::sin(3 * 2 * pi * k / n);
    const State parent = s;
    auto stretch = [](const State& st, int b, int k) {  // (l_k / P) / (w_k / N), spec 4b
      const int f = st.bubbles.first[b], m = st.bubbles.count[b], i = f + k, j = f + (k + 1) % m;
      const double l = length(st.nodes.x[j] - st.nodes.x[i], st.nodes.y[j] - st.nodes.y[i]);
      return (l / bubble_perimeter(st, b)) / (st.nodes.segment_weight[i] / m);
    };
    auto parts = split_bubble(s, 0, SplitOptions{});
    REQUIRE(parts);
    s.replace_bubble(0, {parts->first, parts->second});
    for (int d = 0; d < 2; ++d) {
      const int m = s.bubbles.count[d], f = s.bubbles.first[d];
      double sum = 0;
      for (int k = 0; k < m; ++k) sum += s.nodes.segment_weight[f + k];
      CHECK(std::abs(sum - m) <= 1e-12 * m);  // mean 1, as spec 4b's weights
      // Segments whose two ends are consecutive parent nodes, found by their exact coordinates
      // (kept nodes are copied, not recomputed): their stretch over the parent's is one factor.
      std::vector<double> ratio;
      for (int k = 0; k < m; ++k) {
        const int i = f + k, j = f + (k + 1) % m;
        for (int q = 0; q < n; ++q)
          if (parent.nodes.x[q] == s.nodes.x[i] && parent.nodes.y[q] == s.nodes.y[i] &&
              parent.nodes.x[(q + 1) % n] == s.nodes.x[j] &&
              parent.nodes.y[(q + 1) % n] == s.nodes.y[j])
            ratio.push_back(stretch(s, d, k) / stretch(parent, 0, q));
      }
      REQUIRE(ratio.size() >= std::size_t(m) / 2);  // most of a daughter is the parent's outline
      const auto [lo, hi] = std::minmax_element(ratio.begin(), ratio.end());
      MESSAGE("angle ", angle, ", daughter ", d, ": ", ratio.size(), " of ", m,
              " segments kept; their stretch over the parent's ", *lo, " to ", *hi);
      // One factor for all of them (the daughter's total material over its perimeter), to the
      // rounding of sums over ~40 segments; the parent's own stretch spans 0.6-2.5 here.
      CHECK(*hi - *lo <= 1e-12 * *hi);
      // And near 1 (measured 1.5-1.6 %; allowed 5 %): the face gets material at its own length.
      CHECK(std::abs(*lo - 1) < 0.05);
    }
    // The module's default, "reset": the daughters' weights are 1.
    SplitOptions reset;
    reset.carry_material = false;
    auto even = split_bubble(parent, 0, reset);
    REQUIRE(even);
    for (const auto* part : {&even->first, &even->second})
      for (double w : part->weight) CHECK(w == 1.0);
  }
}

TEST_CASE("the breakup module splits a bubble above the criterion and never one below it") {
  const double aspect = 1.6;
  const double stress = bubble_tension_stress(elongated(aspect, 0.0, 40), 0);
  for (const double factor : {1.05, 0.95}) {  // critical stress 5 % above, then below, the bubble's
    json c = testing::single_bubble(40, 1e-3, aspect);
    c["post_step"] = {{{"type", "breakup"},
                       {"criterion", "stress"},
                       {"critical_stress", factor * stress},
                       {"check_every", 1}}};
    c["run"]["steps"] = 1;
    LoadedPipeline lp = testing::load(c);
    Simulation& sim = *lp.sim;
    sim.run_steps(1);
    CHECK(sim.state.bubble_count() == (factor > 1 ? 1u : 2u));
    if (factor > 1) {
      // Below it for good: the bubble relaxes towards round, and its stress only falls.
      sim.run_steps(2000);
      CHECK(sim.state.bubble_count() == 1);
    }
  }
}

namespace {
// A small walled, periodic foam (tests/ShearRunHelpers.h's tiny sweep: 12 bubbles of 24 nodes)
// with the film law between bubbles and at the walls, relaxed by the shear driver into contact.
json small_foam(const std::string& state) {
  return {{"scene", {{"box", testing::tiny_box()}, {"state", state}}},
          {"forces", testing::foam_forces()},
          {"integrator", {{"type", "euler"}, {"dt", 1e-6}}},
          {"run", {{"steps", 1}}},
          {"threads", 1},
          {"output", {{"dir", ""}}}};
}
std::string relaxed_small_foam(const std::string& dir) {
  const std::string path = testing::relax_foam(
      dir, {{"scene",
             {{"box", testing::tiny_box()},
              {"foam", {{"count", 12}, {"packing_fraction", 0.85}, {"nodes", 24}, {"seed", 3}}}}},
            {"forces", testing::foam_forces()},
            {"integrator", {{"type", "euler"}, {"dt", 1e-6}}},
            {"protocol", {{"rates", {20.0}}, {"hold", 0.001}}},
            {"foam_relaxation", {{"ramp", 0.01}, {"settle", 0.05}}},
            {"observables", json::array()}});
  REQUIRE(!path.empty());
  return path;
}
}  // namespace

TEST_CASE(
    "after a split every force module's caches follow the new counts: the forces equal a fresh "
    "build's") {
  // The neighbour lists, film candidates and wall lists of the running modules were built for 12
  // bubbles of 24 nodes; after a split they must give the forces that modules built afresh on
  // the split state give, bit for bit (the same code on the same state in the same order). Two
  // splits: one that changes the node count, then one (12 + 12 nodes from a 24-node parent) that
  // keeps it, where a cache keyed on the count alone would go stale unseen.
  const std::string base = testing::fresh_dir("breakup_cache");
  LoadedPipeline lp = testing::load(small_foam(relaxed_small_foam(base)));
  Simulation& sim = *lp.sim;
  sim.run_steps(100);
  REQUIRE(sim.quantity_total("bubble_pairs") + sim.quantity_total("wall_pairs") > 0);
  for (int round = 0; round < 2; ++round) {
    State& s = sim.state;
    int b = -1;  // the most stressed of the bubbles with the pipeline's 24 nodes
    for (int k = 0; k < int(s.bubble_count()); ++k)
      if (s.bubbles.count[k] == 24 &&
          (b < 0 || bubble_tension_stress(s, k) > bubble_tension_stress(s, b)))
        b = k;
    REQUIRE(b >= 0);
    SplitOptions o;
    if (round == 1) o.fixed_nodes = 12;  // keep the node count: 12 + 12 for the 24-node parent
    const std::size_t nodes_before = s.node_count();
    auto parts = split_bubble(s, b, o);
    REQUIRE(parts);
    s.replace_bubble(b, {parts->first, parts->second});
    if (round == 0) CHECK(s.node_count() > nodes_before);
    if (round == 1) CHECK(s.node_count() == nodes_before);
    sim.compute_forces();
    write_state_file(s, base + "/split.json");
    LoadedPipeline fresh = testing::load(small_foam(base + "/split.json"));
    fresh.sim->compute_forces();
    REQUIRE(fresh.sim->state.node_count() == s.node_count());
    int differ = 0;
    for (std::size_t i = 0; i < s.node_count(); ++i)
      differ += !testing::same_bits(s.nodes.fx[i], fresh.sim->state.nodes.fx[i]) ||
                !testing::same_bits(s.nodes.fy[i], fresh.sim->state.nodes.fy[i]);
    CHECK(differ == 0);
    CHECK(sim.quantity_total("bubble_pairs") == fresh.sim->quantity_total("bubble_pairs"));
    CHECK(sim.quantity_total("wall_pairs") == fresh.sim->quantity_total("wall_pairs"));
    if (round == 0) sim.run_steps(200);  // the caches then go on from the split state
  }
  std::filesystem::remove_all(base);
}
