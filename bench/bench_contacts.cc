// Benchmark (not a test): a pack of 240 bubbles x 40 nodes at packing fraction 0.93, inflated
// into place, then stepped with all the model's forces; prints steps/s, node-steps/s and the
// share of time per module for 1 and 2 threads. Usage: bench_contacts [steps] [bubbles]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "engine/Output.h"

#include "engine/Geometry.h"
#include "engine/Pipeline.h"
#include "engine/Scene.h"

using namespace dysmal;

namespace {
double g_skin = 5e-5;

json pipeline(int bubbles, int threads, double rate_damping) {
  const double lx = 47e-3 * bubbles / 240.0;
  json forces = {{{"type", "surface_tension"}}, {{"type", "ideal_gas_pressure"}},
                 {{"type", "segment_contact"}, {"skin", g_skin}}, {{"type", "wall_contact"}}};
  if (rate_damping > 0) forces.push_back({{"type", "node_damping"}, {"rate", rate_damping}});
  return {{"threads", threads},
          {"scene", {{"box", {{"periodic_x", true}, {"length_x", lx}, {"walls", true}, {"height_y", 17.25e-3}}},
                     {"foam", {{"count", bubbles}, {"packing_fraction", 0.93}, {"seed", 1}}}}},
          {"forces", forces},
          {"integrator", {{"type", "euler"}, {"dt", 1e-6}}},
          {"run", {{"steps", 1}}},
          {"output", {{"dir", ""}}}};
}

LoadedPipeline load(const json& c) {
  json resolved;
  Params root(c, "", &resolved);
  auto lp = load_pipeline(root, {""});
  root.finish();
  return lp;
}

// Inflates the generated foam: gas constants ramp from the rings' own equilibrium to nominal.
State relaxed_pack(int bubbles) {
  auto lp = load(pipeline(bubbles, 2, 3e3));
  Simulation& sim = *lp.sim;
  State& s = sim.state;
  std::vector<double> target = s.bubbles.gas_constant, start(target.size());
  for (std::size_t b = 0; b < s.bubble_count(); ++b)
    start[b] = s.materials.p_out * bubble_area(s, int(b)) * s.box.depth;
  sim.start();
  const int ramp = 60, block = 1000;
  for (int k = 1; k <= ramp; ++k) {
    const double f = double(k) / ramp;
    for (std::size_t b = 0; b < target.size(); ++b) s.bubbles.gas_constant[b] = start[b] + f * (target[b] - start[b]);
    sim.run_steps(block);
  }
  sim.run_steps(10000);
  double worst = 0;
  for (std::size_t b = 0; b < s.bubble_count(); ++b)
    worst = std::max(worst, std::abs(bubble_area(s, int(b)) / (std::acos(-1.0) * std::pow(s.bubbles.nominal_radius[b], 2)) - 1));
  std::printf("relaxed pack: %zu bubbles, %zu nodes, kinetic energy %.3g J, worst area deviation %.2e, "
              "%lld bubble contacts, %lld wall contacts\n",
              s.bubble_count(), s.node_count(), kinetic_energy(s), worst, s.contacts.bubble_pairs,
              s.contacts.wall_pairs);
  return s;
}
}  // namespace

int main(int argc, char** argv) {
  const long long steps = argc > 1 ? std::atoll(argv[1]) : 2000;
  const int bubbles = argc > 2 ? std::atoi(argv[2]) : 240;
  if (argc > 3) g_skin = std::atof(argv[3]);
  // The relaxed pack is cached in the working directory (it is deterministic).
  const std::string cache = "bench_pack_" + std::to_string(bubbles) + ".json";
  State pack;
  if (std::filesystem::exists(cache)) {
    pack = load(pipeline(bubbles, 1, 0)).sim->state;
    std::ifstream in(cache);
    state_from_json(json::parse(in), pack, cache);
  } else {
    pack = relaxed_pack(bubbles);
    write_state_file(pack, cache);
  }
  for (int threads : {1, 2}) {
    auto lp = load(pipeline(bubbles, threads, 0));
    Simulation& sim = *lp.sim;
    sim.state.nodes = pack.nodes;
    sim.state.bubbles = pack.bubbles;
    // Shear at 116 1/s so that the lists are rebuilt as in a run.
    const double u = 116 * 17.25e-3;
    sim.state.walls[0].velocity_x = -0.5 * u;
    sim.state.walls[1].velocity_x = 0.5 * u;
    sim.start();
    const auto t0 = std::chrono::steady_clock::now();
    sim.run_steps(steps);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("threads=%d: %s\n", threads, sim.performance_line(steps, wall).c_str());
    std::printf("threads=%d: neighbour search %.1f%% of the run (inside segment_contact), %lld "
                "rebuilds in %lld steps\n",
                threads, 100 * sim.state.contacts.neighbour_seconds / wall,
                sim.state.contacts.neighbour_rebuilds, steps);
  }
  return 0;
}
