// Benchmark (not a test) of the standard scene: the seed's foam (240 bubbles x 40 nodes,
// phi = 0.93, seed parameters, dt = 1 us, semi-implicit Euler) inflated into place, warmed up,
// then sheared at a wall rate of 116 1/s with the shear observables sampling as in a run.
// Prints steps/s, node-steps/s and where the time goes for 1 and 2 threads, peak memory, and
// last `node-steps/s: <number> (threads=<n>)` for the best thread count.
//   dysmal-bench [steps (5000)] [--scaling] [--threads n] [--set path=value]...   --scaling: 60,
//   240, 960, 3840, 15360 bubbles, the same node-steps each;
//   --threads: only that thread count (for profiling); --tile n: the pack repeated n times along
//   x instead (for profiling one size); --set path=value: change the measured
//   pipeline (forces: 0 surface_tension, 1 ideal_gas_pressure, 2 segment_contact, 3 wall_contact);
//   --contend: one CPU-bound process (a busy loop) runs beside the measurement, as on a shared
//   machine (issue 11: two threads must never be slower than one then);
//   --fixed-pool: the thread pool always runs in parallel (its adaptive solo choice off);
//   --rate R: shear at R 1/s instead of 116 (from rest: at low rates the foam moves little
//   within the measurement, as in a low-rate hold, so the neighbour lists are rebuilt rarely);
//   --study FILE: the study's own pipeline instead (issue 19), e.g. examples/runs/run_V.json with
//   workflow/config/top_decade.yaml's observables: its materials, forces, post-step modules,
//   integrator and observables on the standard relaxed pack (the file's box must be the standard
//   one), sheared at 116 1/s; the post-step and observables shares are printed. With --scaling
//   too, the larger scenes (the pack tiled along x) run the study's pipeline as well.
// The relaxed pack is cached as bench_pack_<bubbles>.json in the working directory.
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <vector>

#include "engine/FoamRelaxation.h"
#include "engine/Geometry.h"
#include "engine/Output.h"
#include "engine/Pipeline.h"
#include "engine/Simd.h"

using namespace dysmal;

