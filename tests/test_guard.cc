// The blow-up guard (spec section 7): an unstable run stops with a message naming step, time,
// bubble and dt, writes the last valid state, and the CLI exits non-zero.
#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>

#include "engine/Geometry.h"
#include "engine/Output.h"
#include "tests/Helpers.h"

using namespace dysmal;

namespace {
// The breathing mode has omega ~ 1.4e5 1/s (IdealGasPressure::max_frequency); dt = 5e-5 s gives
// omega*dt ~ 7, far past the symplectic limit 2, and a 3 % compressed start excites it.
json unstable(const std::string& dir) {
  json c = testing::single_bubble(16, 0.97e-3);
  c["scene"]["bubbles"][0]["nominal_radius"] = 1e-3;
  c["integrator"]["dt"] = 5e-5;
  c["run"] = {{"steps", 2000}};
  c["guard"] = {{"every", 1}, {"intersection_every", 5}};
  c["output"]["dir"] = dir;
  return c;
}
}  // namespace

TEST_CASE("an unstable run is stopped with a clear message and its last valid state") {
  const std::string dir = testing::fresh_dir("guard");
  auto lp = testing::load(unstable(dir));
  prepare_output_dir(dir, false);
  std::string message;
  try {
    lp.sim->start();
    lp.sim->run_steps(2000);
  } catch (const BlowUp& e) {
    message = e.what();
  }
  REQUIRE(message != "");
  MESSAGE(message);
  CHECK(message.find("run stopped at step") != std::string::npos);
  CHECK(message.find("bubble 0") != std::string::npos);
  CHECK(message.find("dt = 5e-05") != std::string::npos);
  CHECK(message.find("reduce dt") != std::string::npos);
  CHECK(lp.sim->state.step < 2000);
  // The saved state is valid: finite, positive area, not self-intersecting.
  std::ifstream in(dir + "/last_valid_state.json");
  REQUIRE(in);
  State saved;
  state_from_json(json::parse(in), saved, "last_valid_state.json");
  CHECK(saved.step < lp.sim->state.step);
  CHECK(saved.step % 5 == 0);
  for (double x : saved.nodes.x) CHECK(std::isfinite(x));
  CHECK(bubble_area(saved, 0) > 0);
  CHECK_FALSE(bubble_self_intersection(saved, 0).has_value());
  std::filesystem::remove_all(dir);
}

TEST_CASE("dysmal-run exits with status 3 on a blow-up") {
  const std::string dir = testing::fresh_dir("guard_cli");
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/unstable.json") << unstable(dir + "/out").dump();
  CHECK(testing::run_command(std::string(DYSMAL_RUN_PATH) + " --config " + dir + "/unstable.json") == 3);
  CHECK(std::filesystem::exists(dir + "/out/last_valid_state.json"));
  std::filesystem::remove_all(dir);
}

TEST_CASE("self-intersection and inverted bubbles are detected") {
  State s;
  // A bow tie: segments 0 and 2 cross.
  s.add_bubble({{0, 0}, {1e-3, 1e-3}, {1e-3, 0}, {0, 1e-3}}, {}, 1e-3, 1);
  CHECK(bubble_self_intersection(s, 0).has_value());
  State t;
  t.add_bubble({{0, 0}, {0, 1e-3}, {1e-3, 1e-3}, {1e-3, 0}}, {}, 1e-3, 1);  // clockwise
  CHECK(bubble_area(t, 0) < 0);
  CHECK_FALSE(bubble_self_intersection(t, 0).has_value());
}
