// Shared driver support: see AppSupport.h.
#include "engine/AppSupport.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "engine/Output.h"
#include "engine/Presets.h"

namespace dysmal {

json load_config(const std::string& path, const std::vector<std::string>& overrides) {
  json config = read_json_file(path);
  if (!config.is_object())
    throw ConfigError("", fmt::format("{} holds a JSON {}, but a pipeline is a JSON object ({{\"scene\": ..., "
                                      "\"forces\": [...], ...}}, docs/pipeline.md)", path, config.type_name()));
  for (const auto& o : overrides) apply_override(config, o);
  apply_preset(config);  // after --set: what the pipeline or the command line gives wins
  return config;
}

std::string directory_of(const std::string& path) {
  return std::filesystem::absolute(path).parent_path().string();
}

int guarded_main(const std::function<int()>& body) {
  try {
    return body();
  } catch (const ConfigError& e) {
    spdlog::error("{}", e.what());
    return kBadConfig;
  } catch (const BlowUp& e) {
    spdlog::error("{}", e.what());
    return kBlowUp;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return kFailure;
  }
}

std::string finish_loading(Params& root, json& resolved, LoadedPipeline& lp, bool check,
                           bool overwrite) {
  root.finish();
  const std::string hash = pipeline_hash(resolved);
  lp.sim->pipeline_hash = hash;
  if (check) {
    std::printf("%s\n", resolved.dump(2).c_str());
    const std::string length = lp.steps > 0 ? fmt::format("{} steps of {:g} s; ", lp.steps, lp.sim->dt()) : "";
    std::printf("# pipeline hash %s; %s%zu bubbles, %zu nodes; %s\n", hash.c_str(), length.c_str(),
                lp.sim->state.bubble_count(), lp.sim->state.node_count(),
                lp.sim->stability_hint().c_str());
    return hash;
  }
  prepare_output_dir(lp.sim->output_dir, overwrite || lp.overwrite);
  write_file_atomic(lp.sim->output_dir + "/pipeline.json", resolved.dump(2) + "\n");
  lp.sim->progress = isatty(STDERR_FILENO);
  return hash;
}

}  // namespace dysmal
