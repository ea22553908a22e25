// Checkpoints, resume and the trimming of outputs: see Lifecycle.h.
#include "engine/Lifecycle.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "engine/BuildInfo.h"
#include "engine/Checkpoint.h"
#include "engine/Output.h"

namespace dysmal {

namespace {

template <class Module>
json saved_module(const Module& m) {
  return {{"type", m.type}, {"saved", m.save()}};
}

template <class List>
json saved_list(const List& modules) {
  json list = json::array();
  for (const auto& m : modules) list.push_back(saved_module(*m));
  return list;
}

// Checks that a saved module is the pipeline's `type` at `where`; returns what it saved.
const json& saved_fields(const json& entry, const std::string& type, const std::string& where) {
  const std::string saved = entry.at("type").get<std::string>();
  if (saved != type)
    throw std::runtime_error(fmt::format("{} was saved by a \"{}\" module, the pipeline has \"{}\"",
                                         where, saved, type));
  return entry.at("saved");
}

template <class List>
void restore_list(List& modules, const json& saved, const std::string& kind) {
  if (!saved.is_array() || saved.size() != modules.size())
    throw std::runtime_error(fmt::format("the checkpoint saved {} {} modules, the pipeline has {}",
                                         saved.is_array() ? saved.size() : 0, kind,
                                         modules.size()));
  for (std::size_t i = 0; i < modules.size(); ++i)
    modules[i]->restore(saved_fields(saved[i], modules[i]->type, fmt::format("{}[{}]", kind, i)));
}

int format_of(const json& c) {
  return c.contains("format") ? c.at("format").get<int>() : 1;
}

void restore_each(Simulation& sim, const json& c, int format) {
  if (format == 1) {  // observables only, by position
    const json& saved = c.at("observables");
    for (std::size_t i = 0; i < sim.observables.size() && i < saved.size(); ++i)
      sim.observables[i]->restore_format1(saved[i]);
    return;
  }
  const json& m = c.at("modules");
  restore_list(sim.forces, m.at("forces"), "forces");
  sim.integrator->restore(saved_fields(m.at("integrator"), sim.integrator->type, "integrator"));
  restore_list(sim.post_steps, m.at("post_step"), "post_step");
  restore_list(sim.observables, m.at("observables"), "observables");
}

}  // namespace

std::string checkpoint_path(const std::string& dir) {
  return dir + "/checkpoint.dat";
}

json checkpoint_payload(const Simulation& sim, const json& driver) {
  return {{"format", kCheckpointFormat},
          {"pipeline_hash", sim.pipeline_hash},
          {"engine", {{"commit", engine_commit()}, {"sources", engine_sources()}}},
          {"state", state_to_json(sim.state, true)},
          {"modules",
           {{"forces", saved_list(sim.forces)},
            {"integrator", saved_module(*sim.integrator)},
            {"post_step", saved_list(sim.post_steps)},
            {"observables", saved_list(sim.observables)}}},
          {"driver", driver}};
}

void write_run_checkpoint(const Simulation& sim, const json& driver, const std::string& path,
                          bool keep_previous) {
  const json payload = checkpoint_payload(sim, driver);
  // Files first, then the checkpoint: a kill after it finds every row up to it on disk.
  CsvWriter::flush_all();
  for (const auto& o : sim.observables) o->flush();
  if (keep_previous && std::filesystem::exists(path))
    std::filesystem::copy_file(
        path, (std::filesystem::path(path).parent_path() / "checkpoint.prev.dat").string(),
        std::filesystem::copy_options::overwrite_existing);
  write_checkpoint(path, payload);
}

namespace {
// The program that wrote a checkpoint: its driver's "program" (format 2), or the key its driver
// object was saved under (format 1).
std::string program_of(const json& c, int format) {
  if (format >= 2) return c.at("driver").value("program", "");
  if (c.contains("python")) return "python";
  if (c.contains("driver")) return "shear";
  return "";
}

// The build that wrote checkpoint c against this one (read_run_checkpoint's comment).
void check_build(const json& c, const std::string& path, const std::string& option,
                 bool allow_other_build) {
  if (!c.contains("engine")) {
    spdlog::warn(
        "{} does not name the build that wrote it (it predates that record): resuming "
        "with build {} (sources {}) unchecked",
        path, engine_commit(), engine_sources());
    return;
  }
  const json& e = c.at("engine");
  const std::string commit = e.value("commit", "unknown"), sources = e.value("sources", "");
  if (sources == engine_sources()) return;
  const std::string what = fmt::format(
      "{} was written by build {} (sources {}), and this is build {} (sources {}): the run "
      "would go on with other code, and its holds would mix two builds",
      path, commit, sources, engine_commit(), engine_sources());
  if (!allow_other_build)
    throw ConfigError(option, fmt::format("{}; resume it with the build that wrote it, or pass "
                                          "{} to go on anyway (and say so where its results are "
                                          "used)",
                                          what,
                                          option.rfind("--", 0) == 0 ? "--allow-other-build"
                                                                     : "allow_other_build=True"));
  spdlog::warn("{}; going on, as asked (allow other build)", what);
}
}  // namespace

json read_run_checkpoint(Simulation& sim, const std::string& path, const std::string& program,
                         const std::string& option, bool allow_other_build) {
  json c;
  try {
    c = read_checkpoint(path);
  } catch (const std::exception& e) {
    throw ConfigError(option, e.what());
  }
  const int format = format_of(c);
  if (format < 1 || format > kCheckpointFormat)
    throw ConfigError(option, fmt::format("{}: checkpoint format {}, which this build does not "
                                          "know (it reads formats 1 to {}); resume it with the "
                                          "build that wrote it",
                                          path, format, kCheckpointFormat));
  const std::string writer = program_of(c, format);
  if (writer != program)
    throw ConfigError(option,
                      fmt::format("{} was written by {}, not by {}: resume it with the "
                                  "program that wrote it",
                                  path, writer.empty() ? "an unknown program" : writer, program));
  if (c.at("pipeline_hash") != sim.pipeline_hash)
    throw ConfigError(
        option, fmt::format("{} was written by another pipeline (hash {} vs this "
                            "one's {})",
                            path, c.at("pipeline_hash").get<std::string>(), sim.pipeline_hash));
  check_build(c, path, option, allow_other_build);
  state_from_json(c.at("state"), sim.state, path);
  if (format == 1 && program == "python") c["driver"] = c.at("python");
  return c;
}

json restore_modules(Simulation& sim, const json& payload, const std::string& path,
                     const std::string& option) {
  try {
    restore_each(sim, payload, format_of(payload));
  } catch (const std::exception& e) {
    throw ConfigError(option, fmt::format("{}: {}", path, e.what()));
  }
  return payload.at("driver");
}

RunEnd run_to_step(Simulation& sim, long long end_step, const CheckpointPolicy& policy,
                   const std::function<json()>& driver) {
  auto save = [&] {
    if (!policy.path.empty())
      write_run_checkpoint(sim, driver(), policy.path, policy.keep_previous);
  };
  while (sim.state.step < end_step) {
    long long chunk = end_step - sim.state.step;
    if (policy.every > 0) chunk = std::min(chunk, policy.every - sim.state.step % policy.every);
    if (policy.stop_at_step >= 0)
      chunk = std::min(chunk, std::max<long long>(0, policy.stop_at_step - sim.state.step));
    if (chunk == 0) {
      save();
      return RunEnd::kStopStep;
    }
    if (sim.run_steps(chunk, policy.label) < chunk) {  // a stop signal: at a step boundary
      save();
      return RunEnd::kSignal;
    }
    if (policy.every > 0 && sim.state.step % policy.every == 0 && sim.state.step < end_step) save();
  }
  // And at the end, so that a run killed before its final files are written finishes them on
  // resume, and one with them says it is done.
  if (policy.at_end) save();
  return RunEnd::kFinished;
}

double perturb_run(Simulation& sim, long long seed, double size) {
  if (seed == 0) return 0;
  const double largest = perturb_node_positions(sim.state, std::uint64_t(seed), size);
  if (sim.output_dir.empty()) return largest;
  const std::string path = sim.output_dir + "/perturbations.csv";
  const bool fresh = !std::filesystem::exists(path);
  std::ofstream f(path, std::ios::app);
  if (!f) throw std::runtime_error("cannot write " + path);
  if (fresh)
    f << "# dysmal perturbations pipeline_hash=" << sim.pipeline_hash
      << "\nstep,time,seed,size,largest\n";
  f << fmt::format("{},{:.17g},{},{:.17g},{:.17g}\n", sim.state.step, sim.state.time, seed, size,
                   largest);
  spdlog::warn(
      "perturbation (--perturb {}): every node moved by up to {:g} m at step {} (t = {:.6g} s); "
      "recorded in {}",
      seed, size, sim.state.step, sim.state.time, path);
  return largest;
}

void trim_outputs_for_resume(const std::string& dir, long long step,
                             const std::function<bool(double)>& keep_window,
                             const std::vector<std::unique_ptr<Observable>>& observables) {
  namespace fs = std::filesystem;
  for (const auto& o : observables)
    for (const auto& name : o->files) {
      const fs::path path = fs::path(dir) / name;
      if (path.extension() != ".csv" ||
          (!fs::is_regular_file(path) && !fs::is_regular_file(path.string() + ".gz")))
        continue;
      const bool per_window =
          std::find(o->window_files.begin(), o->window_files.end(), name) != o->window_files.end();
      if (per_window)
        filter_csv_rows(path.string(), keep_window);
      else {
        filter_csv_rows(path.string(), [&](double s) { return s <= double(step); });
        check_series_reaches(path.string(), step);
      }
    }
}

}  // namespace dysmal
