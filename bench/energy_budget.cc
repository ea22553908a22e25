// Energy budget (a diagnostic, not a test): the work each part of the model does along the
// discrete trajectory of a pipeline, next to the energies the conservative parts should
// account for. Each force entry of the pipeline is rebuilt on its own (segment_contact and
// wall_contact twice: elastic only with viscosity 0, viscous only with k_e = 1e-300) and
// evaluated before and after every step on a copy of the state; its work is the trapezoid sum
// of F . dx (exact for forces linear in x, so ringing films do not bias it). The check: the
// works add up to the change of kinetic energy; pressure work + change of the gas energy
// (-w ln A + p_out A dz) is zero for a conservative force; so is tension work + sigma dz
// change of perimeter for a plain tension (Eq. 1's l_k/l_av factor makes it approximate).
// The film energy is each elastic part's own potential (the film law's, or Eq. 4's U).
//   dysmal-energy-budget CONFIG STEPS [--set path=value]... [--reports n (10)]
// Runs single-threaded; costs about 15 force evaluations per step: for small scenes.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "engine/Geometry.h"
#include "engine/Pipeline.h"
#include "engine/Registry.h"
#include "engine/Simulation.h"

using namespace dysmal;

namespace {
struct Part {
  std::string name;
  std::unique_ptr<Force> force;
  double work = 0;
  std::vector<double> fx, fy;  // force at the start of the step
};

std::unique_ptr<Force> build(json entry, const State& s, ThreadPool& pool) {
  Params p(entry, "energy budget", nullptr);
  return make_force(p, BuildContext{s, &pool});
}

double gas_energy(const State& s) {
  double e = 0;
  for (std::size_t b = 0; b < s.bubble_count(); ++b) {
    const double a = bubble_area(s, int(b));
    e += -s.bubbles.gas_constant[b] * std::log(a) + s.materials.p_out * s.box.depth * a;
  }
  return e;
}

double surface_energy(const State& s) {
  double e = 0;
  for (std::size_t b = 0; b < s.bubble_count(); ++b) e += bubble_perimeter(s, int(b));
  return s.materials.surface_tension * s.box.depth * e;
}

// The film energy the elastic parts store: each contact module's own potential (the film law's
// node collocation, or Eq. 4's U = k_e dz d_e l_con (1 - l/d_e)^2 / 2 over segment pairs; the
// walls store none under Eq. 4).
double film_energy(const std::vector<Part>& parts, const State& s) {
  double u = 0;
  for (const auto& p : parts) {
    if (p.name.find(" elastic") == std::string::npos) continue;
    const double e = p.force->potential_energy(s);
    if (!std::isnan(e)) u += e;
  }
  return u;
}
}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: dysmal-energy-budget CONFIG STEPS [--set path=value]... [--reports n]\n");
    return 2;
  }
  try {
    const std::string path = argv[1];
    const long long steps = std::atoll(argv[2]);
    int reports = 10;
    json c = read_json_file(path);
    for (int i = 3; i < argc; ++i) {
      if (std::strcmp(argv[i], "--set") == 0 && i + 1 < argc) apply_override(c, argv[++i]);
      else if (std::strcmp(argv[i], "--reports") == 0 && i + 1 < argc) reports = std::max(1, std::atoi(argv[++i]));
      else throw std::runtime_error(std::string("unknown argument ") + argv[i]);
    }
    if (steps <= 0) throw std::runtime_error("STEPS must be a positive number of steps");
    c["threads"] = 1;
    c["output"]["dir"] = "";
    c["observables"] = json::array();
    c.erase("protocol");
    c.erase("foam_relaxation");
    c.erase("run");
    json resolved;
    Params root(c, "", &resolved);
    PipelineOptions options;
    options.config_dir = std::filesystem::path(path).parent_path().string();
    options.read_run = false;
    auto lp = load_pipeline(root, options);
    root.finish();
    Simulation& sim = *lp.sim;
    ThreadPool pool(1);
    std::vector<Part> parts;
    for (const json& entry : resolved["forces"]) {
      const std::string type = entry["type"];
      if (type == "segment_contact" || type == "wall_contact") {
        json e = entry, v = entry;
        e["viscosity"] = 0.0;
        v["k_e"] = 1e-300;
        parts.push_back({type + " elastic", build(e, sim.state, pool), 0, {}, {}});
        parts.push_back({type + " viscous", build(v, sim.state, pool), 0, {}, {}});
      } else {
        parts.push_back({type, build(entry, sim.state, pool), 0, {}, {}});
      }
    }
    // The part's force alone, evaluated on a copy of the current state.
    auto force_of = [&](Part& p) {
      State scratch = sim.state;
      scratch.clear_forces();
      p.force->compute(scratch);
      return scratch;
    };
    sim.start(false, false);
    for (auto& p : parts) {
      State f = force_of(p);
      p.fx.swap(f.nodes.fx);
      p.fy.swap(f.nodes.fy);
    }
    const double ke0 = kinetic_energy(sim.state), gas0 = gas_energy(sim.state), surf0 = surface_energy(sim.state);
    const double el0 = film_energy(parts, sim.state);
    std::printf("# energy budget of %s (%zu bubbles, %zu nodes), %lld steps of %g s\n", path.c_str(),
                sim.state.bubble_count(), sim.state.node_count(), steps, sim.dt());
    std::printf("# t (s), kinetic change, work of:");
    for (const auto& p : parts) std::printf(" %s,", p.name.c_str());
    std::printf(" sum of works, pressure work + gas change, tension work + sigma dz perimeter change,"
                " film energy (contacts in range) (J)\n");
    std::printf("# at the start: kinetic %.4g J, film energy %.4g J\n", ke0, el0);
    for (long long n = 1; n <= steps; ++n) {
      const std::vector<double> x0 = sim.state.nodes.x, y0 = sim.state.nodes.y;
      sim.run_steps(1);
      const auto& x = sim.state.nodes.x;
      const auto& y = sim.state.nodes.y;
      for (auto& p : parts) {
        State scratch = force_of(p);
        double w = 0;
        for (std::size_t i = 0; i < x.size(); ++i) {
          double dx = x[i] - x0[i];
          if (std::abs(dx) > 0.5 * sim.state.box.length_x) dx = sim.state.box.wrap_dx(dx);  // wrapped
          w += 0.5 * (p.fx[i] + scratch.nodes.fx[i]) * dx + 0.5 * (p.fy[i] + scratch.nodes.fy[i]) * (y[i] - y0[i]);
        }
        p.work += w;
        p.fx.swap(scratch.nodes.fx);
        p.fy.swap(scratch.nodes.fy);
      }
      if (n % std::max(1LL, steps / reports) != 0 && n != steps) continue;
      double sum = 0, pressure = 0, tension = 0;
      for (const auto& p : parts) {
        sum += p.work;
        if (p.name == "ideal_gas_pressure") pressure += p.work;
        if (p.name == "surface_tension") tension += p.work;
      }
      const double el = film_energy(parts, sim.state);
      std::printf("%.6g, %.4g,", sim.state.time, kinetic_energy(sim.state) - ke0);
      for (const auto& p : parts) std::printf(" %.4g,", p.work);
      std::printf(" %.4g, %.3g, %.3g, %.4g (%d)\n", sum, pressure + gas_energy(sim.state) - gas0,
                  tension + surface_energy(sim.state) - surf0, el,
                  int(sim.quantity_total("bubble_pairs")));
      std::fflush(stdout);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dysmal-energy-budget: %s\n", e.what());
    return 1;
  }
  return 0;
}
