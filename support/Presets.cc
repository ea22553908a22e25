// Presets: see Presets.h. The values and the errors they cost were measured by
// scripts/validation_study.py (docs/performance.md, "Speed against error").
#include "support/Presets.h"

#include <fmt/format.h>

#include "engine/Params.h"

namespace dysmal {

namespace {

// fast's values, the base of low_rates: films ten times softer than the seed's and a time step
// twice as long.
std::vector<PresetValue> softer_films() {
  return {{"forces", "segment_contact", "k_e", 1e4},
          {"forces", "wall_contact", "k_e", 1e4},
          {"integrator", "", "type", "euler"},
          {"integrator", "", "variant", "semi_implicit"},
          {"integrator", "", "dt", 2e-6}};
}

std::vector<PresetValue> with(std::vector<PresetValue> base, const std::vector<PresetValue>& more) {
  base.insert(base.end(), more.begin(), more.end());
  return base;
}

}  // namespace

const std::vector<Preset>& presets() {
  static const std::vector<Preset> list = {
      {"reference",
       "the validation reference: semi-implicit Euler at dt = 0.25 us, seed parameters otherwise",
       {{"integrator", "", "type", "euler"},
        {"integrator", "", "variant", "semi_implicit"},
        {"integrator", "", "dt", 2.5e-7}},
       {}},
      {"seed",
       "the seed's settings: semi-implicit Euler at dt = 1 us",
       {{"integrator", "", "type", "euler"},
        {"integrator", "", "variant", "semi_implicit"},
        {"integrator", "", "dt", 1e-6}},
       {}},
      {"seed_v1",
       "version 1 of the spec to the letter, for comparison: Eq. 4 between bubbles and at the "
       "walls, masses "
       "from current lengths, no outline redistribution, semi-implicit Euler at dt = 1 us",
       {{"forces", "segment_contact", "elastic_law", "eq4"},
        {"forces", "wall_contact", "elastic_law", "nearest"},
        {"materials", "", "mass", "current"},
        {"integrator", "", "type", "euler"},
        {"integrator", "", "variant", "semi_implicit"},
        {"integrator", "", "dt", 1e-6}},
       {"post_step"}},
      {"fast",
       // What it costs and saves is measured in docs/performance.md ("Presets"), not here.
       "films ten times softer (k_e = 1e4 Pa) and dt = 2 us: about 1.7 times the simulated time "
       "per wall hour of seed; the stress within its error of seed's at 116 1/s, but not the same "
       "physics throughout the top decade; speed and error in docs/performance.md (\"Presets\")",
       softer_films(),
       {}},
      {"low_rates",
       // Where it holds and where it does not is measured in docs/performance.md ("Round 4").
       "for wall rates of 11.6 1/s and below: films ten times softer (k_e = 1e4 Pa), dt = 2 us "
       "and outline redistribution every 4 steps (the same largest node speed, 5 m/s), about 2.4 "
       "times the simulated time per wall hour of seed there, each trajectory's stress within "
       "0.3 % of seed's at 3.67 and 1.16 1/s; not for the top decade; speed and error in "
       "docs/performance.md (\"The third run\")",
       with(softer_films(), {{"post_step", "redistribute", "every", 4},
                             {"post_step", "redistribute", "max_step", 4e-5},
                             {"budget", "", "every", 100}}),
       {}},
  };
  return list;
}

nlohmann::json presets_json() {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& p : presets()) {
    nlohmann::json values = nlohmann::json::array();
    for (const auto& v : p.values)
      values.push_back(
          {{"section", v.section}, {"type", v.type}, {"key", v.key}, {"value", v.value}});
    out.push_back(
        {{"name", p.name}, {"summary", p.summary}, {"values", values}, {"absent", p.absent}});
  }
  return out;
}

void apply_preset(nlohmann::json& config) {
  if (!config.is_object() || !config.contains("preset")) return;
  const nlohmann::json& name_value = config["preset"];
  std::vector<std::string> known;
  for (const auto& p : presets()) known.push_back(p.name);
  if (!name_value.is_string())
    throw ConfigError("preset", fmt::format("expected one of {}, got {}", fmt::join(known, ", "),
                                            name_value.dump()));
  const std::string name = name_value.get<std::string>();
  const Preset* preset = nullptr;
  for (const auto& p : presets())
    if (p.name == name) preset = &p;
  if (!preset)
    throw ConfigError(
        "preset", fmt::format("unknown preset \"{}\"; known: {}", name, fmt::join(known, ", ")));
  // A preset's values belong together (a time step fits a stiffness): a pipeline value that
  // differs from one of them is refused, naming both, rather than mixed in silently.
  nlohmann::json set = nlohmann::json::object(), same = nlohmann::json::object();
  auto fill = [&](nlohmann::json& target, const std::string& where, const PresetValue& v) {
    const std::string path = where + "." + v.key;
    if (!target.contains(v.key)) {
      target[v.key] = v.value;
      set[path] = v.value;
    } else if (target[v.key] == v.value) {
      same[path] = v.value;
    } else {
      throw ConfigError(
          path, fmt::format("the pipeline gives {} but preset \"{}\" sets {} together with its "
                            "other values; remove one of the two",
                            target[v.key].dump(), name, v.value.dump()));
    }
  };
  for (const std::string& section : preset->absent)
    if (config.contains(section))
      throw ConfigError(
          section, fmt::format("preset \"{}\" is a model without \"{}\"; remove one of the two",
                               name, section));
  for (const auto& v : preset->values) {
    if (v.section == "forces" || v.section == "post_step") {
      // a list of modules: the value goes to every entry of the type (none: nothing to set)
      if (!config.contains(v.section) || !config[v.section].is_array()) continue;
      auto& list = config[v.section];
      for (std::size_t i = 0; i < list.size(); ++i)
        if (list[i].is_object() && list[i].value("type", "") == v.type)
          fill(list[i], fmt::format("{}.{}", v.section, i), v);
    } else {
      if (!config.contains(v.section)) config[v.section] = nlohmann::json::object();
      if (!config[v.section].is_object()) continue;  // the section's own reader reports it
      fill(config[v.section], v.section, v);
    }
  }
  config["preset_applied"] = {
      {"summary", preset->summary}, {"set", set}, {"already_in_pipeline", same}};
}

}  // namespace dysmal
