// Named presets (docs/performance.md): a pipeline's top-level "preset" fills in values the
// pipeline does not give itself; what the pipeline (or --set) gives always wins. The values a
// preset set, and those it left because the pipeline had its own, are recorded under
// "preset_applied" so that --check and pipeline.json show them.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace dysmal {

struct PresetValue {
  std::string section;  // "integrator", "materials", or "forces"
  std::string type;     // for "forces": the module type it applies to (every entry of it)
  std::string key;
  nlohmann::json value;
};

struct Preset {
  std::string name, summary;
  std::vector<PresetValue> values;
};

const std::vector<Preset>& presets();
// Expands config["preset"] in place (no-op without one). Throws ConfigError naming "preset"
// for an unknown name.
void apply_preset(nlohmann::json& config);

}  // namespace dysmal
