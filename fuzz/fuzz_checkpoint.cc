// libFuzzer target: the checkpoint reader and what a resume does with its payload. An input
// beginning with 'P' is used as the payload behind a valid header (so the fuzzer gets past the
// checksum and reaches the state reader and the observables' restore); any other input is the
// whole file. Every input must be refused with a message or accepted, never crash.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <memory>
#include <string>

#include "engine/Checkpoint.h"
#include "engine/Output.h"
#include "engine/Params.h"
#include "engine/Pipeline.h"
#include "engine/Simulation.h"

using namespace dysmal;

namespace {
LoadedPipeline& pipeline() {
  static LoadedPipeline lp = [] {
    json c = {
        {"scene",
         {{"box", {{"periodic_x", true}, {"length_x", 0.01}, {"walls", true}, {"height_y", 0.004}}},
          {"bubbles", {{{"center", {0.0035, 0.002}}, {"radius", 1e-3}, {"nodes", 12}}}}}},
        {"forces", {{{"type", "surface_tension"}}, {{"type", "ideal_gas_pressure"}}}},
        {"integrator", {{"type", "euler"}, {"dt", 1e-6}}},
        {"observables",
         {{{"type", "wall_stress"}},
          {{"type", "velocity_profile"}},
          {{"type", "deformation"}},
          {{"type", "layering"}},
          {{"type", "health"}},
          {{"type", "energy"}}}},
        {"run", {{"steps", 1}}}};
    json resolved;
    Params root(c, "", &resolved);
    LoadedPipeline l = load_pipeline(root, {"", true});
    root.finish();
    return l;
  }();
  return lp;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path =
      "/tmp/dysmal_fuzz_checkpoint_" + std::to_string(getpid()) + ".dat";
  std::string bytes(reinterpret_cast<const char*>(data), size);
  if (!bytes.empty() && bytes[0] == 'P') {
    const std::string body = bytes.substr(1);
    bytes =
        "dysmal-checkpoint-1 " + std::to_string(body.size()) + " " + fnv1a_hex(body) + "\n" + body;
  }
  { std::ofstream(path, std::ios::binary) << bytes; }
  try {
    const json c = read_checkpoint(path);
    Simulation& sim = *pipeline().sim;
    State saved = sim.state;
    try {
      if (c.is_object() && c.contains("state"))
        state_from_json(c["state"], sim.state, "checkpoint", true);
      if (c.is_object() && c.contains("observables") && c["observables"].is_array())
        for (std::size_t i = 0; i < sim.observables.size() && i < c["observables"].size(); ++i)
          sim.observables[i]->restore(c["observables"][i]);
    } catch (const std::exception&) {
    }
    sim.state = saved;
  } catch (const std::exception&) {
  }
  return 0;
}
