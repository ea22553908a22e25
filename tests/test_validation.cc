// Bad pipelines: each validation rule gives one message that names the JSON path and the value,
// before any work starts; --check prints the resolved pipeline; outputs are never overwritten.
#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>

#include "engine/Output.h"
#include "tests/Helpers.h"

using namespace dysmal;
using testing::load_error;
using testing::single_bubble;

namespace {
bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}
}  // namespace

TEST_CASE("the base pipeline loads (so each error below comes from its one change)") {
  CHECK(load_error(single_bubble(10)) == "");
}

TEST_CASE("wrong type names the path and the value") {
  json c = single_bubble(10);
  c["materials"]["density"] = "heavy";
  const auto e = load_error(c);
  CHECK(contains(e, "materials.density"));
  CHECK(contains(e, "expected a number"));
  CHECK(contains(e, "\"heavy\""));
  c = single_bubble(10);
  c["integrator"]["dt"] = "fast";
  CHECK(contains(load_error(c), "integrator.dt: expected a time step in seconds or \"auto\", got \"fast\""));
  c = single_bubble(10);
  c["scene"]["bubbles"][0]["nodes"] = 12.5;
  CHECK(contains(load_error(c), "scene.bubbles[0].nodes: expected an integer"));
  c = single_bubble(10);
  c["forces"] = json::object();
  CHECK(contains(load_error(c), "forces: expected a list of objects"));
}

TEST_CASE("unknown keys are refused with the nearest valid key suggested") {
  json c = single_bubble(10);
  c["materials"]["surface_tensoin"] = 0.02;
  auto e = load_error(c);
  CHECK(contains(e, "materials.surface_tensoin"));
  CHECK(contains(e, "did you mean \"surface_tension\""));
  c = single_bubble(10);
  c["integrator"]["dtt"] = 1e-6;
  CHECK(contains(load_error(c), "integrator.dtt: unknown key (did you mean \"dt\"?)"));
  c = single_bubble(10);
  c["runn"] = {{"steps", 3}};
  e = load_error(c);
  CHECK(contains(e, "runn: unknown key"));
}

TEST_CASE("missing required values are named") {
  json c = single_bubble(10);
  c["scene"]["bubbles"][0].erase("radius");
  CHECK(contains(load_error(c), "scene.bubbles[0].radius: required number is missing"));
  c = single_bubble(10);
  c.erase("integrator");
  CHECK(contains(load_error(c), "integrator: required object is missing"));
  c = single_bubble(10);
  c["run"] = json::object();
  CHECK(contains(load_error(c), "run: give exactly one of"));
}

TEST_CASE("out-of-range values are named with the allowed range") {
  json c = single_bubble(10);
  c["materials"]["surface_tension"] = -0.014;
  auto e = load_error(c);
  CHECK(contains(e, "materials.surface_tension: must be >= 0, got -0.014"));
  c = single_bubble(10);
  c["integrator"]["dt"] = 0;
  CHECK(contains(load_error(c), "integrator.dt: must be > 0, got 0"));
  c = single_bubble(10);
  c["integrator"]["dt"] = -1e-6;
  CHECK(contains(load_error(c), "integrator.dt: must be > 0"));
  c = single_bubble(10);
  c["scene"]["bubbles"][0]["nodes"] = 2;
  CHECK(contains(load_error(c), "scene.bubbles[0].nodes: must be in [3, 10000], got 2"));
  c = single_bubble(10);
  c["integrator"]["variant"] = "semi-implicit";
  CHECK(contains(load_error(c), "did you mean \"semi_implicit\""));
}

TEST_CASE("an unknown module type lists the known ones") {
  json c = single_bubble(10);
  c["forces"][0]["type"] = "surface_tensio";
  auto e = load_error(c);
  CHECK(contains(e, "forces[0].type: unknown force type \"surface_tensio\""));
  CHECK(contains(e, "did you mean \"surface_tension\""));
  CHECK(contains(e, "ideal_gas_pressure"));
  c = single_bubble(10);
  c["integrator"]["type"] = "rk4";
  e = load_error(c);
  CHECK(contains(e, "integrator.type: unknown integrator type \"rk4\""));
  CHECK(contains(e, "velocity_verlet"));
  c = single_bubble(10);
  c["observables"] = {{{"type", "stress"}}};
  CHECK(contains(load_error(c), "observables[0].type: unknown observable type"));
}

TEST_CASE("bubbles that do not fit the box are refused") {
  json c = single_bubble(10);
  c["scene"]["box"] = {{"walls", true}, {"height_y", 1.5e-3}};
  c["scene"]["bubbles"][0]["center"] = {0.0, 1e-3};
  CHECK(contains(load_error(c), "scene.bubbles[0]: bubble spans y ="));
  c = single_bubble(10);
  c["scene"]["box"] = {{"periodic_x", true}, {"length_x", 1.9e-3}};
  CHECK(contains(load_error(c), "not less than the periodic length"));
  c = single_bubble(10);
  c["scene"]["box"] = {{"periodic_x", true}};
  CHECK(contains(load_error(c), "scene.box.length_x: required number is missing"));
}

