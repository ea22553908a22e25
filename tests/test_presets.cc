// Presets fill in what a pipeline leaves out, never override what it gives, say what they did,
// and refuse unknown names naming the path.
#include <doctest/doctest.h>

#include "engine/Params.h"
#include "engine/Pipeline.h"
#include "support/Presets.h"

using namespace dysmal;

namespace {
json one_bubble() {
  return {{"scene", {{"bubbles", {{{"center", {0.0, 0.0}}, {"radius", 1e-3}, {"nodes", 20}}}}}},
          {"forces", {{{"type", "surface_tension"}}, {{"type", "ideal_gas_pressure"}}}},
          {"integrator", {{"type", "euler"}}},
          {"run", {{"steps", 1}}},
          {"output", {{"dir", ""}}}};
}
}  // namespace

TEST_CASE("a preset fills in absent values and keeps the pipeline's own") {
  json c = one_bubble();
  c["preset"] = "reference";
  apply_preset(c);
  CHECK(c["integrator"]["dt"] == 2.5e-7);
  CHECK(c["integrator"]["variant"] == "semi_implicit");
  CHECK(c["preset_applied"]["set"].contains("integrator.dt"));

  // A value the pipeline gives that differs from the preset's is refused, naming its path.
  json own = one_bubble();
  own["preset"] = "reference";
  own["integrator"]["dt"] = 5e-7;
  try {
    apply_preset(own);
    FAIL("no error");
  } catch (const ConfigError& e) {
    CHECK(e.path() == "integrator.dt");
    CHECK(std::string(e.what()).find("2.5e-07") != std::string::npos);
  }
  json equal = one_bubble();
  equal["preset"] = "reference";
  equal["integrator"]["dt"] = 2.5e-7;
  CHECK_NOTHROW(apply_preset(equal));

  // The expanded pipeline loads, and its resolved form records the preset.
  json resolved;
  Params root(c, "", &resolved);
  auto lp = load_pipeline(root, {""});
  root.finish();
  CHECK(lp.sim->dt() == 2.5e-7);
  CHECK(resolved["preset"] == "reference");
  CHECK(resolved.contains("preset_applied"));
}

TEST_CASE(
    "every preset loads on a minimal pipeline; fast and low_rates set k_e of every contact "
    "module") {
  for (const auto& p : presets()) {
    json c = one_bubble();
    c["forces"].push_back({{"type", "segment_contact"}});
    c["forces"].push_back({{"type", "segment_contact"}, {"viscosity", 0.0}});
    c["preset"] = p.name;
    apply_preset(c);
    json resolved;
    Params root(c, "", &resolved);
    CHECK_NOTHROW(load_pipeline(root, {""}));
    CHECK_NOTHROW(root.finish());
    if (p.name == "fast") {
      CHECK(c["forces"][2]["k_e"] == 1e4);
      CHECK(c["forces"][3]["k_e"] == 1e4);
      CHECK(c["integrator"]["dt"] == 2e-6);
    }
    if (p.name == "low_rates") {  // the values docs/performance.md measured (Round 4)
      CHECK(c["forces"][2]["k_e"] == 1e4);
      CHECK(c["forces"][3]["k_e"] == 1e4);
      CHECK(c["integrator"]["dt"] == 2e-6);
      CHECK(c["budget"]["every"] == 100);
    }
  }
}

TEST_CASE("an unknown preset is refused naming the path and the known ones") {
  json c = one_bubble();
  c["preset"] = "fats";
  try {
    apply_preset(c);
    FAIL("no error");
  } catch (const ConfigError& e) {
    CHECK(e.path() == "preset");
    CHECK(std::string(e.what()).find("fast") != std::string::npos);
  }
  json raw = one_bubble();
  raw["preset"] = "reference";  // not expanded: the loader says so instead of ignoring it
  json resolved;
  Params root(raw, "", &resolved);
  CHECK_THROWS_AS(load_pipeline(root, {""}), ConfigError);
}

TEST_CASE("seed_v1 runs version 1 of the spec and refuses a pipeline with post-step modules") {
  json c = one_bubble();
  c["forces"].push_back({{"type", "segment_contact"}});
  c["preset"] = "seed_v1";
  json plain = c;
  apply_preset(plain);
  CHECK(plain["forces"][2]["elastic_law"] == "eq4");
  CHECK(plain["materials"]["mass"] == "current");
  c["post_step"] = {{{"type", "redistribute"}}};
  try {
    apply_preset(c);
    FAIL("no error");
  } catch (const ConfigError& e) {
    CHECK(e.path() == "post_step");
  }
}

TEST_CASE("a preset sets post-step modules by type and refuses a differing value naming its path") {
  json c = one_bubble();
  c["post_step"] = json::array({{{"type", "redistribute"}}});
  c["preset"] = "low_rates";
  apply_preset(c);
  CHECK(c["post_step"][0]["every"] == 4);
  CHECK(c["post_step"][0]["max_step"] == 4e-5);
  CHECK(c["preset_applied"]["set"].contains("post_step.0.every"));
  json resolved;
  Params root(c, "", &resolved);
  CHECK_NOTHROW(load_pipeline(root, {""}));

  json own = one_bubble();
  own["post_step"] = json::array({{{"type", "redistribute"}, {"max_step", 5e-6}}});
  own["preset"] = "low_rates";
  try {
    apply_preset(own);
    FAIL("no error");
  } catch (const ConfigError& e) {
    CHECK(e.path() == "post_step.0.max_step");
  }
}
