// Hard cases for stability (spec sections 4 and 7), each short: a head-on collision at 1 m/s,
// a bubble squeezed by closing walls, and dt below and above the contact stability estimate.
// None may end with crossed segments or NaN passing unreported.
#include <doctest/doctest.h>

#include "engine/Geometry.h"
#include "tests/ContactScenes.h"

using namespace dysmal;

namespace {
// Two mirror-image bubbles (seed parameters) 15 um apart, moving towards each other.
json collision(double speed, double dt) {
  json c = testing::single_bubble(40);
  c["scene"]["bubbles"] = {
      {{"center", {-1e-3 - 7.5e-6, 0.0}}, {"radius", 1e-3}, {"nodes", 40}, {"velocity", {speed, 0.0}}},
      {{"center", {1e-3 + 7.5e-6, 0.0}}, {"radius", 1e-3}, {"nodes", 40}, {"velocity", {-speed, 0.0}}}};
  c["forces"].push_back({{"type", "segment_contact"}});
  c["integrator"] = {{"type", "euler"}, {"dt", dt}};
  c["guard"] = {{"every", 1}, {"intersection_every", 10}};
  return c;
}

std::string run_for(LoadedPipeline& lp, long long steps) {
  try {
    lp.sim->start();
    lp.sim->run_steps(steps);
  } catch (const BlowUp& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST_CASE("head-on collision of two bubbles at 1 m/s runs clean at the seed dt") {
  auto lp = testing::load(collision(1.0, 1e-6));
  double min_film = INFINITY;
  std::string error;
  for (int block = 0; block < 20 && error.empty(); ++block) {
    error = run_for(lp, 100);
    min_film = std::min(min_film, lp.sim->quantity_least("min_film_bubble"));
  }
  CHECK(error == "");
  MESSAGE("closest approach " << min_film << " m");
  CHECK(min_film > 0);
  // The viscous film (rate mu/(rho d_m l_int) ~ 2e4 1/s at 10 um) stops them in ~50 um: they
  // meet inside the viscous range and never reach the elastic one.
  CHECK(min_film < 2e-5);
}

TEST_CASE("dt at 0.9x the stability estimate runs clean - at 1.5x the guard stops it naming dt") {
  // omega = sqrt(2 k_e / (rho d_m d_e)) = 1.41e6 1/s for the seed: dt_max = 2/omega = 1.41 us.
  // (dysmal-stability-map measures the limit of this kind of scene at 1.48 dt_max, so 1.5 x is
  // just past it; 0.9 x has a wide margin.)
  const double dt_max = 2 / std::sqrt(2 * 1e5 / (1000 * 1e-5 * 1e-5));
  {
    auto lp = testing::load(collision(0.3, 0.9 * dt_max));
    CHECK(run_for(lp, 3000) == "");
  }
  {
    auto lp = testing::load(collision(0.3, 1.5 * dt_max));
    const std::string error = run_for(lp, 3000);
    MESSAGE(error);
    REQUIRE(error != "");
    CHECK(error.find("dt = 2.12e-06") != std::string::npos);
    CHECK(error.find("reduce dt") != std::string::npos);
  }
}

TEST_CASE("a bubble squeezed by two walls closing to a gap of 1.2 radii stays valid") {
  json c = testing::single_bubble(40);
  const double r = 1e-3;
  c["scene"]["box"] = {{"periodic_x", true}, {"length_x", 1e-2}, {"walls", true}, {"height_y", 2.4 * r},
                       {"wall_velocity_y", {0.05, -0.05}}};
  c["scene"]["bubbles"][0]["center"] = {5e-3, 1.2 * r};
  c["forces"].push_back({{"type", "wall_contact"}});
  c["forces"].push_back({{"type", "node_damping"}, {"rate", 1e3}});
  auto lp = testing::load(c);
  // Closing at 0.1 m/s in total from 2.4 R to 1.2 R takes 12 ms.
  CHECK(run_for(lp, 12000) == "");
  const State& s = lp.sim->state;
  CHECK(s.walls[1].y - s.walls[0].y == doctest::Approx(1.2 * r).epsilon(1e-6));
  CHECK(bubble_area(s, 0) == doctest::Approx(std::acos(-1.0) * r * r).epsilon(2e-3));
  CHECK(lp.sim->quantity_total("wall_pairs") > 10);
  CHECK(lp.sim->quantity_least("min_film_wall") > 0);
}
