// Named presets (docs/performance.md): a pipeline's top-level "preset" fills in values the
// pipeline does not give itself. A preset's values belong together, so a pipeline (or --set)
// value that differs from one of them is refused with a message naming both. What a preset
// set is recorded under "preset_applied", so that --check and pipeline.json show it.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace dysmal {

struct PresetValue {
  std::string section;  // "integrator", "materials", "budget", "forces" or "post_step"
  std::string type;     // for "forces" and "post_step": the module type (every entry of it)
  std::string key;
  nlohmann::json value;
};

struct Preset {
  std::string name, summary;
  std::vector<PresetValue> values;
  std::vector<std::string> absent;  // top-level sections the preset's model has no place for
};

const std::vector<Preset>& presets();
// The table as JSON: [{name, summary, values: [{section, type, key, value}], absent}], for tools
// (workflow/scripts/make_pipeline.py) that put a preset in place of a pipeline's own values.
nlohmann::json presets_json();
// Expands config["preset"] in place (no-op without one). Throws ConfigError naming "preset"
// for an unknown name.
void apply_preset(nlohmann::json& config);

}  // namespace dysmal
