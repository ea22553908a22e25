// Test helpers: build simulations from inline JSON, fresh temporary directories, run the CLI.
#pragma once

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "engine/Pipeline.h"
#include "engine/Simulation.h"

namespace dysmal::testing {

// Loads a pipeline from JSON text; resolved receives the resolved pipeline.
inline LoadedPipeline load(const json& config, json* resolved_out = nullptr) {
  json resolved;
  Params root(config, "", &resolved);
  LoadedPipeline lp = load_pipeline(root, {""});
  root.finish();
  if (resolved_out) *resolved_out = resolved;
  return lp;
}

// The ConfigError message of loading config, or "" when it loads.
inline std::string load_error(const json& config) {
  try {
    load(config);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

// A new empty directory under the system temp dir.
inline std::string fresh_dir(const std::string& name) {
  auto dir = std::filesystem::temp_directory_path() /
             ("dysmal_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  return dir.string();
}

// A pipeline of one bubble with the two bubble forces; callers edit what they need.
inline json single_bubble(int nodes, double radius = 1e-3, double aspect = 1.0) {
  return json{{"scene", {{"bubbles", {{{"center", {0.0, 0.0}}, {"radius", radius}, {"nodes", nodes},
                                       {"aspect", aspect}}}}}},
              {"forces", {{{"type", "surface_tension"}}, {{"type", "ideal_gas_pressure"}}}},
              {"integrator", {{"type", "euler"}, {"dt", 1e-6}}},
              {"run", {{"steps", 1}}},
              {"output", {{"dir", ""}}}};
}

// a and b are the same bits (0.0 and -0.0 differ, a NaN equals the same NaN).
inline bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

// What a force module reported under `name` at its last compute (Force::quantities), NaN when
// it reports no such quantity.
inline double quantity(const Force& f, const std::string& name) {
  std::vector<Quantity> q;
  f.quantities(q);
  for (const auto& [n, v] : q)
    if (name == n) return v;
  return NAN;
}

// The simulation's own force module of `type`, or nullptr.
inline Force* module_of(Simulation& sim, const std::string& type) {
  for (auto& f : sim.forces)
    if (f->type == type) return f.get();
  return nullptr;
}

// A pipeline loaded and started (observables open), with its force module of `type`, which must
// be there.
struct Started {
  LoadedPipeline lp;
  Force* module = nullptr;
};
inline Started load_started(const json& config, const std::string& type) {
  Started r{load(config)};
  r.lp.sim->start();
  r.module = module_of(*r.lp.sim, type);
  if (!r.module) throw std::runtime_error("the test's pipeline has no " + type + " module");
  return r;
}

inline int run_command(const std::string& cmd) {
  const int rc = std::system((cmd + " > /dev/null 2>&1").c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

// The tiny sweep's box (tests/ShearRunHelpers.h): 8 mm x 6 mm, periodic in x, between walls.
inline json tiny_box() {
  return {{"periodic_x", true}, {"length_x", 8e-3}, {"walls", true}, {"height_y", 6e-3}};
}
// The four forces of a walled foam, at their defaults (the film law).
inline json foam_forces() {
  return {{{"type", "surface_tension"}},
          {{"type", "ideal_gas_pressure"}},
          {{"type", "segment_contact"}},
          {{"type", "wall_contact"}}};
}

#ifdef DYSMAL_SHEAR_PATH
// Writes config (a shear pipeline with a generated foam) to dir/foam.json, relaxes it with the
// shear driver (--relax-only) and returns the relaxed state's path, or "" when the driver failed.
inline std::string relax_foam(const std::string& dir, const json& config) {
  std::filesystem::create_directories(dir);
  {
    std::FILE* f = std::fopen((dir + "/foam.json").c_str(), "w");
    if (!f) return "";
    const std::string text = config.dump(1);
    std::fwrite(text.data(), 1, text.size(), f);
    std::fclose(f);
  }
  if (run_command(std::string(DYSMAL_SHEAR_PATH) + " --config " + dir + "/foam.json --out " + dir +
                  "/relax --relax-only") != 0)
    return "";
  return dir + "/relax/relaxed_state.json";
}
#endif

}  // namespace dysmal::testing
