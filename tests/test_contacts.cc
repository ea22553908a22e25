// Contact modules against hand calculations and invariants: viscous film force of sliding
// bubbles and of a moving wall (Eq. 3), film thickness of pressed bubbles (Eq. 4), the Verlet
// list against brute force, momentum conservation, threads.
#include <doctest/doctest.h>

#include <set>

#include "engine/Geometry.h"
#include "tests/ReferenceKernel.h"
#include "tests/ContactScenes.h"

using namespace dysmal;
using testing::rectangle;

namespace {
double total_fx(const State& s, int b) {
  double f = 0;
  for (int i = s.bubbles.first[b]; i < s.bubbles.first[b] + s.bubbles.count[b]; ++i) f += s.nodes.fx[i];
  return f;
}
}  // namespace

TEST_CASE("eq4 law: two bubbles sliding past each other feel mu U l_con dz / h (Eq. 3 by hand)") {
  const double w = 2e-3, ht = 1e-3, h = 8e-6, u = 0.2, mu = 1.8e-3, dz = 2e-3;
  const int m = 10;
  const double l = w / m;
  for (double offset : {0.0, 0.5 * l}) {
    CAPTURE(offset);
    State s;
    s.add_bubble(rectangle(0, -ht, w, ht, m), {}, 1e-3, 1);
    std::vector<Vec2> v(4 * m, Vec2{u, 0});
    s.add_bubble(rectangle(offset, h, w, ht, m), v, 1e-3, 1);
    s.update_masses();
    ThreadPool pool(1);
    auto contact = testing::make_module("segment_contact", s, pool, {{"elastic_law", "eq4"}});
    s.clear_forces();
    contact->compute(s);
    // Aligned: m facing pairs of overlap l. Offset by l/2: 2m - 1 pairs of overlap l/2, i.e.
    // w - l/2 in all. Perpendicular and end-on neighbours at the corners have zero overlap.
    const double overlap = offset == 0 ? w : w - 0.5 * l;
    CHECK(total_fx(s, 0) == doctest::Approx(mu * u * overlap * dz / h).epsilon(1e-12));
    CHECK(total_fx(s, 1) == doctest::Approx(-mu * u * overlap * dz / h).epsilon(1e-12));
    CHECK(testing::quantity(*contact, "min_film_bubble") ==
          doctest::Approx(h).epsilon(1e-9).scale(0));
  }
}

TEST_CASE("eq4 law: a bubble held against a moving wall: wall force = mu U l_con dz / l_int summed") {
  const double w = 2e-3, ht = 1e-3, u = 0.3, mu = 1.8e-3, dz = 2e-3;
  const int m = 16;
  // A rectangle whose bottom side is tilted slightly: film from 6 to 9 um along it.
  State s = testing::tilted_bubble_on_wall(u, w, ht, m);
  ThreadPool pool(1);
  auto wall = testing::make_module("wall_contact", s, pool, {{"elastic_law", "nearest"}});
  s.clear_forces();
  wall->compute(s);
  double expected = 0;  // by hand: segment k's nearer end is node k, at 6 + 3k/m um
  for (int k = 0; k < m; ++k) expected += mu * u * (w / m) * dz / (6e-6 + 3e-6 * k / m);
  // The vertical side starting at the bottom-right corner also has its end within range but
  // zero projected length, so it adds nothing.
  CHECK(-s.walls[0].viscous_fx == doctest::Approx(expected).epsilon(1e-12));
  CHECK(total_fx(s, 0) == doctest::Approx(expected).epsilon(1e-12));
  CHECK(s.walls[1].viscous_fx == 0);
  CHECK(s.walls[0].elastic_fy < 0);  // pressed down by the bubble it pushes up
}