namespace {
const double kGap = 17.25e-3, kLength240 = 47e-3;
double g_rate = 116;  // --rate: the wall shear rate (1/s)

std::string g_study;  // --study FILE

// The study's cadence of the observables (workflow/config/top_decade.yaml).
json study_observables() {
  return {{{"type", "wall_stress"}, {"every", 250}},
          {{"type", "velocity_profile"}, {"every", 1000}, {"bins", 20}, {"exclude_bins", 1}},
          {{"type", "deformation"}, {"every", 1000}},
          {{"type", "layering"}, {"every", 1000}, {"bins", 60}, {"series_every", 10000}},
          {{"type", "health"}, {"every", 1000}}};
}

json study_pipeline(int bubbles, int threads, double length) {
  std::ifstream in(g_study);
  if (!in) {
    std::fprintf(stderr, "dysmal-bench: cannot read --study %s\n", g_study.c_str());
    std::exit(2);
  }
  json c = json::parse(in);
  for (const char* k : {"description", "protocol", "foam_relaxation", "output", "preset"})
    c.erase(k);
  c["threads"] = threads;
  c["scene"]["foam"]["count"] = bubbles;
  c["scene"]["box"]["length_x"] = length;  // --scaling: the pack tiled along x
  c["observables"] = study_observables();
  c["run"] = {{"steps", 1}};
  c["output"] = {{"dir", ""}};
  return c;
}

json pipeline(int bubbles, int threads, double length) {
  if (!g_study.empty()) return study_pipeline(bubbles, threads, length);
  return {{"threads", threads},
          {"scene", {{"box", {{"periodic_x", true}, {"length_x", length}, {"walls", true}, {"height_y", kGap}}},
                     {"foam", {{"count", bubbles}, {"packing_fraction", 0.93}, {"seed", 1}}}}},
          {"forces", {{{"type", "surface_tension"}}, {{"type", "ideal_gas_pressure"}},
                      {{"type", "segment_contact"}}, {{"type", "wall_contact"}}}},
          {"integrator", {{"type", "euler"}, {"dt", 1e-6}}},
          {"observables", {{{"type", "wall_stress"}, {"every", 100}},
                           {{"type", "velocity_profile"}, {"every", 1000}},
                           {{"type", "deformation"}, {"every", 1000}},
                           {{"type", "layering"}, {"every", 1000}},
                           {{"type", "health"}, {"every", 1000}}}},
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

State relaxed(int bubbles, double length) {
  const std::string cache = "bench_pack_" + std::to_string(bubbles) + ".json";
  const std::string study = g_study;
  g_study.clear();  // the cached pack is the standard scene's, whatever is measured
  auto lp = load(pipeline(bubbles, 2, length));
  g_study = study;
  if (std::filesystem::exists(cache)) {
    std::ifstream in(cache);
    state_from_json(json::parse(in), lp.sim->state, cache);
    return lp.sim->state;
  }
  lp.sim->observables.clear();
  relax_foam(*lp.sim, FoamRelaxation{});
  write_state_file(lp.sim->state, cache);
  return lp.sim->state;
}

// The 240-bubble pack repeated `copies` times along x: the same foam in a longer box.
State tiled(const State& pack, int copies) {
  State s = pack;
  s.nodes = NodeArrays{};
  s.bubbles = BubbleArrays{};
  for (int c = 0; c < copies; ++c)
    for (std::size_t b = 0; b < pack.bubble_count(); ++b) {
      std::vector<Vec2> ring, vel;
      for (int k = pack.bubbles.first[b]; k < pack.bubbles.first[b] + pack.bubbles.count[b]; ++k) {
        ring.push_back({pack.nodes.x[k] + c * pack.box.length_x, pack.nodes.y[k]});
        vel.push_back({pack.nodes.vx[k], pack.nodes.vy[k]});
      }
      s.add_bubble(ring, vel, pack.bubbles.nominal_radius[b], pack.bubbles.gas_constant[b]);
    }
  s.box.length_x = pack.box.length_x * copies;
  return s;
}

struct Result {
  double steps_per_s = 0, node_steps_per_s = 0, dt = 0;
};

// --set overrides (a cost lever, for example forces.2.precision=single), applied to the
// measured runs only, never to the cached relaxation.
std::vector<std::string> g_overrides;
bool g_fixed_pool = false;  // --fixed-pool: never solo (the pool's adaptive choice off)

Result measure(const State& start, int threads, long long steps, bool report,
               long long warmup = 1000) {
  json config = pipeline(int(start.bubble_count()), threads, start.box.length_x);
  for (const auto& o : g_overrides) apply_override(config, o);
  auto lp = load(config);
  Simulation& sim = *lp.sim;
  if (g_fixed_pool) sim.pool.set_adaptive(false);
  sim.state.nodes = start.nodes;
  sim.state.bubbles = start.bubbles;
  sim.state.walls[0].velocity_x = -0.5 * g_rate * kGap;
  sim.state.walls[1].velocity_x = 0.5 * g_rate * kGap;
  sim.start();
  sim.averaging = true;
  sim.run_steps(warmup);  // warm-up: lists built, films sheared, caches warm
  const Timing before = sim.timing();
  const double neighbour_before = sim.quantity_total("neighbour_seconds");
  const long long rebuilds_before = (long long)sim.quantity_total("neighbour_rebuilds");
  const ThreadPool::Stats pool_before = sim.pool.stats();
  const long long filters_before = (long long)sim.quantity_total("film_filters");
  const auto t0 = std::chrono::steady_clock::now();
  sim.run_steps(steps);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const Timing& t = sim.timing();
  Result r{steps / wall, steps * double(sim.state.node_count()) / wall, sim.dt()};
  if (!report) return r;
  const double total = t.total - before.total;
  const double neighbour = sim.quantity_total("neighbour_seconds") - neighbour_before;
  double contact = 0, other = 0;
  for (std::size_t i = 0; i < sim.forces.size(); ++i) {
    const double dt = t.per_force[i] - before.per_force[i];
    (sim.forces[i]->type == "segment_contact" || sim.forces[i]->type == "wall_contact" ? contact : other) += dt;
  }
  contact -= neighbour;
  const double forces = t.forces - before.forces, obs = t.observables - before.observables,
               guard = t.guard - before.guard, post = t.post_step - before.post_step;
  const double bookkeeping = forces - contact - neighbour - other;  // clear, masses
  std::printf(
      "threads=%d: %lld steps in %.3f s: %.1f steps/s, %.4g node-steps/s, %.3g simulated s "
      "per wall hour (dt %g us); %lld bubble pairs in range, %lld candidate pairs listed\n",
      threads, steps, wall, r.steps_per_s, r.node_steps_per_s, r.steps_per_s * r.dt * 3600,
      r.dt * 1e6, (long long)sim.quantity_total("bubble_pairs"),
      (long long)sim.quantity_total("listed_pairs"));
  std::printf(
      "threads=%d: time: neighbour search %.1f%% (%lld rebuilds), contacts %.1f%%, other forces "
      "%.1f%%, "
      "force bookkeeping %.1f%%, integration %.1f%%, post-step %.1f%%, observables %.1f%%, "
      "guard %.1f%%\n",
      threads, 100 * neighbour / total,
      (long long)sim.quantity_total("neighbour_rebuilds") - rebuilds_before, 100 * contact / total,
      100 * other / total, 100 * bookkeeping / total,
      100 * (total - forces - obs - guard - post) / total, 100 * post / total, 100 * obs / total,
      100 * guard / total);
  if ((long long)sim.quantity_total("film_candidates") > 0)
    std::printf(
        "threads=%d: film law: %lld node-segment candidates listed, %lld kept by the filter at the "
        "last "
        "step, filter made %lld times\n",
        threads, (long long)sim.quantity_total("film_candidates"),
        (long long)sim.quantity_total("film_candidates_near"),
        (long long)sim.quantity_total("film_filters") - filters_before);
  if (threads > 1) {
    const ThreadPool::Stats p = sim.pool.stats();
    const long long par = p.parallel_calls - pool_before.parallel_calls,
                    solo = p.solo_calls - pool_before.solo_calls;
    std::printf("threads=%d: pool: %lld parallel sections, %lld run solo (%.0f%%)\n", threads, par,
                solo, 100.0 * solo / std::max(1LL, par + solo));
  }
  return r;
}

double peak_memory_mib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0;
}
}  // namespace

int main(int argc, char** argv) {
  long long steps = 5000;
  bool scaling = false, contend = false;
  int tile = 1;  // --tile n: measure the pack repeated n times along x (for profiling a size)
  std::vector<int> thread_counts{1, 2};
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--scaling") == 0) scaling = true;
    else if (std::strcmp(argv[i], "--contend") == 0)
      contend = true;
    else if (std::strcmp(argv[i], "--fixed-pool") == 0)
      g_fixed_pool = true;
    else if (std::strcmp(argv[i], "--threads") == 0 && i + 1 < argc) thread_counts = {std::atoi(argv[++i])};
    else if (std::strcmp(argv[i], "--set") == 0 && i + 1 < argc) g_overrides.push_back(argv[++i]);
    else if (std::strcmp(argv[i], "--rate") == 0 && i + 1 < argc && std::atof(argv[i + 1]) > 0)
      g_rate = std::atof(argv[++i]);
    else if (std::strcmp(argv[i], "--study") == 0 && i + 1 < argc)
      g_study = argv[++i];
    else if (std::strcmp(argv[i], "--tile") == 0 && i + 1 < argc && std::atoi(argv[i + 1]) >= 1)
      tile = std::atoi(argv[++i]);
    else if (argv[i][0] != '\0' && std::strspn(argv[i], "0123456789") == std::strlen(argv[i]) &&
             std::atoll(argv[i]) > 0)
      steps = std::atoll(argv[i]);
    else {
      std::fprintf(
          stderr,
          "dysmal-bench: unknown argument \"%s\"\nusage: dysmal-bench [steps (5000)] [--scaling] "
          "[--threads n] [--tile n] [--contend] [--fixed-pool] [--study pipeline.json] [--rate "
          "1/s] [--set path=value]...\n",
          argv[i]);
      return 2;
    }
  }
  for (int t : thread_counts)
    if (t < 1) {
      std::fprintf(stderr, "dysmal-bench: --threads must be >= 1\n");
      return 2;
    }
  const State base = relaxed(240, kLength240);
  const State pack = tile > 1 ? tiled(base, tile) : base;
  pid_t busy = -1;
  if (contend) {
    busy = fork();
    if (busy == 0) {  // the competitor: spins until killed, or until the benchmark dies
      prctl(PR_SET_PDEATHSIG, SIGKILL);
      volatile unsigned long long spin = 0;
      for (;;) spin = spin + 1;
    }
    std::printf("contended: a busy-loop process (pid %d) runs beside the benchmark\n", int(busy));
  }
  for (const auto& o : g_overrides) std::printf("not the standard scene: --set %s\n", o.c_str());
  if (!g_study.empty())
    std::printf(
        "the study's pipeline: %s (its forces, post-step modules and integrator; the study's "
        "observables) on the standard pack\n",
        g_study.c_str());
  std::printf(
      "standard scene: %zu bubbles, %zu nodes, wall shear rate %g 1/s (dt: the measured "
      "pipeline's, on each result line)\n",
      pack.bubble_count(), pack.node_count(), g_rate);
  std::printf("vector kernels: %s instructions (DYSMAL_SIMD=sse2, avx2 or avx512 chooses)\n",
              simd::active_name());
  Result best;
  int best_threads = 1;
  for (int threads : thread_counts) {
    const Result r = measure(pack, threads, steps, true);
    if (r.node_steps_per_s > best.node_steps_per_s) best = r, best_threads = threads;
  }
  std::printf("peak memory: %.1f MiB (whole process)\n", peak_memory_mib());
  if (scaling) {
    // The same node-step budget for every scene, but at least 1000 steps after at least 200 of
    // warm-up (so that Verlet rebuilds and filter remakes come at their steady rate).
    std::printf(
        "scaling (threads=%d, %lld node-steps each): bubbles, nodes, node-steps/s, ns per "
        "node-step, "
        "peak memory so far (MiB), that peak per node (kB; an upper bound while the largest scene "
        "so far is this one)\n",
        best_threads, steps * 9600);
    auto run = [&](const State& s) {
      const long long n = static_cast<long long>(s.node_count());
      const Result r = measure(s, best_threads, std::max(1000LL, steps * 9600 / n), false,
                               std::max(200LL, 1000LL * 9600 / n));
      std::printf("  %zu, %zu, %.4g, %.1f, %.1f, %.2f\n", s.bubble_count(), s.node_count(),
                  r.node_steps_per_s, 1e9 / r.node_steps_per_s, peak_memory_mib(),
                  peak_memory_mib() * 1024.0 / double(s.node_count()));
      std::fflush(stdout);
    };
    run(relaxed(60, kLength240 / 4));
    for (int copies : {1, 4, 16, 64}) run(tiled(base, copies));
    std::printf("peak memory: %.1f MiB (whole process, largest scene included)\n", peak_memory_mib());
  }
  if (busy > 0) {
    kill(busy, SIGKILL);
    waitpid(busy, nullptr, 0);
  }
  std::printf("node-steps/s: %.4g (threads=%d)\n", best.node_steps_per_s, best_threads);
  return 0;
}
