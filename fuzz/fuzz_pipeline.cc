// libFuzzer target: the pipeline loader as `dysmal-run --check` drives it. The input is the
// pipeline's text, optionally followed by a NUL byte and newline-separated --set overrides.
// Everything the loader refuses must be a ConfigError or another std::exception (a message),
// never a crash, a sanitizer report or a runaway allocation. Plugins are dropped (the fuzzer
// would dlopen what it names) and scenes are held to 2e5 nodes by the fuzz build's limit.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "engine/FoamGenerator.h"
#include "engine/JsonFile.h"
#include "engine/Params.h"
#include "engine/Pipeline.h"
#include "support/Presets.h"

using namespace dysmal;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  set_scene_node_limit(2e5);
  const std::string input(reinterpret_cast<const char*>(data), size);
  const auto nul = input.find('\0');
  const std::string text = input.substr(0, nul);
  try {
    json config = json::parse(text);
    refuse_duplicate_keys(text, "fuzz.json");
    if (!config.is_object()) return 0;
    if (nul != std::string::npos) {
      std::stringstream sets(input.substr(nul + 1));
      std::string line;
      while (std::getline(sets, line)) apply_override(config, line);
    }
    if (!config.is_object()) return 0;
    config.erase("plugins");
    if (config.contains("scene") && config["scene"].is_object()) config["scene"].erase("state");
    apply_preset(config);
    json resolved;
    Params root(config, "", &resolved);
    LoadedPipeline lp = load_pipeline(root, {"", true});
    root.finish();
    (void)pipeline_hash(resolved);
  } catch (const std::exception&) {
  }
  return 0;
}