TEST_CASE("a plugin that cannot be loaded is named") {
  json c = single_bubble(10);
  c["plugins"] = {"/nonexistent/libnothing.so"};
  auto e = load_error(c);
  CHECK(contains(e, "plugins[0]: cannot load plugin \"/nonexistent/libnothing.so\""));
}

TEST_CASE("an existing output directory is not overwritten unless asked") {
  const std::string dir = testing::fresh_dir("exists");
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/result.csv") << "precious\n";
  CHECK_THROWS_WITH_AS(prepare_output_dir(dir, false), doctest::Contains("already exists"), ConfigError);
  CHECK_NOTHROW(prepare_output_dir(dir, true));
  std::ifstream in(dir + "/result.csv");
  std::string line;
  std::getline(in, line);
  CHECK(line == "precious");
  std::filesystem::remove_all(dir);
}

TEST_CASE("dysmal-run: bad input exits non-zero before work - --check prints resolved defaults") {
  const std::string dir = testing::fresh_dir("cli");
  std::filesystem::create_directories(dir);
  json c = single_bubble(10);
  c["output"]["dir"] = dir + "/out";
  c["integrator"]["dt"] = -1;
  std::ofstream(dir + "/bad.json") << c.dump();
  const std::string run = std::string(DYSMAL_RUN_PATH);
  CHECK(testing::run_command(run + " --config " + dir + "/bad.json") == 2);
  CHECK_FALSE(std::filesystem::exists(dir + "/out"));  // no work started, nothing written

  c["integrator"]["dt"] = 1e-6;
  std::ofstream(dir + "/good.json") << c.dump();
  const int rc = std::system((run + " --check --config " + dir + "/good.json > " + dir + "/check.txt 2>&1").c_str());
  CHECK(rc == 0);
  std::ifstream in(dir + "/check.txt");
  std::stringstream text;
  text << in.rdbuf();
  CHECK(contains(text.str(), "\"variant\": \"semi_implicit\""));  // a default, filled in
  CHECK(contains(text.str(), "\"p_out\": 100000.0"));
  CHECK(contains(text.str(), "pipeline hash"));
  CHECK_FALSE(std::filesystem::exists(dir + "/out"));

  CHECK(testing::run_command(run + " --config " + dir + "/good.json") == 0);
  CHECK(std::filesystem::exists(dir + "/out/pipeline.json"));
  CHECK(std::filesystem::exists(dir + "/out/final_state.json"));
  // Second run into the same directory: refused.
  CHECK(testing::run_command(run + " --config " + dir + "/good.json") == 2);
  CHECK(testing::run_command(run + " --overwrite --config " + dir + "/good.json") == 0);
  std::filesystem::remove_all(dir);
}

TEST_CASE("dt \"auto\" picks safety x limit / stiffest frequency and refuses forward Euler") {
  json c = single_bubble(20);
  c["forces"].push_back({{"type", "segment_contact"}});
  c["integrator"] = {{"type", "euler"}, {"dt", "auto"}, {"dt_safety", 0.5}};
  auto lp = testing::load(c);
  // The contact estimate sqrt(2 k_e / (rho d_m d_e)) = 1.414e6 1/s dominates the seed values.
  const double omega = std::sqrt(2 * 1e5 / (1000 * 1e-5 * 1e-5));
  CHECK(lp.sim->dt() == doctest::Approx(0.5 * 2 / omega).epsilon(1e-12));
  c["integrator"]["variant"] = "forward";
  CHECK(contains(load_error(c), "integrator.dt: \"auto\" needs a scheme with a stability limit"));
  c["integrator"] = {{"type", "velocity_verlet"}, {"dt", "soon"}};
  CHECK(contains(load_error(c), "integrator.dt: expected a time step in seconds or \"auto\""));
}

TEST_CASE("--set overrides: dotted paths and list indices in either form and JSON or string values") {
  json c = single_bubble(10);
  c["forces"].push_back({{"type", "segment_contact"}});
  apply_override(c, "forces.2.k_e=3e4");
  CHECK(c["forces"][2]["k_e"] == 3e4);
  apply_override(c, "forces[2].split=\"lever\"");
  CHECK(c["forces"][2]["split"] == "lever");
  apply_override(c, "output.dir=out/x");  // not JSON: taken as a string
  CHECK(c["output"]["dir"] == "out/x");
  CHECK_THROWS_WITH_AS(apply_override(c, "forces.7.k_e=1"), doctest::Contains("past the end"), ConfigError);
  CHECK_THROWS_WITH_AS(apply_override(c, "no_equals_sign"), doctest::Contains("key.path=value"), ConfigError);
}