TEST_CASE("two bubbles pressed by a known force settle at the film thickness of Eq. 4") {
  // Each node of the flat facet balances its pressure, the body force on its mass and the film:
  // k_e (1 - h/d_e) = dp + rho d_m a  =>  h = d_e (1 - (dp + rho d_m a) / k_e).
  const double k_e = 1e3, d_e = 1e-5, a = 300.0, rho_dm = 1000 * 1e-5;
  auto lp = testing::load(testing::pressed_pair_pipeline(k_e, a));
  Simulation& sim = *lp.sim;
  sim.start();
  // Measured at 24 ms, not later: the facing facets (node against node) are an unstable
  // equilibrium of the discrete film law. Rounding noise slides the bubbles along each other,
  // growing 20 to 90 times per 4 ms from 1e-14..1e-10 m, then drifting at about 0.15 um/ms;
  // near 40 ms (a relative slide of about 7 um, a tenth of a segment) the film jumps by 4 % of
  // the compression (measured; docs/contacts.md, "Facing facets"). At 24 ms the film has
  // settled (it changes by under 1e-11 m per ms) and the slide is under 2 um.
  sim.run_steps(23000);
  const double film_before = sim.quantity_least("min_film_bubble");
  sim.run_steps(1000);
  const State& s = sim.state;
  const double slide = bubble_centroid(s, 1).y - bubble_centroid(s, 0).y;
  const double dp = s.bubbles.gas_constant[0] / (bubble_area(s, 0) * s.box.depth) - s.materials.p_out;
  const double predicted = d_e * (1 - (dp + rho_dm * a) / k_e);
  MESSAGE("film " << sim.quantity_least("min_film_bubble") << " m, predicted " << predicted
                  << " m, dp " << dp << ", bubbles slid " << slide << " m along each other");
  // Settled: the film changed by less than 1e-3 of the compression over the last millisecond.
  CHECK(std::abs(sim.quantity_least("min_film_bubble") - film_before) < 1e-3 * (d_e - predicted));
  // The nodes of the two facets face each other (mirror-image bubbles), so the facet is flat and
  // uniform; measured agreement is 0.01 % of the compression d_e - h, the tolerance is 1 %. (With
  // the facets' nodes staggered, the film is corrugated: docs/contacts.md.)
  // An absolute bound: doctest's Approx adds 1 to its scale, which made the earlier relative form
  // pass for any film of micrometres.
  CHECK(std::abs(sim.quantity_least("min_film_bubble") - predicted) < 0.01 * (d_e - predicted));
}

TEST_CASE("wall elastic law: nearest node by halves (spec) and per node (variant) and by hand") {
  State s = testing::walled_state();
  // A quadrilateral whose bottom side, ends at 4 and 8 um, faces the bottom wall; its sides are
  // vertical (zero projected length, so no wall force) and its top is far away.
  const double l = 2e-4;
  s.add_bubble({{1e-3, 4e-6}, {1e-3 + l, 8e-6}, {1e-3 + l, 1e-3}, {1e-3, 1e-3}}, {}, 1e-3, 1);
  s.update_masses();
  const double k_e = 1e5, d_e = 1e-5, dz = 2e-3;
  for (const std::string law : {"nearest", "per_node"}) {
    ThreadPool pool(1);
    auto wall = testing::make_module("wall_contact", s, pool, {{"elastic_law", law}});
    s.clear_forces();
    wall->compute(s);
    if (law == "nearest") {  // k_e l dz (1 - 4/10), half to each node
      CHECK(s.nodes.fy[0] == doctest::Approx(0.5 * k_e * l * dz * 0.6).epsilon(1e-12));
      CHECK(s.nodes.fy[1] == doctest::Approx(0.5 * k_e * l * dz * 0.6).epsilon(1e-12));
    } else {  // each node: k_e (l/2) dz (1 - h_i/d_e)
      CHECK(s.nodes.fy[0] == doctest::Approx(0.5 * k_e * l * dz * (1 - 4e-6 / d_e)).epsilon(1e-12));
      CHECK(s.nodes.fy[1] == doctest::Approx(0.5 * k_e * l * dz * (1 - 8e-6 / d_e)).epsilon(1e-12));
    }
    CHECK(-s.walls[0].elastic_fy == doctest::Approx(s.nodes.fy[0] + s.nodes.fy[1]).epsilon(1e-12));
  }
}
