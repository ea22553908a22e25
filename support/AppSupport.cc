// Shared driver support: see AppSupport.h.
#include "support/AppSupport.h"

#include <fmt/format.h>
#include <spdlog/sinks/base_sink.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <mutex>

#include "engine/FoamGenerator.h"
#include "engine/Output.h"
#include "support/Presets.h"

namespace dysmal {

json load_config(const std::string& path, const std::vector<std::string>& overrides) {
  json config = read_json_file(path);
  if (!config.is_object())
    throw ConfigError(
        "", fmt::format("{} holds a JSON {}, but a pipeline is a JSON object ({{\"scene\": ..., "
                        "\"forces\": [...], ...}}, docs/pipeline.md)",
                        path, config.type_name()));
  for (const auto& o : overrides) apply_override(config, o);
  apply_preset(config);  // after --set: what the pipeline or the command line gives wins
  return config;
}

std::string directory_of(const std::string& path) {
  return std::filesystem::absolute(path).parent_path().string();
}

namespace {
// Results and progress (info) to stdout, warnings and errors to stderr, so that a script that
// keeps stdout still sees every problem, and `2>errors.txt` gathers them.
class SplitSink : public spdlog::sinks::base_sink<std::mutex> {
 protected:
  void sink_it_(const spdlog::details::log_msg& msg) override {
    spdlog::memory_buf_t text;
    formatter_->format(msg, text);
    const bool problem = msg.level >= spdlog::level::warn;
    if (problem) std::fflush(stdout);  // keep the two streams in order on a terminal
    std::fwrite(text.data(), 1, text.size(), problem ? stderr : stdout);
    // Every line at once, also into a file or a pipe (a batch job's log): they are few.
    std::fflush(problem ? stderr : stdout);
  }
  void flush_() override {
    std::fflush(stdout);
    std::fflush(stderr);
  }
};
}  // namespace

void install_logger() {
  static bool done = false;
  if (done) return;
  done = true;
  auto logger = std::make_shared<spdlog::logger>("", std::make_shared<SplitSink>());
  logger->set_level(spdlog::default_logger()->level());
  spdlog::set_default_logger(logger);
}

int guarded_main(const std::function<int()>& body) {
  install_logger();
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

namespace {
// A terminal gets a progress line rewritten in place; a log file (a batch job) a line a minute.
void show_progress(Simulation& sim) {
  sim.progress = true;
  sim.progress_tty = isatty(STDERR_FILENO);
}
}  // namespace

void finish_loading_for_resume(Params& root, const json& resolved, LoadedPipeline& lp,
                               const std::string& dir) {
  root.finish();
  lp.sim->pipeline_hash = pipeline_hash(resolved);
  lock_output_dir(dir);
  show_progress(*lp.sim);  // a resumed run reports its progress as a fresh one does
}

std::string finish_loading(Params& root, json& resolved, LoadedPipeline& lp, bool check,
                           bool overwrite) {
  root.finish();
  const std::string hash = pipeline_hash(resolved);
  lp.sim->pipeline_hash = hash;
  if (check) {
    std::printf("%s\n", resolved.dump(2).c_str());
    const std::string length =
        lp.steps > 0 ? fmt::format("{} steps of {:g} s; ", lp.steps, lp.sim->dt()) : "";
    std::printf("# pipeline hash %s; %s%zu bubbles, %zu nodes; %s\n", hash.c_str(), length.c_str(),
                lp.sim->state.bubble_count(), lp.sim->state.node_count(),
                lp.sim->stability_hint().c_str());
    return hash;
  }
  prepare_output_dir(lp.sim->output_dir, overwrite || lp.overwrite);
  write_file_atomic(lp.sim->output_dir + "/pipeline.json", resolved.dump(2) + "\n");
  // A generated foam: its size distribution as placed (docs/polydisperse.md), one row per bubble.
  if (resolved.contains("scene") && resolved["scene"].contains("foam")) {
    const State& s = lp.sim->state;
    std::string csv =
        fmt::format("# dysmal bubble_sizes, pipeline {}\nbubble,nominal_radius,nodes\n", hash);
    std::vector<double> radii(s.bubbles.nominal_radius);
    for (std::size_t b = 0; b < s.bubble_count(); ++b)
      csv += fmt::format("{},{:.10g},{}\n", b, s.bubbles.nominal_radius[b], s.bubbles.count[b]);
    write_file_atomic(lp.sim->output_dir + "/bubble_sizes.csv", csv);
    const auto [lo, hi] = std::minmax_element(radii.begin(), radii.end());
    const auto [nlo, nhi] = std::minmax_element(s.bubbles.count.begin(), s.bubbles.count.end());
    spdlog::info(
        "foam: {} bubbles, nominal radii {:.4g} to {:.4g} mm, polydispersity (std/mean of R) "
        "{:.4f}, "
        "{} to {} nodes; bubble_sizes.csv",
        s.bubble_count(), 1e3 * *lo, 1e3 * *hi, polydispersity(radii), *nlo, *nhi);
  }
  show_progress(*lp.sim);
  return hash;
}

}  // namespace dysmal
