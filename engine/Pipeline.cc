// Pipeline loading: see Pipeline.h; the schema is documented in docs/pipeline.md.
#include "engine/Pipeline.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "engine/JsonFile.h"
#include "engine/Output.h"
#include "engine/Registry.h"
#include "engine/Scene.h"

namespace dysmal {

namespace fs = std::filesystem;

void apply_override(json& j, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError("", fmt::format("override \"{}\" is not of the form key.path=value", assignment));
  const std::string written = assignment.substr(0, eq);
  std::string key = written;
  const std::string text = assignment.substr(eq + 1);
  // Accept list indices written as forces[2].k_e as well as forces.2.k_e; a bracket must hold a
  // number and be closed, and no part of the path may be empty.
  std::string plain;
  for (std::size_t i = 0; i < key.size(); ++i) {
    if (key[i] == ']') throw ConfigError(written, fmt::format("override \"{}\": \"]\" without \"[\"", written));
    if (key[i] != '[') {
      plain += key[i];
      continue;
    }
    const auto close = key.find(']', i);
    const std::string index = close == std::string::npos ? "" : key.substr(i + 1, close - i - 1);
    if (close == std::string::npos || index.empty() || !std::all_of(index.begin(), index.end(), ::isdigit))
      throw ConfigError(written, fmt::format("override \"{}\": a list index is written [N] with a number N", written));
    plain += "." + index;
    i = close;
  }
  key = plain;
  if (key.empty() || key.front() == '.' || key.back() == '.' || key.find("..") != std::string::npos)
    throw ConfigError(written, fmt::format("override \"{}\": an empty name in the key path (a leading, trailing "
                                           "or doubled dot)", written));
  json value;
  try {
    value = json::parse(text);
  } catch (const json::parse_error&) {
    value = text;
  }
  json* node = &j;
  std::stringstream parts(key);
  std::string part;
  std::vector<std::string> names;
  while (std::getline(parts, part, '.')) names.push_back(part);
  for (std::size_t i = 0; i < names.size(); ++i) {
    const std::string& name = names[i];
    const bool index = !name.empty() && std::all_of(name.begin(), name.end(), ::isdigit);
    if (index && node->is_array()) {
      if (name.size() > 9)
        throw ConfigError(written, fmt::format("index {} is past the end of a list of {}", name, node->size()));
      const std::size_t k = std::stoul(name);
      if (k >= node->size())
        throw ConfigError(written, fmt::format("index {} is past the end of a list of {}", k, node->size()));
      node = &(*node)[k];
    } else {
      if (!node->is_object() && !node->is_null())
        throw ConfigError(written, fmt::format("\"{}\" is not inside an object", name));
      node = &(*node)[name];
    }
  }
  *node = value;
}

namespace {
long long read_run_length(Params run, double dt) {
  const bool by_duration = run.has("duration"), by_steps = run.has("steps");
  if (by_duration == by_steps) run.fail("", "give exactly one of \"duration\" (s) or \"steps\"");
  long long steps;
  if (by_duration) {
    const double duration = run.real("duration", std::nullopt, Bound::positive());
    const double exact = duration / dt;
    // A run is a whole number of steps between 1 and 1e12 (a year of this machine).
    if (!std::isfinite(exact) || exact > 1e12)
      run.fail("duration", fmt::format("{:g} s is {:.3g} steps of {:g} s: more than the limit of 1e12 steps", duration,
                                       exact, dt));
    if (exact < 0.5)
      run.fail("duration", fmt::format("{:g} s is shorter than half a step of {:g} s", duration, dt));
    steps = std::llround(exact);
    if (std::abs(exact - double(steps)) > 1e-9 * exact)
      spdlog::warn("run.duration {:g} s is {:.6g} steps of {:g} s: rounded to {} steps ({:.9g} s)", duration, exact,
                   dt, steps, double(steps) * dt);
  } else {
    steps = run.integer("steps", std::nullopt, Bound::closed(1, 1e12));
  }
  run.finish();
  return steps;
}
// A generated foam's gas at its nominal areas, plus the films its contact forces keep between
// the bubbles and along the walls, must fit in the box, or the relaxation cannot settle: the
// films are taken as d_e thick (the thickest any force keeps) and as long as half the perimeter
// of each bubble as a regular hexagon of its nominal area (6.598 R), plus both walls. Measured on
// examples/shear_small.json (docs/validation.md): the bound is 0.9877 there; 0.985 relaxes,
// 0.987 does not settle in the example's 0.05 s, 0.99 is refused. A necessary condition, then,
// not a sufficient one.
void check_room_for_films(const Simulation& sim, const std::string& where) {
  double h = 0;
  std::size_t which = 0;
  for (std::size_t i = 0; i < sim.forces.size(); ++i)
    if (sim.forces[i]->film_thickness() > h) h = sim.forces[i]->film_thickness(), which = i;
  const State& s = sim.state;
  if (h <= 0 || s.walls.size() != 2 || s.bubble_count() == 0) return;
  const double pi = std::acos(-1.0), hexagon = 2 * std::sqrt(2 * std::sqrt(3.0) * pi);
  const double lx = s.box.length_x, area = lx * (s.walls[1].y - s.walls[0].y);
  double gas = 0, film_length = 2 * lx;
  for (double r : s.bubbles.nominal_radius) gas += pi * r * r, film_length += 0.5 * hexagon * r;
  const double largest = 1 - film_length * h / area;
  if (gas / area > largest * (1 + 1e-12))
    throw ConfigError(
        where,
        fmt::format("{:.4g} leaves the films no room: at the film thickness {:g} m of forces[{}] "
                    "({}), the films between the bubbles and along the walls (about {:.3g} m "
                    "long) take {:.3g} of the box, so the gas can fill at most {:.4f} of it; the "
                    "relaxation cannot settle above that, and settles slowly close to it "
                    "(docs/validation.md)",
                    gas / area, h, which, sim.forces[which]->type, film_length,
                    film_length * h / area, largest));
}

}  // namespace

// Two forces that share a parameter (the films' k_e between bubbles and at the walls) and give it
// two values: said on stderr, once per pair and name; the run goes on (walls may have films of
// their own on purpose).
static void warn_shared_parameters(const Simulation& sim, const Params& root) {
  struct First {
    std::size_t force;
    Force::SharedParameter p;
  };
  std::vector<First> first;
  for (std::size_t i = 0; i < sim.forces.size(); ++i)
    for (const auto& p : sim.forces[i]->shared_parameters()) {
      auto it = std::find_if(first.begin(), first.end(),
                             [&](const First& f) { return f.p.name == p.name; });
      if (it == first.end()) {
        first.push_back({i, p});
      } else if (it->p.value != p.value) {
        spdlog::warn(
            "{} = {:g} {} but {} = {:g} {}: the two forces share the {} and disagree on it; "
            "give both the same value unless the difference is meant",
            root.path_of(fmt::format("forces[{}].{}", i, p.key)), p.value, p.unit,
            root.path_of(fmt::format("forces[{}].{}", it->force, it->p.key)), it->p.value,
            it->p.unit, p.name);
      }
    }
}

namespace {

// "preset" and "preset_applied": a record of what apply_preset (support/Presets.h) expanded.
void read_preset_record(Params& root) {
  root.text("description", "");
  if (root.has("preset")) {
    root.text("preset", std::nullopt);
    if (!root.has("preset_applied"))
      root.fail("preset", "this loader does not expand presets (apply_preset was not called)");
    root.raw("preset_applied");
  } else if (root.has("preset_applied")) {
    root.raw("preset_applied");  // a resolved pipeline.json whose preset was expanded before
  }
}

std::vector<std::string> read_plugin_list(Params& root) {
  std::vector<std::string> plugins;
  if (!root.has("plugins")) return plugins;
  const json& list = root.raw("plugins");
  if (!list.is_array()) root.fail("plugins", "expected a list of shared-library paths");
  for (std::size_t i = 0; i < list.size(); ++i) {
    if (!list[i].is_string())
      root.fail(fmt::format("plugins[{}]", i),
                fmt::format("expected a path, got {}", list[i].dump()));
    plugins.push_back(list[i].get<std::string>());
  }
  return plugins;
}

// The integrator, and the run's time step: its "dt", or "auto" against the forces' frequencies.
void build_integrator(Params& root, Simulation& sim, const BuildContext& ctx) {
  Params integrator = root.object("integrator", true);
  // The run's "dt" (seconds, or "auto" with "dt_safety"), read here so that it goes one way:
  // from the pipeline to the run, which hands it to the scheme at every step.
  bool automatic = false;
  double seconds = 0, safety = 0;
  if (integrator.has("dt") && integrator.raw("dt").is_string()) {
    const std::string text = integrator.text("dt", std::nullopt);
    if (text != "auto")
      integrator.fail("dt", "expected a time step in seconds or \"auto\", got \"" + text + "\"");
    automatic = true;
    safety = integrator.real("dt_safety", 0.7, Bound::above_below(0, 1));
  } else {
    seconds = integrator.real("dt", 1e-6, Bound::positive());
  }
  sim.integrator = make_integrator(integrator, ctx);
  if (automatic) {
    const double omega = sim.stiffest_frequency(), bound = sim.integrator->stability_bound();
    if (bound <= 0)
      integrator.fail("dt", fmt::format("\"auto\" needs a scheme with a stability limit; {} has none", sim.integrator->type));
    if (omega <= 0) integrator.fail("dt", "\"auto\": no force module gives a frequency estimate");
    sim.set_time_step(safety * bound / omega);
  } else {
    sim.set_time_step(seconds);
  }
}

// The observables, whose output names must be unique and none of the engine's or the driver's
// own files.
void build_observables(Params& root, Simulation& sim, const BuildContext& ctx,
                       const std::vector<std::string>& driver_files) {
  static const std::set<std::string> engine_files = {
      "pipeline.json",      "final_state.json",    "last_valid_state.json", "checkpoint.dat",
      "checkpoint.dat.tmp", "checkpoint.prev.dat", "unsettled_state.json",  "perturbations.csv"};
  std::map<std::string, std::size_t> owner;
  auto list = root.objects("observables");
  for (std::size_t i = 0; i < list.size(); ++i) {
    sim.observables.push_back(make_observable(list[i], ctx));
    for (const std::string& f : sim.observables.back()->files) {
      const std::string where = fmt::format("{}[{}].file", root.path_of("observables"), i);
      if (engine_files.count(f))
        throw ConfigError(
            where,
            fmt::format("\"{}\" is one of the engine's own output files; choose another name", f));
      if (std::find(driver_files.begin(), driver_files.end(), f) != driver_files.end())
        throw ConfigError(
            where,
            fmt::format("\"{}\" is a file this program writes itself; choose another name", f));
      if (auto it = owner.find(f); it != owner.end())
        throw ConfigError(
            where, fmt::format("\"{}\" is also written by observables[{}] ({}); give one of them "
                               "another \"file\"",
                               f, it->second, sim.observables[it->second]->type));
      owner[f] = i;
    }
  }
}

// "run" (where the driver does not set the run length itself) and "output".
void read_run_and_output(Params& root, const PipelineOptions& options, LoadedPipeline& out) {
  Simulation& sim = *out.sim;
  if (!options.read_run) {
    if (root.has("run"))
      root.fail("run", "this driver sets the run length itself (see \"protocol\"); remove \"run\"");
  } else {
    out.steps = read_run_length(root.object("run", true), sim.dt());
  }
  Params output = root.object("output");
  sim.output_dir = output.text("dir", "out/run");
  out.overwrite = output.flag("overwrite", false);
  // A run of "run" steps checkpoints every so many seconds of simulated time (in "output", since
  // it changes no physics: not hashed); a driver with its own protocol sets its own.
  if (options.read_run) {
    const double every = output.real("checkpoint_every", 0.1, Bound::non_negative());
    out.checkpoint_every = every > 0 ? std::max(1LL, std::llround(every / sim.dt())) : 0;
  } else if (output.has("checkpoint_every")) {
    output.fail("checkpoint_every",
                "this driver sets its checkpoints itself (see \"protocol\"); remove it here");
  }
  CsvFormat csv_format;
  csv_format.compress = output.flag("compress", false);
  csv_format.precision = int(output.integer("precision", 12, Bound::closed(4, 17)));
  output.finish();
  CsvWriter::set_format(csv_format);
}

// A "renumber" post-step changes which bubble a number means; a module that names bubbles by
// number (a body force's list, the per-bubble shape series) would follow other bubbles after it.
void refuse_renumbering_of_named_bubbles(const Params& root, const Simulation& sim,
                                         std::string numbered) {
  for (std::size_t i = 0; numbered.empty() && i < sim.observables.size(); ++i)
    if (sim.observables[i]->type == "bubble_shape")
      numbered = fmt::format("{}[{}] (bubble_shape)", root.path_of("observables"), i);
  for (std::size_t i = 0; i < sim.post_steps.size(); ++i)
    if (sim.post_steps[i]->type == "renumber" && !numbered.empty())
      throw ConfigError(fmt::format("{}[{}]", root.path_of("post_step"), i),
                        fmt::format("\"renumber\" changes the bubbles' numbers during the run, and "
                                    "{} names bubbles by number: leave one of them out",
                                    numbered));
}

// "guard" and "budget"; returns guard.allow_unstable_dt.
bool read_guard_and_budget(Params& root, Simulation& sim) {
  Params guard = root.object("guard");
  sim.guard.every = guard.integer("every", 10, Bound::at_least(1));
  sim.guard.intersection_every = guard.integer("intersection_every", 100, Bound::at_least(1));
  const bool allow_unstable = guard.flag("allow_unstable_dt", false);
  guard.finish();
  Params budget = root.object("budget");
  sim.budget.every = budget.integer("every", 50, Bound::at_least(0));
  budget.finish();
  // A measurement stands for budget.every steps: it must fall on a step where every post-step
  // module runs, and each must run as often.
  for (std::size_t i = 0; i < sim.post_steps.size() && sim.budget.every > 0; ++i) {
    const long long e = sim.post_steps[i]->every, e0 = sim.post_steps[0]->every;
    if (sim.budget.every % e != 0 || e != e0)
      throw ConfigError(root.path_of("budget") + ".every",
                        fmt::format("{} is not a multiple of post_step[{}].every ({}), or the "
                                    "post-step modules run at different intervals; the budget "
                                    "measures them together: choose a common multiple, or 0",
                                    sim.budget.every, i, e));
  }
  return allow_unstable;
}

// A time step above the scheme's limit for the stiffest force: loud, and refused well above it;
// above a force's measured accuracy limit: a warning.
void check_time_step(const Params& root, const Simulation& sim, bool allow_unstable) {
  const double omega = sim.stiffest_frequency(), bound = sim.integrator->stability_bound();
  if (bound > 0 && omega > 0 && omega * sim.dt() > bound) {
    const std::string what = fmt::format("dt = {:g} s gives omega*dt = {:.3g} for the stiffest force (omega = {:.3g} "
                                         "1/s), above the {} limit {:g}", sim.dt(), omega * sim.dt(), omega,
                                         sim.integrator->type, bound);
    if (omega * sim.dt() > 2 * bound && !allow_unstable)
      throw ConfigError(root.path_of("integrator") + ".dt",
                        what + "; reduce dt (or \"dt\": \"auto\"), or set guard.allow_unstable_dt to run it anyway");
    spdlog::warn("{}: expect the run to blow up", what);
  }
  for (std::size_t i = 0; i < sim.forces.size(); ++i) {
    const auto advice = sim.forces[i]->dt_advice();
    if (advice.dt > 0 && sim.dt() > advice.dt * (1 + 1e-9))
      spdlog::warn(
          "forces[{}] ({}): dt = {:g} s is above the {:g} s that {}; run as asked (a "
          "measured accuracy limit, not a stability bound)",
          i, sim.forces[i]->type, sim.dt(), advice.dt, advice.why);
  }
}

}  // namespace

LoadedPipeline load_pipeline(Params& root, const PipelineOptions& options) {
  LoadedPipeline out;
  read_preset_record(root);
  load_plugins(read_plugin_list(root), options.config_dir, root.path_of("plugins"));

  const int threads = static_cast<int>(root.integer("threads", 1, Bound::closed(1, 256)));
  out.sim = std::make_unique<Simulation>(threads);
  Simulation& sim = *out.sim;
  State& s = sim.state;
  read_materials(root.object("materials"), s);
  build_scene(root.object("scene", true), s, options.config_dir);
  s.update_masses();

  const BuildContext ctx{s, &sim.pool};
  auto force_list = root.objects("forces", true);
  if (force_list.empty()) root.fail("forces", "the pipeline lists no forces");
  std::string numbered;  // the first module that names bubbles by number, where it says so
  for (auto& p : force_list) {
    if (numbered.empty() && p.has("bubbles")) numbered = p.path_of("bubbles");
    sim.forces.push_back(make_force(p, ctx));
  }
  for (auto& f : sim.forces)
    if (auto* check = dynamic_cast<HealthCheck*>(f.get())) sim.health_checks.push_back(check);
  if (root.object("scene", true).has("foam"))
    check_room_for_films(sim, root.path_of("scene") + ".foam.packing_fraction");
  build_integrator(root, sim, ctx);
  for (auto& p : root.objects("post_step")) sim.post_steps.push_back(make_post_step(p, ctx));
  build_observables(root, sim, ctx, options.driver_files);
  refuse_renumbering_of_named_bubbles(root, sim, numbered);
  read_run_and_output(root, options, out);
  const bool allow_unstable = read_guard_and_budget(root, sim);
  check_time_step(root, sim, allow_unstable);
  warn_shared_parameters(sim, root);
  return out;
}

std::string pipeline_hash(const json& resolved) {
  json j = resolved;
  j.erase("threads");
  j.erase("output");
  // What a preset set is recorded here as "set" in a new run and as "already_in_pipeline" when
  // the run's own pipeline.json is read again (a resume): a record, the values are hashed anyway.
  j.erase("preset_applied");
  return fnv1a_hex(j.dump());
}

}  // namespace dysmal
